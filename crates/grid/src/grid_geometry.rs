//! The shape of a grid: rows, columns and square cell size, and the cell ↔ world mapping.

use crate::error::{GridError, invalid};
use crate::geometry::Point2;
use serde::{Deserialize, Serialize};

/// Largest number of cells a grid may have (64 Mi cells, 256 MiB of log-odds): a guard against
/// configurations that would exhaust memory.
pub const MAX_CELLS: usize = 1 << 26;

/// Rows, columns and cell size of an evidence grid.
///
/// Row 0 is the northernmost row (largest y) so that a grid prints and saves as an image with
/// north up; column 0 is the westernmost. The grid is centred on its `centre` point: with an even
/// number of rows, the centre lies on the line between rows `rows/2 - 1` and `rows/2`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridGeometry {
    /// Number of rows (north–south extent in cells).
    pub rows: usize,
    /// Number of columns (east–west extent in cells).
    pub cols: usize,
    /// Side of one square cell, metres.
    pub cell_m: f64,
}

impl Default for GridGeometry {
    /// 64 × 64 cells of 0.15 m: 9.6 m square, enough for a room seen by a 6.5 m sonar.
    fn default() -> Self {
        Self {
            rows: 64,
            cols: 64,
            cell_m: 0.15,
        }
    }
}

impl GridGeometry {
    /// Checks the geometry: rows and columns at least 1, cell size finite and positive, and at
    /// most [`MAX_CELLS`] cells.
    pub fn validate(&self) -> Result<(), GridError> {
        if self.rows == 0 {
            return Err(invalid("rows", self.rows, "1 or more"));
        }
        if self.cols == 0 {
            return Err(invalid("cols", self.cols, "1 or more"));
        }
        if !(self.cell_m.is_finite() && self.cell_m > 0.0) {
            return Err(invalid(
                "cell_m",
                self.cell_m,
                "a finite number > 0 (metres)",
            ));
        }
        let cells = self.rows.saturating_mul(self.cols);
        if cells > MAX_CELLS {
            return Err(GridError::InvalidParameter {
                key: "grid.rows × grid.cols",
                value: format!(
                    "{} × {} = {} cells (about {} MiB)",
                    self.rows,
                    self.cols,
                    cells,
                    (cells as u128 * 4) >> 20
                ),
                allowed: "at most 67108864 cells (256 MiB)",
            });
        }
        Ok(())
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.rows * self.cols
    }

    /// World coordinates of the centre of cell (row, col) for a grid centred on `centre`.
    pub fn cell_centre(&self, centre: Point2, row: usize, col: usize) -> Point2 {
        let (dx, dy) = self.cell_offset_m(row as f64, col as f64);
        Point2::new(centre.x + dx, centre.y + dy)
    }

    /// Offset in metres from the grid centre to the centre of a (fractional) cell index.
    fn cell_offset_m(&self, row: f64, col: f64) -> (f64, f64) {
        let dx = (col + 0.5 - self.cols as f64 / 2.0) * self.cell_m;
        let dy = (self.rows as f64 / 2.0 - row - 0.5) * self.cell_m;
        (dx, dy)
    }

    /// Fractional (row, col) coordinates of a world point, where cell (r, c) spans
    /// `[r, r+1) × [c, c+1)`.
    pub fn fractional_index(&self, centre: Point2, p: Point2) -> (f64, f64) {
        let col = (p.x - centre.x) / self.cell_m + self.cols as f64 / 2.0;
        let row = self.rows as f64 / 2.0 - (p.y - centre.y) / self.cell_m;
        (row, col)
    }

    /// The cell containing world point `p`, if it lies inside the grid.
    pub fn cell_of(&self, centre: Point2, p: Point2) -> Option<(usize, usize)> {
        let (row, col) = self.fractional_index(centre, p);
        if row >= 0.0 && col >= 0.0 && row < self.rows as f64 && col < self.cols as f64 {
            Some((row as usize, col as usize))
        } else {
            None
        }
    }

    /// World displacement in metres of a registration shift of `d_row` rows and `d_col` columns:
    /// content at cell (r, c) moved to (r + d_row, c + d_col) has moved by the returned (dx, dy).
    pub fn shift_to_metres(&self, d_row: i32, d_col: i32) -> (f64, f64) {
        (d_col as f64 * self.cell_m, -(d_row as f64) * self.cell_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_centre_and_cell_of_agree() {
        let g = GridGeometry::default();
        let c = Point2::new(3.0, -2.0);
        for &(r, col) in &[(0, 0), (31, 32), (63, 63), (10, 50)] {
            let p = g.cell_centre(c, r, col);
            assert_eq!(g.cell_of(c, p), Some((r, col)));
        }
        assert_eq!(g.cell_of(c, Point2::new(100.0, 0.0)), None);
    }

    #[test]
    fn north_is_row_zero() {
        let g = GridGeometry::default();
        let c = Point2::new(0.0, 0.0);
        assert!(g.cell_centre(c, 0, 0).y > g.cell_centre(c, 63, 0).y);
        assert!(g.cell_centre(c, 0, 0).x < g.cell_centre(c, 0, 63).x);
    }

    #[test]
    fn validation_rejects_bad_geometry() {
        let bad = [
            GridGeometry {
                rows: 0,
                ..Default::default()
            },
            GridGeometry {
                cols: 0,
                ..Default::default()
            },
            GridGeometry {
                cell_m: 0.0,
                ..Default::default()
            },
            GridGeometry {
                cell_m: f64::NAN,
                ..Default::default()
            },
            GridGeometry {
                rows: 1_000_000,
                cols: 1_000_000,
                cell_m: 0.1,
            },
        ];
        for g in bad {
            assert!(g.validate().is_err(), "{g:?} accepted");
        }
        let msg = GridGeometry {
            rows: 1_000_000,
            cols: 1_000_000,
            cell_m: 0.1,
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(msg.contains("MiB"), "{msg}");
        assert!(GridGeometry::default().validate().is_ok());
    }
}
