//! The paper's ternary cell match `F` (docs/DECISIONS.md §4).

use crate::cell_match::CellMatch;
use crate::error::{LearnerError, invalid};

/// Default confidence threshold τ = 2/3 on the certainty `c = 2p − 1` (p > 5/6 or p < 1/6).
pub const DEFAULT_TAU: f32 = 2.0 / 3.0;

/// Checks that a confidence threshold lies in the open interval (0, 1).
pub fn validate_tau(tau: f32) -> Result<(), LearnerError> {
    if tau.is_finite() && tau > 0.0 && tau < 1.0 {
        Ok(())
    } else {
        Err(invalid("tau", tau, "0 < tau < 1"))
    }
}

/// The log-odds threshold equivalent to a certainty threshold τ: `ln((1 + τ)/(1 − τ))`.
///
/// A cell's certainty `c = 2p − 1 = tanh(L/2)` exceeds τ exactly when its log-odds `L` exceeds
/// this value. It is computed in `f64` and rounded once to `f32`; every classification in this
/// crate compares log-odds against this one rounded number, so the naive and fast paths can
/// never disagree on a cell near the boundary.
pub fn log_odds_threshold(tau: f32) -> f32 {
    let t = f64::from(tau);
    ((1.0 + t) / (1.0 - t)).ln() as f32
}

/// Classifies a cell given a precomputed [`log_odds_threshold`]: `+1` confident occupied
/// (`L > threshold`), `−1` confident empty (`L < −threshold`), `0` unsure.
#[inline]
pub fn classify_with_threshold(log_odds: f32, threshold: f32) -> i8 {
    if log_odds > threshold {
        1
    } else if log_odds < -threshold {
        -1
    } else {
        0
    }
}

/// Classifies a cell by certainty threshold τ: `+1` if `c > τ`, `−1` if `c < −τ`, else `0`.
pub fn classify(log_odds: f32, tau: f32) -> i8 {
    classify_with_threshold(log_odds, log_odds_threshold(tau))
}

/// The paper's match `F(s, l) = s·l` with `s, l ∈ {−1, 0, +1}` the ternary classes of the two
/// cells: +1 when both are confident the same way, −1 when confident opposite ways, else 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TernaryMatch {
    /// Confidence threshold on the certainty `c = 2p − 1`, in (0, 1).
    pub tau: f32,
}

impl Default for TernaryMatch {
    fn default() -> Self {
        Self { tau: DEFAULT_TAU }
    }
}

impl TernaryMatch {
    /// A ternary match with threshold `tau`, checked to lie in (0, 1).
    pub fn new(tau: f32) -> Result<Self, LearnerError> {
        validate_tau(tau)?;
        Ok(Self { tau })
    }

    /// Checks the threshold (key `learner.tau`, allowed range 0 < tau < 1).
    pub fn validate(&self) -> Result<(), LearnerError> {
        validate_tau(self.tau)
    }
}

impl CellMatch for TernaryMatch {
    fn name(&self) -> &'static str {
        "ternary"
    }

    fn cell_score(&self, short_log_odds: f32, stored_log_odds: f32) -> f64 {
        let threshold = log_odds_threshold(self.tau);
        let s = classify_with_threshold(short_log_odds, threshold);
        let l = classify_with_threshold(stored_log_odds, threshold);
        f64::from(s * l)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use placelearn_grid::probability_from_log_odds;

    #[test]
    fn threshold_matches_certainty_definition() {
        for &tau in &[0.1f32, 0.5, DEFAULT_TAU, 0.9] {
            let thr = log_odds_threshold(tau);
            for i in -400..=400 {
                let l = i as f32 * 0.01;
                if (l.abs() - thr).abs() < 1e-4 {
                    continue; // rounding of the boundary itself
                }
                let c = 2.0 * f64::from(probability_from_log_odds(l)) - 1.0;
                let expected = if c > f64::from(tau) {
                    1
                } else if c < -f64::from(tau) {
                    -1
                } else {
                    0
                };
                assert_eq!(classify(l, tau), expected, "tau {tau} l {l}");
            }
        }
        assert!((log_odds_threshold(DEFAULT_TAU) - 5f32.ln()).abs() < 1e-6);
    }

    #[test]
    fn f_is_product_of_classes() {
        let m = TernaryMatch::default();
        assert_eq!(m.cell_score(3.0, 3.0), 1.0);
        assert_eq!(m.cell_score(-3.0, -3.0), 1.0);
        assert_eq!(m.cell_score(3.0, -3.0), -1.0);
        assert_eq!(m.cell_score(3.0, 0.5), 0.0);
        assert_eq!(m.cell_score(0.0, -3.0), 0.0);
        // Exactly at the threshold is unsure.
        let thr = log_odds_threshold(m.tau);
        assert_eq!(m.cell_score(thr, thr), 0.0);
    }

    #[test]
    fn tau_is_validated() {
        for bad in [0.0f32, 1.0, -0.5, 1.5, f32::NAN, f32::INFINITY] {
            let err = TernaryMatch::new(bad).unwrap_err().to_string();
            assert!(err.contains("invalid tau"), "{err}");
            assert!(err.contains("0 < tau < 1"), "{err}");
        }
        assert!(TernaryMatch::new(0.5).is_ok());
    }
}
