//! Rotating an evidence grid about its centre (the robot's position), for registration over
//! rotation under compass error.
//!
//! Resampling rule (nearest cell): destination cell `(r, c)` takes the log-odds of the source
//! cell that contains the point its centre comes from, that is the destination cell's centre
//! rotated about the grid centre by `−angle`; a centre that comes from outside the grid gets the
//! prior (log-odds 0). Positions are computed in cell units, independently for every cell (no
//! accumulated increments), so the result depends only on the grid and the angle. A zero angle
//! returns the grid unchanged; quarter turns of a square grid are exact permutations of its cells,
//! because cell centres then map onto cell centres.

use crate::error::{GridError, invalid};
use crate::evidence_grid::EvidenceGrid;

impl EvidenceGrid {
    /// The grid's content rotated counter-clockwise by `angle_rad` about its centre, resampled
    /// by the nearest-cell rule of this module (cells that come from outside get the prior). The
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
        for (r, row) in out.log_odds_mut().chunks_exact_mut(cols).enumerate() {
            // Destination cell centre, cells east (x) and north (y) of the grid centre.
            let y = half_rows - r as f64 - 0.5;
            for (c, cell) in row.iter_mut().enumerate() {
                let x = c as f64 + 0.5 - half_cols;
                // Rotated back by −angle to where it comes from.
                let xs = cos * x + sin * y;
                let ys = cos * y - sin * x;
                let (row_f, col_f) = (half_rows - ys, xs + half_cols);
                *cell =
                    if row_f >= 0.0 && col_f >= 0.0 && row_f < rows as f64 && col_f < cols as f64 {
                        source[row_f as usize * cols + col_f as usize]
                    } else {
                        0.0
                    };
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
        // A room-like grid: free floor, an occupied wall 2.1 m east of the centre (column 46 of
        // 64 at 0.15 m), the prior beyond.
        let n = 64usize;
        let g = grid(n, n, |_, c| match c {
            46 => 3.0,
            c if c < 46 => -3.0,
            _ => 0.0,
        });
        let wall_x = (46.0 + 0.5 - 32.0) * 0.15;
        for deg in [3.0f64, -7.0, 12.0] {
            let t = deg.to_radians();
            let turned = g.rotated_about_centre(t).unwrap();
            // The wall is now the line x·cos t + y·sin t = wall_x; its cells lie on it to within
            // half a cell diagonal, and every wall cell within the grid's inner disc is there.
            let normal = (t.cos(), t.sin());
            let mut on_wall = 0;
            for r in 0..n {
                for c in 0..n {
                    let x = (c as f64 + 0.5 - 32.0) * 0.15;
                    let y = (32.0 - r as f64 - 0.5) * 0.15;
                    let distance = x * normal.0 + y * normal.1 - wall_x;
                    let value = turned.log_odds_at(r, c);
                    if value == 3.0 {
                        on_wall += 1;
                        assert!(
                            distance.abs() <= 0.15 * 0.75,
                            "{deg}°: ({r}, {c}) {distance}"
                        );
                    } else if value == -3.0 {
                        assert!(
                            distance < 0.0,
                            "{deg}°: floor beyond the wall at ({r}, {c})"
                        );
                    }
                }
            }
            // Inside the disc of radius 4.5 m the wall is a chord of length 2·√(4.5² − wall_x²):
            // at least that many cells (in the dominant axis) are wall cells.
            let chord_cells = 2.0 * (4.5f64.powi(2) - wall_x.powi(2)).sqrt() / 0.15;
            assert!(
                on_wall as f64 >= chord_cells * 0.95,
                "{deg}°: {on_wall} wall cells"
            );
        }
    }

    #[test]
    fn a_non_finite_angle_is_refused() {
        let err = numbered(3, 3).rotated_about_centre(f64::NAN).unwrap_err();
        assert!(err.to_string().contains("angle_rad"), "{err}");
    }
}
