//! Rotating an evidence grid about its centre (the robot's position), for registration over
//! rotation under compass error.
//!
//! Resampling rule (bilinear in log-odds): destination cell `(r, c)` takes the value at the
//! point its centre comes from (the destination centre rotated about the grid centre by
//! `−angle`), interpolated bilinearly between the four source cell centres around that point;
//! source cells beyond the grid count as the prior (log-odds 0). A point within 1e-9 cell of a
//! cell-centre line snaps onto it, so a zero angle returns the grid unchanged and quarter turns
//! of a square grid are exact permutations of its cells. Positions are computed in cell units,
//! independently for every cell, and each value is summed in `f64` and rounded once to `f32`:
//! the result depends only on the grid and the angle.
//!
//! Bilinear rather than nearest-cell: on the office's 64 × 64 grids, nearest-cell copies
//! duplicate and drop cells along wall edges, which costs the rotated grid more score than a few
//! degrees of misalignment do. Recovering a known compass error of one-position office grids
//! (72 cases, errors of −9.2° to 7°, rotations in 1° steps), the mean error of the recovered
//! heading was 0.38° with bilinear and 0.63° with nearest-cell resampling (worst 1.5° against
//! 3.4°) when both grids come from the same readings, and 0.74° against 0.87° from independent
//! scans.

use crate::error::{GridError, invalid};
use crate::evidence_grid::EvidenceGrid;

/// Offsets closer than this (in cells) to a cell-centre line are snapped onto it.
const SNAP_CELLS: f64 = 1e-9;

/// Splits a continuous cell-centre coordinate, known to be ≥ −1, into its lower cell index
/// (≥ −1) and the weight of the next, snapping weights within [`SNAP_CELLS`] of 0 or 1.
#[inline]
fn split(coordinate: f64) -> (isize, f64) {
    // `coordinate + 1 ≥ 0`, so truncation is the floor (and needs no libm call).
    let lifted = coordinate + 1.0;
    let lower = lifted as usize;
    let weight = lifted - lower as f64;
    let lower = lower as isize - 1;
    if weight < SNAP_CELLS {
        (lower, 0.0)
    } else if weight > 1.0 - SNAP_CELLS {
        (lower + 1, 0.0)
    } else {
        (lower, weight)
    }
}

impl EvidenceGrid {
    /// The grid's content rotated counter-clockwise by `angle_rad` about its centre, resampled
    /// by the bilinear rule of this module (cells beyond the grid count as the prior). The
    /// result has the same geometry, centre and clamp.
    ///
    /// A zero angle (`0.0` or `-0.0`) returns an exact copy. Errors when the angle is not finite.
    ///
    /// ```
    /// use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
    /// let geometry = GridGeometry { rows: 4, cols: 4, cell_m: 0.5 };
    /// let mut cells = vec![0.0f32; 16];
    /// cells[1] = 3.0; // row 0, column 1: north of the centre, a little west
    /// let grid = EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, cells).unwrap();
    /// let turned = grid.rotated_about_centre(90f64.to_radians()).unwrap();
    /// // A quarter turn counter-clockwise takes north to west: row 2, column 0.
    /// assert_eq!(turned.log_odds_at(2, 0), 3.0);
    /// assert_eq!(turned.touched_cells(), 1);
    /// ```
    pub fn rotated_about_centre(&self, angle_rad: f64) -> Result<EvidenceGrid, GridError> {
        if !angle_rad.is_finite() {
            return Err(invalid("angle_rad", angle_rad, "a finite angle (radians)"));
        }
        let mut out = self.clone();
        if angle_rad == 0.0 {
            return Ok(out);
        }
        let (rows, cols) = (self.rows(), self.cols());
        let (half_rows, half_cols) = (rows as f64 / 2.0, cols as f64 / 2.0);
        let (sin, cos) = angle_rad.sin_cos();
        let source = self.log_odds();
        // Log-odds of source cell (row, col), the prior beyond the grid.
        let at = |row: isize, col: isize| -> f64 {
            if row >= 0 && col >= 0 && (row as usize) < rows && (col as usize) < cols {
                f64::from(source[row as usize * cols + col as usize])
            } else {
                0.0
            }
        };
        for (r, row) in out.log_odds_mut().chunks_exact_mut(cols).enumerate() {
            // Destination cell centre, cells east (x) and north (y) of the grid centre.
            let y = half_rows - r as f64 - 0.5;
            for (c, cell) in row.iter_mut().enumerate() {
                let x = c as f64 + 0.5 - half_cols;
                // Rotated back by −angle to where it comes from, in source cell-centre indices.
                let xs = cos * x + sin * y;
                let ys = cos * y - sin * x;
                let (row_f, col_f) = (half_rows - ys - 0.5, xs + half_cols - 0.5);
                // Beyond one cell outside, all four neighbours are outside: the prior.
                if !(row_f > -1.0 && col_f > -1.0 && row_f < rows as f64 && col_f < cols as f64) {
                    *cell = 0.0;
                    continue;
                }
                let (r0, wr) = split(row_f);
                let (c0, wc) = split(col_f);
                let mut value = at(r0, c0) * (1.0 - wr) * (1.0 - wc);
                if wc > 0.0 {
                    value += at(r0, c0 + 1) * (1.0 - wr) * wc;
                }
                if wr > 0.0 {
                    value += at(r0 + 1, c0) * wr * (1.0 - wc);
                    if wc > 0.0 {
                        value += at(r0 + 1, c0 + 1) * wr * wc;
                    }
                }
                *cell = value as f32;
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use crate::{EvidenceGrid, GridGeometry, Point2};

    fn grid(rows: usize, cols: usize, f: impl Fn(usize, usize) -> f32) -> EvidenceGrid {
        let geometry = GridGeometry {
            rows,
            cols,
            cell_m: 0.15,
        };
        let values = (0..rows * cols).map(|i| f(i / cols, i % cols)).collect();
        EvidenceGrid::from_log_odds(geometry, Point2::new(1.0, -2.0), 4.0, values).unwrap()
    }

    /// Distinct values everywhere, so that any misplaced cell shows.
    fn numbered(rows: usize, cols: usize) -> EvidenceGrid {
        grid(rows, cols, |r, c| (r * cols + c) as f32 * 1e-3 - 2.0)
    }

    #[test]
    fn zero_angle_is_the_identity_bit_for_bit() {
        let g = numbered(7, 9);
        assert_eq!(g.rotated_about_centre(0.0).unwrap(), g);
        assert_eq!(g.rotated_about_centre(-0.0).unwrap(), g);
        // A full turn comes back onto every cell centre too.
        assert_eq!(g.rotated_about_centre(std::f64::consts::TAU).unwrap(), g);
    }

    #[test]
    fn quarter_turns_of_square_grids_are_exact_permutations() {
        for n in [1usize, 2, 5, 8, 64] {
            let g = numbered(n, n);
            let quarter = g.rotated_about_centre(90f64.to_radians()).unwrap();
            let half = g.rotated_about_centre(180f64.to_radians()).unwrap();
            let minus = g.rotated_about_centre(-90f64.to_radians()).unwrap();
            for r in 0..n {
                for c in 0..n {
                    // Counter-clockwise: destination (r, c) comes from (c, n − 1 − r).
                    assert_eq!(quarter.log_odds_at(r, c), g.log_odds_at(c, n - 1 - r));
                    assert_eq!(half.log_odds_at(r, c), g.log_odds_at(n - 1 - r, n - 1 - c));
                    assert_eq!(minus.log_odds_at(r, c), g.log_odds_at(n - 1 - c, r));
                }
            }
            assert_eq!(quarter.centre(), g.centre());
            assert_eq!(quarter.geometry(), g.geometry());
        }
    }

    #[test]
    fn cells_from_outside_the_grid_get_the_prior() {
        // A 2 × 6 grid turned a quarter: only the middle 2 × 2 stays inside.
        let g = grid(2, 6, |_, _| 3.0);
        let quarter = g.rotated_about_centre(90f64.to_radians()).unwrap();
        assert_eq!(quarter.touched_cells(), 4);
        for r in 0..2 {
            assert_eq!(quarter.log_odds_at(r, 2), 3.0);
            assert_eq!(quarter.log_odds_at(r, 3), 3.0);
            assert_eq!(quarter.log_odds_at(r, 0), 0.0);
            assert_eq!(quarter.log_odds_at(r, 5), 0.0);
        }
    }

    #[test]
    fn a_small_rotation_turns_a_wall_about_the_centre() {
        // A room-like grid: free floor, an occupied wall in column 46 of 64 (its centre line
        // 2.175 m east of the grid centre, at 0.15 m cells), the prior beyond.
        let n = 64usize;
        let g = grid(n, n, |_, c| match c {
            46 => 3.0,
            c if c < 46 => -3.0,
            _ => 0.0,
        });
        let wall_cells = 46.0 + 0.5 - 32.0;
        for deg in [3.0f64, -7.0, 12.0] {
            let t = deg.to_radians();
            let turned = g.rotated_about_centre(t).unwrap();
            // The wall is now the line x·cos t + y·sin t = wall (in cells). Along each row the
            // value is the column interpolation of the source, so a value above 1.5 lies within
            // half a cell of the line, the floor (below −1.5) west of it, and every row that
            // meets the line inside the grid has a cell above 0 on it.
            for r in 0..n {
                let y = 32.0 - r as f64 - 0.5;
                let mut wall_in_row = false;
                for c in 0..n {
                    let x = c as f64 + 0.5 - 32.0;
                    let distance = x * t.cos() + y * t.sin() - wall_cells;
                    let value = turned.log_odds_at(r, c);
                    if value > 1.5 {
                        assert!(
                            distance.abs() <= 0.5 + 1e-9,
                            "{deg}°: ({r}, {c}) {distance}"
                        );
                    }
                    if value < -1.5 {
                        assert!(
                            distance < 0.0,
                            "{deg}°: floor beyond the wall at ({r}, {c})"
                        );
                    }
                    wall_in_row |= value > 0.0 && distance.abs() <= 1.0;
                }
                // Where the wall comes from inside the source grid (row clear of the edges).
                let x_line = (wall_cells - y * t.sin()) / t.cos();
                let source_y = y * t.cos() - x_line * t.sin();
                if source_y.abs() < 31.0 && x_line.abs() < 31.0 {
                    assert!(wall_in_row, "{deg}°: row {r} lost the wall");
                }
            }
        }
    }

    #[test]
    fn values_stay_within_the_source_range_and_interpolate() {
        // Bilinear values are convex combinations of source values and the prior.
        let g = numbered(9, 11);
        let turned = g.rotated_about_centre(0.3).unwrap();
        let (lo, hi) = (-2.0f32, (9 * 11) as f32 * 1e-3 - 2.0);
        assert!(
            turned
                .log_odds()
                .iter()
                .all(|&l| (lo.min(0.0)..=hi.max(0.0)).contains(&l))
        );
        // The centre cell of an odd grid stays where it is.
        assert_eq!(turned.log_odds_at(4, 5), g.log_odds_at(4, 5));
        // Half a cell's turn at a cell's distance mixes neighbours: not a copy of any one.
        assert!(
            turned
                .log_odds()
                .iter()
                .filter(|l| !g.log_odds().contains(l))
                .count()
                > 50
        );
    }

    #[test]
    fn a_non_finite_angle_is_refused() {
        let err = numbered(3, 3).rotated_about_centre(f64::NAN).unwrap_err();
        assert!(err.to_string().contains("angle_rad"), "{err}");
    }
}
