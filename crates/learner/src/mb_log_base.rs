//! The Moravec/Blackwell match in another log base.
//!
//! The paper prints the match as `log[S·L + (1−S)(1−L)] + 1` without a base. In base 2 (the
//! default, `Metric::MoravecBlackwell`) a cell at the prior scores exactly 0. In base `b` the
//! term is `log_b[(1 + a·b′)/2] + 1 = c₁·log₂(1 + a·b′) + c₂` with `c₁ = 1/log₂ b` and
//! `c₂ = 1 − c₁`, so every overlapping cell, known or not, adds `c₂` (0.307 in base e, 0.699 in
//! base 10): the score of a shift is `c₁·S₂ + c₂·A`, with `S₂` the base-2 score and `A` the
//! number of overlapping cells. That is how it is computed here, by the reference loop and by
//! the fast path alike (the sum of the literal per-cell terms agrees to rounding; tested), and
//! the fast path's result equals the reference's bit for bit: it runs the base-2 branch and
//! bound with each set's bound raised by `c₂` times the set's largest overlap.

use crate::CellMatch;
use crate::error::LearnerError;
use crate::fast_moravec_blackwell::{MbGrid, PairBound};
use crate::moravec_blackwell::MoravecBlackwellMatch;
use crate::registration::{
    Registration, RegistrationWindow, check_same_geometry, overlap, overlap_cells,
};
use crate::shift_tree::{Need, SetBound, best_shift_pair_hinted};
use placelearn_grid::{EvidenceGrid, GridGeometry};

/// The base of the Moravec/Blackwell logarithm: in files `"2"` (the default), `"e"` or `"10"`
/// (the settings key `learner.mb_log_base`).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
pub enum MbLogBase {
    /// Base 2: a cell at the prior scores 0 (the project's reading of the paper).
    #[default]
    #[serde(rename = "2")]
    Two,
    /// The natural logarithm.
    #[serde(rename = "e")]
    E,
    /// Base 10.
    #[serde(rename = "10")]
    Ten,
}

impl MbLogBase {
    /// Every base, in file order.
    pub const ALL: [MbLogBase; 3] = [MbLogBase::Two, MbLogBase::E, MbLogBase::Ten];

    /// `(c₁, c₂)` with the term `log_b[(1 + x)/2] + 1 = c₁·log₂(1 + x) + c₂`.
    pub fn coefficients(self) -> (f64, f64) {
        let log2_b = match self {
            MbLogBase::Two => return (1.0, 0.0),
            MbLogBase::E => std::f64::consts::LOG2_E,
            MbLogBase::Ten => std::f64::consts::LOG2_10,
        };
        let c1 = 1.0 / log2_b;
        (c1, 1.0 - c1)
    }

    /// As written in files: `2`, `e` or `10`.
    pub fn label(self) -> &'static str {
        match self {
            MbLogBase::Two => "2",
            MbLogBase::E => "e",
            MbLogBase::Ten => "10",
        }
    }

    /// The score of a shift from its base-2 score and its overlapping cells.
    #[inline]
    pub fn score(self, base2: f64, overlap_cells: usize) -> f64 {
        let (c1, c2) = self.coefficients();
        c1 * base2 + c2 * overlap_cells as f64
    }
}

/// The reference registration in base `base`: for every shift of the window, the base-2 sum of
/// [`MoravecBlackwellMatch`] over the overlapping cells in row-major order (as
/// [`register_naive`](crate::register_naive)) turned into `base` by [`MbLogBase::score`]; the
/// best by [`Registration::is_better_than`].
///
/// Errors when the grids differ in geometry.
pub fn register_moravec_blackwell_base_naive(
    short: &EvidenceGrid,
    stored: &EvidenceGrid,
    window: RegistrationWindow,
    base: MbLogBase,
) -> Result<Registration, LearnerError> {
    check_same_geometry(short.geometry(), stored.geometry())?;
    let g = short.geometry();
    let mut best: Option<Registration> = None;
    for d_row in window.row_shifts(g) {
        for d_col in window.col_shifts(g) {
            let (r0, r1) = overlap(d_row, g.rows);
            let (c0, c1) = overlap(d_col, g.cols);
            let mut s2 = 0.0;
            for r in r0..r1 {
                let rs = (r as i64 + i64::from(d_row)) as usize;
                for c in c0..c1 {
                    let cs = (c as i64 + i64::from(d_col)) as usize;
                    s2 += MoravecBlackwellMatch
                        .cell_score(short.log_odds_at(r, c), stored.log_odds_at(rs, cs));
                }
            }
            let cells = (r1 - r0) * (c1 - c0);
            let candidate = Registration {
                score: base.score(s2, cells),
                shift_rows: d_row,
                shift_cols: d_col,
                overlap_cells: cells,
            };
            if best.is_none_or(|b| candidate.is_better_than(&b)) {
                best = Some(candidate);
            }
        }
    }
    best.ok_or_else(|| LearnerError::GeometryMismatch("empty registration window".into()))
}

/// The base-2 search's bounds turned into base `b`'s: `c₁·bound + c₂·(largest overlap)`.
struct BasedSearch<'s, 'a> {
    inner: &'s PairBound<'a>,
    c1: f64,
    c2: f64,
    geometry: GridGeometry,
}

impl BasedSearch<'_, '_> {
    /// The largest overlap of the shifts `[r0, r0 + side) × [c0, c0 + side)`, and the overlap of
    /// `(r0, c0)` itself.
    fn overlaps(&self, r0: i32, c0: i32, side: i32) -> (f64, usize) {
        let nearest = |lo: i32| {
            let hi = lo + side - 1;
            if lo <= 0 && hi >= 0 {
                0
            } else {
                lo.abs().min(hi.abs())
            }
        };
        let g = &self.geometry;
        let along = |n: usize, d: i32| n.saturating_sub(d as usize);
        let largest = along(g.rows, nearest(r0)) * along(g.cols, nearest(c0));
        (largest as f64, overlap_cells(g, r0, c0))
    }
}

impl SetBound for BasedSearch<'_, '_> {
    fn bound(&self, r0: i32, c0: i32, level: usize, need: Need) -> Option<f64> {
        let (largest, own) = self.overlaps(r0, c0, 1 << level);
        // A base-2 score below this cannot reach `need` in base b; the slack covers the
        // rounding of the division (pruning less never changes the result).
        let target = (need.score - self.c2 * largest) / self.c1;
        let inner_need = Need {
            score: target - 1e-9 * (1.0 + target.abs()),
            strict: false,
        };
        let s2 = self.inner.bound(r0, c0, level, inner_need)?;
        Some(if level == 0 {
            self.c1 * s2 + self.c2 * own as f64
        } else {
            let b = self.c1 * s2 + self.c2 * largest;
            b + 1e-9 * (1.0 + b.abs())
        })
    }
}

/// Registers two prepared grids both ways with the Moravec/Blackwell match in base `base`:
/// exactly `(reference(a, b), reference(b, a))` of
/// [`register_moravec_blackwell_base_naive`], by one branch and bound.
///
/// Errors when the grids differ in geometry.
pub fn register_moravec_blackwell_base_pair(
    a: &MbGrid,
    b: &MbGrid,
    window: RegistrationWindow,
    base: MbLogBase,
) -> Result<(Registration, Registration), LearnerError> {
    if base == MbLogBase::Two {
        return crate::register_moravec_blackwell_pair(a, b, window);
    }
    let search = PairBound::checked(a, b, window)?;
    let (c1, c2) = base.coefficients();
    let based = BasedSearch {
        inner: &search,
        c1,
        c2,
        geometry: *a.geometry(),
    };
    let mut hint = search.hints();
    hint.push((0, 0));
    let (rows, cols) = search.window();
    let (ab, ba) = best_shift_pair_hinted(&based, rows, cols, &hint);
    let reg = |(score, d_row, d_col): (f64, i32, i32)| Registration {
        score,
        shift_rows: d_row,
        shift_cols: d_col,
        overlap_cells: overlap_cells(a.geometry(), d_row, d_col),
    };
    Ok((reg(ab), reg(ba)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_turn_base_2_into_the_literal_term() {
        for base in MbLogBase::ALL {
            let b: f64 = match base {
                MbLogBase::Two => 2.0,
                MbLogBase::E => std::f64::consts::E,
                MbLogBase::Ten => 10.0,
            };
            for x in [-0.9, -0.3, 0.0, 0.2, 0.95] {
                let literal = ((1.0 + x) / 2.0f64).ln() / b.ln() + 1.0;
                let via = base.score((1.0f64 + x).log2(), 1);
                assert!(
                    (literal - via).abs() < 1e-12,
                    "{base:?} {x}: {literal} {via}"
                );
            }
        }
        assert_eq!(MbLogBase::Two.coefficients(), (1.0, 0.0));
        let (_, c2) = MbLogBase::E.coefficients();
        assert!((c2 - (1.0 - std::f64::consts::LN_2)).abs() < 1e-15);
    }
}
