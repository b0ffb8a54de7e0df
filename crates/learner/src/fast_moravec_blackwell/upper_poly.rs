//! A polynomial `p(x) = Σ p_j·x^j` that lies above `log2(1 + x)` on `[−X, X]`: the spectral
//! bound's term for a pair of cells that are both below the grids' saturation, where `x = a·b`
//! and `p(a·b) = Σ_j a^j·(p_j·b^j)` splits into `DEGREE + 1` correlations.
//!
//! The polynomial is the Chebyshev projection of `log2(1 + x)` on `[−X, X]` (near the best
//! uniform approximation of its degree), raised by its largest shortfall. The shortfall is
//! measured on a uniform grid of spacing `h` and raised by `L·h/2`, `L` a bound on the slope of
//! `log2(1 + x) − q(x)` over the interval, so that it holds between the samples too: the result
//! is above `log2(1 + x)` everywhere on `[−X, X]`, not only where it was sampled.

use std::sync::{Arc, Mutex};

/// Degree of the polynomial (the spectral bound has `DEGREE + 1` correlations for it).
pub(super) const DEGREE: usize = 3;

/// The most the sampled shortfall may miss between samples (the spacing is chosen for it).
const BETWEEN_SAMPLES: f64 = 1e-3;

/// More than the rounding of one evaluation of `log2(1 + x)` or of the polynomial in `f64`.
const EVALUATION_SLACK: f64 = 1e-12;

/// Most samples taken (beyond, the spacing is widened and the margin with it: near `X = 1` the
/// slope of `log2(1 + x)` is large and the polynomial looser, but still above the term). At
/// the default saturation 2.6·10⁴ samples are enough.
const MAX_SAMPLES: usize = 1 << 16;

/// Most intervals whose polynomial is kept (grids that never reach their clamp each have their
/// own saturation).
const CACHED: usize = 64;

/// Chebyshev nodes of the projection.
const NODES: usize = 256;

/// An upper polynomial of `log2(1 + x)` on `[−x_max, x_max]`.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct UpperPoly {
    /// Monomial coefficients `p_0 ..= p_DEGREE`.
    pub coef: [f64; DEGREE + 1],
    /// At least the most `p` exceeds `log2(1 + x)` on `[−X, X]` (how loose the bound is): the
    /// most on the samples, plus what the slope allows between them.
    pub excess: f64,
}

fn term(x: f64) -> f64 {
    x.ln_1p() * std::f64::consts::LOG2_E
}

fn eval(coef: &[f64], x: f64) -> f64 {
    coef.iter().rev().fold(0.0, |acc, &c| acc * x + c)
}

impl UpperPoly {
    /// The upper polynomial for `[−x_max, x_max]`, `0 < x_max < 1` (`None` otherwise).
    /// Computed once per `x_max` and shared.
    pub fn shared(x_max: f64) -> Option<Arc<Self>> {
        static CACHE: Mutex<Vec<(u64, Arc<UpperPoly>)>> = Mutex::new(Vec::new());
        if !(x_max > 0.0 && x_max < 1.0) {
            return None;
        }
        let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, p)) = cache.iter().find(|(bits, _)| *bits == x_max.to_bits()) {
            return Some(p.clone());
        }
        let p = Arc::new(Self::new(x_max));
        if cache.len() == CACHED {
            cache.remove(0);
        }
        cache.push((x_max.to_bits(), p.clone()));
        Some(p)
    }

    /// Builds the polynomial (see the module doc).
    fn new(x_max: f64) -> Self {
        let q = chebyshev_projection(x_max);
        // Slope bound of log2(1 + x) − q(x) on [−X, X].
        let term_slope = std::f64::consts::LOG2_E / (1.0 - x_max);
        let q_slope: f64 = (1..=DEGREE)
            .map(|j| j as f64 * q[j].abs() * x_max.powi(j as i32 - 1))
            .sum();
        let slope = term_slope + q_slope;
        let samples =
            ((2.0 * x_max * slope / (2.0 * BETWEEN_SAMPLES)).ceil() as usize).clamp(2, MAX_SAMPLES);
        let h = 2.0 * x_max / (samples - 1) as f64;
        let shortfall = (0..samples)
            .map(|i| {
                let x = (-x_max + i as f64 * h).min(x_max);
                term(x) - eval(&q, x)
            })
            .fold(f64::NEG_INFINITY, f64::max);
        // The samples `−X + i·h` are rounded in f64, so a point may lie a few ulps of X more
        // than h/2 from the nearest one.
        let spacing = h / 2.0 + 4.0 * f64::EPSILON * x_max;
        let lift = shortfall + slope * spacing + 2.0 * EVALUATION_SLACK;
        let mut coef = q;
        coef[0] += lift;
        let sampled = (0..samples)
            .map(|i| {
                let x = (-x_max + i as f64 * h).min(x_max);
                eval(&coef, x) - term(x)
            })
            .fold(0.0, f64::max);
        Self {
            coef,
            excess: sampled + slope * spacing + 2.0 * EVALUATION_SLACK,
        }
    }

    /// `p(x)`.
    #[cfg(test)]
    pub fn at(&self, x: f64) -> f64 {
        eval(&self.coef, x)
    }
}

/// Monomial coefficients of the degree-`DEGREE` Chebyshev projection of `log2(1 + x)` on
/// `[−x_max, x_max]`, from its values at [`NODES`] Chebyshev nodes.
fn chebyshev_projection(x_max: f64) -> [f64; DEGREE + 1] {
    let n = NODES as f64;
    let nodes: Vec<f64> = (0..NODES)
        .map(|i| (std::f64::consts::PI * (i as f64 + 0.5) / n).cos())
        .collect();
    // Chebyshev coefficients c_k in t = x / x_max.
    let cheb: Vec<f64> = (0..=DEGREE)
        .map(|k| {
            let s: f64 = nodes
                .iter()
                .enumerate()
                .map(|(i, &t)| {
                    let angle = std::f64::consts::PI * k as f64 * (i as f64 + 0.5) / n;
                    term(t * x_max) * angle.cos()
                })
                .sum();
            s * if k == 0 { 1.0 } else { 2.0 } / n
        })
        .collect();
    // T_k(t) as monomials in t, by T_{k+1} = 2t·T_k − T_{k−1}.
    let mut t_prev = [0.0; DEGREE + 1];
    let mut t_here = [0.0; DEGREE + 1];
    t_prev[0] = 1.0;
    t_here[1] = 1.0;
    let mut in_t = [0.0; DEGREE + 1];
    for (k, &c) in cheb.iter().enumerate() {
        let tk = match k {
            0 => t_prev,
            1 => t_here,
            _ => {
                let mut next = [0.0; DEGREE + 1];
                for j in 0..DEGREE {
                    next[j + 1] += 2.0 * t_here[j];
                }
                for j in 0..=DEGREE {
                    next[j] -= t_prev[j];
                }
                t_prev = t_here;
                t_here = next;
                next
            }
        };
        for j in 0..=DEGREE {
            in_t[j] += c * tk[j];
        }
    }
    // From t = x / x_max to x.
    let mut coef = [0.0; DEGREE + 1];
    for j in 0..=DEGREE {
        coef[j] = in_t[j] / x_max.powi(j as i32);
    }
    coef
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lies_above_the_term_everywhere_and_close_to_it() {
        let c = 2.0f64.tanh();
        for x_max in [0.1, 0.5, c * c, 0.99] {
            let p = UpperPoly::shared(x_max).unwrap();
            // A finer grid than the one it was built on, offset from it, and the ends.
            let n = 1_000_003;
            for i in 0..=n {
                let x = -x_max + 2.0 * x_max * i as f64 / n as f64;
                assert!(p.at(x) >= term(x), "x_max {x_max}, x {x}");
            }
            assert!(p.at(x_max) >= term(x_max) && p.at(-x_max) >= term(-x_max));
            if x_max <= c * c {
                // The lifted Chebyshev projection of degree 3 is at most 0.59 above the term
                // at the default saturation (the best uniform fit of its degree, lifted: 0.44).
                assert!(p.excess < 0.6, "x_max {x_max}: excess {}", p.excess);
            }
        }
    }

    #[test]
    fn is_shared_per_interval_and_refuses_bad_ones() {
        let a = UpperPoly::shared(0.5).unwrap();
        let b = UpperPoly::shared(0.5).unwrap();
        assert!(Arc::ptr_eq(&a, &b));
        assert!(UpperPoly::shared(1.0).is_none());
        assert!(UpperPoly::shared(0.0).is_none());
        assert!(UpperPoly::shared(f64::NAN).is_none());
    }
}
