//! Registration by exhaustive translation search: the window, the result, the tie-break rule and
//! the naive reference loop (docs/DECISIONS.md §4).

use crate::cell_match::CellMatch;
use crate::error::LearnerError;
use placelearn_grid::{EvidenceGrid, GridGeometry};
use std::ops::RangeInclusive;

/// The translations searched: every shift `(d_row, d_col)` with `|d_row| ≤ max_shift_rows` and
/// `|d_col| ≤ max_shift_cols`.
///
/// Shifts are further limited to those that leave at least one cell of overlap
/// (`|d_row| ≤ rows − 1`, `|d_col| ≤ cols − 1`), so a window larger than the grid is allowed and
/// simply means "every overlapping shift".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RegistrationWindow {
    /// Largest row shift searched, in cells.
    pub max_shift_rows: usize,
    /// Largest column shift searched, in cells.
    pub max_shift_cols: usize,
}

impl RegistrationWindow {
    /// A window of `±max_shift_rows` rows and `±max_shift_cols` columns.
    pub const fn new(max_shift_rows: usize, max_shift_cols: usize) -> Self {
        Self {
            max_shift_rows,
            max_shift_cols,
        }
    }

    /// The default window: half the grid each way (`rows/2`, `cols/2`), so at least a quarter
    /// of each grid overlaps the other at every shift searched.
    pub fn half_grid(geometry: &GridGeometry) -> Self {
        Self::new(geometry.rows / 2, geometry.cols / 2)
    }

    /// The row shifts searched for grids of this geometry, clipped to overlapping shifts.
    pub fn row_shifts(&self, geometry: &GridGeometry) -> RangeInclusive<i32> {
        symmetric_range(self.max_shift_rows, geometry.rows)
    }

    /// The column shifts searched for grids of this geometry, clipped to overlapping shifts.
    pub fn col_shifts(&self, geometry: &GridGeometry) -> RangeInclusive<i32> {
        symmetric_range(self.max_shift_cols, geometry.cols)
    }

    /// Number of shifts searched for grids of this geometry.
    pub fn shift_count(&self, geometry: &GridGeometry) -> usize {
        self.row_shifts(geometry).count() * self.col_shifts(geometry).count()
    }
}

/// `-m..=m` with `m = min(max_shift, len − 1)`.
fn symmetric_range(max_shift: usize, len: usize) -> RangeInclusive<i32> {
    let m = max_shift.min(len.saturating_sub(1)).min(i32::MAX as usize) as i32;
    -m..=m
}

/// The best registration of a short-term grid against a stored grid.
///
/// Shift `(shift_rows, shift_cols)` means short-term cell `(r, c)` was compared with stored
/// cell `(r + shift_rows, c + shift_cols)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Registration {
    /// Match score M: the sum of the cell match over the overlapping cells.
    pub score: f64,
    /// Row shift of the best match, in cells.
    pub shift_rows: i32,
    /// Column shift of the best match, in cells.
    pub shift_cols: i32,
    /// Number of cells where the two grids overlap at this shift.
    pub overlap_cells: usize,
}

impl Registration {
    /// `Some(self)` when the score is more than `floor`, else `None`: the answer of a search
    /// that only matters above a floor (`Metric::register_above`).
    pub fn into_option_above(self, floor: f64) -> Option<Self> {
        (self.score > floor).then_some(self)
    }

    /// The shift in metres `(dx east, dy north)`, as `geometry.shift_to_metres`: the short-term
    /// robot stands at the stored grid's centre plus this displacement.
    pub fn shift_m(&self, geometry: &GridGeometry) -> (f64, f64) {
        geometry.shift_to_metres(self.shift_rows, self.shift_cols)
    }

    /// The deterministic order of registrations: a higher score wins; among equal scores the
    /// smaller `d_row² + d_col²`, then the smaller `d_row`, then the smaller `d_col`.
    pub fn is_better_than(&self, other: &Registration) -> bool {
        self.score > other.score
            || (self.score == other.score
                && tie_key(self.shift_rows, self.shift_cols)
                    < tie_key(other.shift_rows, other.shift_cols))
    }
}

/// The tie-break key of a shift: smaller is preferred among equal scores.
#[inline]
pub(crate) fn tie_key(d_row: i32, d_col: i32) -> (i64, i32, i32) {
    let (r, c) = (i64::from(d_row), i64::from(d_col));
    (r * r + c * c, d_row, d_col)
}

/// Short-term indices `[start, end)` that overlap the stored grid at shift `d` along an axis of
/// length `len` (requires `|d| < len`).
#[inline]
pub(crate) fn overlap(d: i32, len: usize) -> (usize, usize) {
    let len = len as i64;
    let d = i64::from(d);
    ((-d).max(0) as usize, (len - d).min(len) as usize)
}

/// Number of overlapping cells at shift `(d_row, d_col)`.
pub(crate) fn overlap_cells(geometry: &GridGeometry, d_row: i32, d_col: i32) -> usize {
    let (r0, r1) = overlap(d_row, geometry.rows);
    let (c0, c1) = overlap(d_col, geometry.cols);
    (r1 - r0) * (c1 - c0)
}

/// Errors unless the two geometries have the same rows, columns and cell size.
pub fn check_same_geometry(
    short: &GridGeometry,
    stored: &GridGeometry,
) -> Result<(), LearnerError> {
    if short.rows == stored.rows && short.cols == stored.cols && short.cell_m == stored.cell_m {
        Ok(())
    } else {
        Err(LearnerError::GeometryMismatch(format!(
            "{}×{} cells of {} m against {}×{} cells of {} m",
            short.rows, short.cols, short.cell_m, stored.rows, stored.cols, stored.cell_m
        )))
    }
}

/// The reference registration: for every shift in the window, the sum of `metric.cell_score`
/// over every overlapping cell, in row-major order; the best by [`Registration::is_better_than`].
///
/// Errors when the two grids differ in geometry.
pub fn register_naive(
    short: &EvidenceGrid,
    stored: &EvidenceGrid,
    metric: &dyn CellMatch,
    window: RegistrationWindow,
) -> Result<Registration, LearnerError> {
    check_same_geometry(short.geometry(), stored.geometry())?;
    let geometry = short.geometry();
    let mut best: Option<Registration> = None;
    for d_row in window.row_shifts(geometry) {
        for d_col in window.col_shifts(geometry) {
            let (r0, r1) = overlap(d_row, geometry.rows);
            let (c0, c1) = overlap(d_col, geometry.cols);
            let mut score = 0.0;
            for r in r0..r1 {
                let rs = (r as i64 + i64::from(d_row)) as usize;
                for c in c0..c1 {
                    let cs = (c as i64 + i64::from(d_col)) as usize;
                    score += metric.cell_score(short.log_odds_at(r, c), stored.log_odds_at(rs, cs));
                }
            }
            let candidate = Registration {
                score,
                shift_rows: d_row,
                shift_cols: d_col,
                overlap_cells: (r1 - r0) * (c1 - c0),
            };
            if best.is_none_or(|b| candidate.is_better_than(&b)) {
                best = Some(candidate);
            }
        }
    }
    // The window always contains the shift (0, 0), so `best` is set.
    best.ok_or_else(|| LearnerError::GeometryMismatch("empty registration window".into()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_clip_to_overlapping_shifts() {
        let g = GridGeometry {
            rows: 3,
            cols: 5,
            cell_m: 0.1,
        };
        let w = RegistrationWindow::new(100, 1);
        assert_eq!(w.row_shifts(&g), -2..=2);
        assert_eq!(w.col_shifts(&g), -1..=1);
        assert_eq!(w.shift_count(&g), 15);
        assert_eq!(
            RegistrationWindow::half_grid(&g),
            RegistrationWindow::new(1, 2)
        );
        assert_eq!(overlap(2, 3), (0, 1));
        assert_eq!(overlap(-2, 3), (2, 3));
        assert_eq!(overlap_cells(&g, -1, 2), 2 * 3);
    }

    #[test]
    fn tie_break_order() {
        let r = |score, dr, dc| Registration {
            score,
            shift_rows: dr,
            shift_cols: dc,
            overlap_cells: 1,
        };
        assert!(r(2.0, 5, 5).is_better_than(&r(1.0, 0, 0)));
        assert!(r(1.0, 0, 1).is_better_than(&r(1.0, 1, 1)));
        assert!(r(1.0, -1, 0).is_better_than(&r(1.0, 0, 1)));
        assert!(r(1.0, 0, -1).is_better_than(&r(1.0, 0, 1)));
        assert!(!r(1.0, 0, 1).is_better_than(&r(1.0, 0, 1)));
    }
}
