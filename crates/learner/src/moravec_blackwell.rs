//! The Moravec/Blackwell match, the comparison metric (docs/DECISIONS.md §4).

use crate::cell_match::CellMatch;

/// Largest certainty magnitude used by the Moravec/Blackwell term: probabilities are clamped to
/// `[(1 − MAX)/2, (1 + MAX)/2]`, i.e. away from 0 and 1, so the logarithm stays finite whatever
/// the grid's own clamp. Grids with the default clamp (|L| ≤ 4, |c| ≤ 0.964) never reach it.
pub const MB_MAX_CERTAINTY: f64 = 1.0 - 1e-6;

/// Certainty `c = 2p − 1 = tanh(L/2)` of a cell with log-odds `L`, in `f64`, clamped to
/// `±MB_MAX_CERTAINTY`. Exactly 0 at the prior (L = 0).
#[inline]
pub fn mb_certainty(log_odds: f32) -> f64 {
    (f64::from(log_odds) * 0.5)
        .tanh()
        .clamp(-MB_MAX_CERTAINTY, MB_MAX_CERTAINTY)
}

/// The Moravec/Blackwell term of two cells given by their certainties `a = 2S − 1`,
/// `b = 2L − 1`.
///
/// With `S = (1 + a)/2` and `L = (1 + b)/2`, the paper's `log2[S·L + (1−S)(1−L)] + 1` equals
/// `log2[(1 + a·b)/2] + 1 = log2(1 + a·b)`, the form computed here (it loses no precision near
/// `S·L + (1−S)(1−L) = 1/2`). The term is defined as exactly 0 when either certainty is exactly
/// 0 (a cell at the prior): mathematically it is 0 there anyway (S = 1/2 makes the bracket 1/2),
/// and defining it so is what lets the fast path skip unknown cells without changing a single
/// bit of the sum.
#[inline]
pub fn mb_term(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        0.0
    } else {
        (a * b).ln_1p() * std::f64::consts::LOG2_E
    }
}

/// Moravec & Blackwell's match: `log2[S·L + (1−S)(1−L)] + 1` per cell, with S and L the two
/// cells' probabilities of occupancy. Positive when the cells agree, negative when they
/// disagree, 0 when either is at the prior.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MoravecBlackwellMatch;

impl CellMatch for MoravecBlackwellMatch {
    fn name(&self) -> &'static str {
        "moravec-blackwell"
    }

    fn cell_score(&self, short_log_odds: f32, stored_log_odds: f32) -> f64 {
        if short_log_odds == 0.0 || stored_log_odds == 0.0 {
            return 0.0;
        }
        mb_term(mb_certainty(short_log_odds), mb_certainty(stored_log_odds))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn literal(s_lo: f32, l_lo: f32) -> f64 {
        let s = 1.0 / (1.0 + (-f64::from(s_lo)).exp());
        let l = 1.0 / (1.0 + (-f64::from(l_lo)).exp());
        (s * l + (1.0 - s) * (1.0 - l)).log2() + 1.0
    }

    #[test]
    fn equals_the_paper_formula() {
        let m = MoravecBlackwellMatch;
        for i in -8..=8 {
            for j in -8..=8 {
                let (a, b) = (i as f32 * 0.5, j as f32 * 0.5);
                let got = m.cell_score(a, b);
                let want = literal(a, b);
                assert!((got - want).abs() < 1e-12, "{a} {b}: {got} vs {want}");
            }
        }
    }

    #[test]
    fn prior_cells_score_exactly_zero_and_signs_are_right() {
        let m = MoravecBlackwellMatch;
        assert_eq!(m.cell_score(0.0, 3.0), 0.0);
        assert_eq!(m.cell_score(-3.0, 0.0), 0.0);
        assert!(m.cell_score(3.0, 3.0) > 0.0);
        assert!(m.cell_score(-3.0, -3.0) > 0.0);
        assert!(m.cell_score(3.0, -3.0) < 0.0);
        // Huge log-odds stay finite thanks to the certainty clamp.
        assert!(m.cell_score(1e6, -1e6).is_finite());
    }
}
