//! The components of the spectral bound (`spectra.rs`): the term `log2(1 + a·b)` of a pair of
//! cells, a short-term certainty `a` against a stored one `b`, split at a grid's saturation `c`
//! into [`COMPONENTS`] products `short(k, a)·stored(k, b)` whose sum is at least the term (see
//! `spectra.rs` for why). Both the transforms (`spectra.rs`) and their quantized storage
//! (`quantized.rs`) are laid out by this count, so it lives below both.

use super::upper_poly::{DEGREE, UpperPoly};
use crate::moravec_blackwell::mb_term;

/// Correlations summed by the bound: four for pairs with a saturated cell, `DEGREE + 1` for the
/// upper polynomial of the pairs of unsaturated cells.
pub(super) const COMPONENTS: usize = 4 + DEGREE + 1;

/// One grid's split at its saturation `c`, with the upper polynomial for `|a·b| < c²`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Split<'a> {
    saturation: f64,
    poly: &'a UpperPoly,
}

impl<'a> Split<'a> {
    /// The split at `saturation`, with `poly` the upper polynomial on `[−c², c²]`.
    pub fn new(saturation: f64, poly: &'a UpperPoly) -> Self {
        Self { saturation, poly }
    }

    /// Whether a certainty is off the prior and not at the saturation `±c`.
    pub fn unsaturated(&self, a: f64) -> bool {
        a != 0.0 && a.abs() != self.saturation
    }

    /// Component `k` of the short-term grid's certainty `a`.
    pub fn short(&self, k: usize, a: f64) -> f64 {
        let c = self.saturation;
        match k {
            0 => f64::from(u8::from(a == c)),
            1 => f64::from(u8::from(a == -c)),
            2 if self.unsaturated(a) => mb_term(a, c),
            3 if self.unsaturated(a) => mb_term(a, -c),
            j if j >= 4 && self.unsaturated(a) => a.powi((j - 4) as i32),
            _ => 0.0,
        }
    }

    /// Component `k` of the stored grid's certainty `b`.
    pub fn stored(&self, k: usize, b: f64) -> f64 {
        let c = self.saturation;
        match k {
            0 => mb_term(c, b),
            1 => mb_term(-c, b),
            2 => f64::from(u8::from(b == c)),
            3 => f64::from(u8::from(b == -c)),
            j if j >= 4 && self.unsaturated(b) => self.poly.coef[j - 4] * b.powi((j - 4) as i32),
            _ => 0.0,
        }
    }
}
