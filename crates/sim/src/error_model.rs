//! The distributions of the simulator's random errors: [`ErrorModel`] names one (uniform or
//! Gaussian), [`standard_normal`] draws the Gaussian's deviates. The sonar's range error and the
//! compass's heading error both use them, so they live below both.

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// The distribution of a random error of magnitude `a`: the sonar's multiplicative range error
/// (`r · (1 + e)`, `a` = `error`) or the compass's heading error (`a` = `error_deg`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ErrorModel {
    /// `e ~ U(−a, +a)`: the default, bounded by ±a.
    #[default]
    Uniform,
    /// `e ~ N(0, a²)`: standard deviation `a`, unbounded.
    Gaussian,
}

/// A standard normal deviate by the Box–Muller transform.
pub fn standard_normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}
