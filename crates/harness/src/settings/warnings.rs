//! Warnings, with numbers, about settings that pass every check yet make a study meaningless:
//! a grid so much larger than the sonar's reach that nearly all of it stays unknown. They are
//! not errors: the run goes on, and the user reads why its accuracy may be near chance.

use crate::settings::checked::SimulationSettings;

/// A grid side longer than this many times `sonar.max_range_m` is warned about. A grid centred
/// on the robot and 2 × the range on a side already holds everything one position can see; at
/// 4× more than 80% of its cells lie out of every reading's reach.
pub const GRID_SIDE_PER_RANGE_WARNED: f64 = 4.0;

/// The fraction of a `rows × cols` grid of `cell_m` cells whose centres lie farther than
/// `range_m` from the grid's centre.
fn fraction_out_of_reach(rows: usize, cols: usize, cell_m: f64, range_m: f64) -> f64 {
    let offset = |i: usize, n: usize| (i as f64 + 0.5 - n as f64 / 2.0) * cell_m;
    let far = (0..rows)
        .flat_map(|r| (0..cols).map(move |c| (r, c)))
        .filter(|&(r, c)| offset(r, rows).hypot(offset(c, cols)) > range_m)
        .count();
    far as f64 / (rows * cols) as f64
}

/// The warnings of one condition's settings, each a sentence with the numbers behind it; empty
/// when nothing looks meaningless.
pub fn setting_warnings(s: &SimulationSettings) -> Vec<String> {
    let g = s.geometry();
    let range = s.sonar().max_range_m;
    let side = g.rows.max(g.cols) as f64 * g.cell_m;
    let mut out = Vec::new();
    if side > GRID_SIDE_PER_RANGE_WARNED * range {
        let far = fraction_out_of_reach(g.rows, g.cols, g.cell_m, range);
        out.push(format!(
            "the grid is {} × {} cells of {} m (grid.rows, grid.cols, grid.cell_m): {:.1} m × {:.1} m, \
             its longer side {:.1}× the sonar's range (sonar.max_range_m = {:.2} m; warned above \
             {}×). No reading reaches farther than {:.2} m from the robot, so {:.1}% of each grid's \
             cells stay unknown and the grids hold little to match: accuracy may fall to chance. A \
             smaller grid.cell_m or fewer cells keeps the grid within the sonar's reach",
            g.rows,
            g.cols,
            g.cell_m,
            g.rows as f64 * g.cell_m,
            g.cols as f64 * g.cell_m,
            side / range,
            range,
            GRID_SIDE_PER_RANGE_WARNED,
            range,
            100.0 * far
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::raw::Settings;

    fn with_cell(cell_m: f64) -> SimulationSettings {
        let mut raw = Settings::default();
        raw.grid.cell_m = cell_m;
        raw.check_simulation().unwrap()
    }

    #[test]
    fn the_default_grid_is_not_warned_about() {
        assert!(setting_warnings(&with_cell(0.15)).is_empty());
    }

    #[test]
    fn a_grid_far_beyond_the_sonar_is_warned_about_with_its_numbers() {
        let w = setting_warnings(&with_cell(5.0));
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].contains("320.0 m × 320.0 m"), "{}", w[0]);
        assert!(w[0].contains("sonar.max_range_m = 6.48 m"), "{}", w[0]);
        assert!(w[0].contains("49.4×"), "{}", w[0]);
        assert!(w[0].contains("99.9% of each grid's cells"), "{}", w[0]);
    }

    #[test]
    fn the_threshold_is_four_ranges_on_a_side() {
        // 64 cells: 6.48 m × 4 / 64 = 0.405 m per cell is the edge.
        assert!(setting_warnings(&with_cell(0.40)).is_empty());
        assert_eq!(setting_warnings(&with_cell(0.41)).len(), 1);
    }

    #[test]
    fn the_fraction_out_of_reach_counts_cell_centres() {
        // 2 × 2 cells of 1 m: every centre is √0.5 ≈ 0.71 m from the grid's centre.
        assert_eq!(fraction_out_of_reach(2, 2, 1.0, 0.7), 1.0);
        assert_eq!(fraction_out_of_reach(2, 2, 1.0, 0.75), 0.0);
    }
}
