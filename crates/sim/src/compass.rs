//! The robot's compass and its error: the heading the robot believes is the true heading plus
//! an error drawn once per grid (the extension the paper names in §3 and footnote 4).
//!
//! The error rotates the whole grid against the world: build the grid from
//! `placelearn_grid::readings_in_believed_frame(readings, first_position, error_rad)`.

use crate::error::{SimError, invalid};
use crate::error_model::{ErrorModel, standard_normal};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// Largest compass error magnitude accepted, degrees.
pub const MAX_COMPASS_ERROR_DEG: f64 = 180.0;

/// How wrong the robot's compass is: per grid, believed heading = true heading + `e`, with `e`
/// drawn from `error_model` of magnitude `error_deg`.
///
/// - `uniform` (the default): `e ~ U(−error_deg, +error_deg)`, bounded by ±`error_deg`;
/// - `gaussian`: `e ~ N(0, error_deg²)`, standard deviation `error_deg`, unbounded.
///
/// `error_deg = 0` (the default) is a perfect compass, the paper's assumption: every draw is
/// exactly 0 and consumes nothing from the generator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Compass {
    /// Magnitude of the heading error, degrees: the half-width of the uniform error or the
    /// standard deviation of the Gaussian one, in `[0, 180]`.
    pub error_deg: f64,
    /// Distribution of the heading error.
    pub error_model: ErrorModel,
}

impl Compass {
    /// A perfect compass (no error).
    pub const fn perfect() -> Self {
        Self {
            error_deg: 0.0,
            error_model: ErrorModel::Uniform,
        }
    }

    /// Checks `error_deg` ∈ [0, 180].
    pub fn validate(&self) -> Result<(), SimError> {
        if !(self.error_deg.is_finite() && (0.0..=MAX_COMPASS_ERROR_DEG).contains(&self.error_deg))
        {
            return Err(invalid(
                "error_deg",
                self.error_deg,
                "0 ≤ error_deg ≤ 180 (degrees)",
            ));
        }
        Ok(())
    }

    /// Draws one grid's heading error in degrees (counter-clockwise positive) from `rng`.
    ///
    /// With `error_deg = 0` the error is exactly 0 and `rng` is not touched.
    pub fn draw_error_deg<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        if self.error_deg == 0.0 {
            return 0.0;
        }
        match self.error_model {
            ErrorModel::Uniform => rng.random_range(-self.error_deg..=self.error_deg),
            ErrorModel::Gaussian => self.error_deg * standard_normal(rng),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_perfect_compass_draws_zero_and_leaves_the_generator_alone() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let before = rng.clone();
        assert_eq!(Compass::perfect().draw_error_deg(&mut rng), 0.0);
        let gaussian = Compass {
            error_model: ErrorModel::Gaussian,
            ..Compass::default()
        };
        assert_eq!(gaussian.draw_error_deg(&mut rng), 0.0);
        assert_eq!(rng, before);
    }

    #[test]
    fn uniform_errors_stay_within_bounds_and_spread_over_them() {
        let compass = Compass {
            error_deg: 5.0,
            error_model: ErrorModel::Uniform,
        };
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let draws: Vec<f64> = (0..4000)
            .map(|_| compass.draw_error_deg(&mut rng))
            .collect();
        assert!(draws.iter().all(|e| e.abs() <= 5.0));
        let mean = draws.iter().sum::<f64>() / draws.len() as f64;
        let var = draws.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / draws.len() as f64;
        assert!(mean.abs() < 0.2, "mean {mean}");
        // U(−a, a) has variance a²/3.
        assert!((var - 25.0 / 3.0).abs() < 0.6, "variance {var}");
    }

    #[test]
    fn gaussian_errors_have_the_standard_deviation_and_are_seeded() {
        let compass = Compass {
            error_deg: 2.0,
            error_model: ErrorModel::Gaussian,
        };
        let draw = |seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            (0..4000)
                .map(|_| compass.draw_error_deg(&mut rng))
                .collect::<Vec<f64>>()
        };
        let draws = draw(11);
        assert_eq!(draws, draw(11));
        let mean = draws.iter().sum::<f64>() / draws.len() as f64;
        let sd =
            (draws.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / draws.len() as f64).sqrt();
        assert!(mean.abs() < 0.15, "mean {mean}");
        assert!((sd - 2.0).abs() < 0.1, "sd {sd}");
        assert!(draws.iter().any(|e| e.abs() > 4.0), "no tail");
    }

    #[test]
    fn out_of_range_errors_are_refused() {
        for bad in [-1.0, 180.5, f64::NAN, f64::INFINITY] {
            let err = Compass {
                error_deg: bad,
                ..Compass::default()
            }
            .validate()
            .unwrap_err()
            .to_string();
            assert!(err.contains("error_deg") && err.contains("180"), "{err}");
        }
        for good in [0.0, 2.5, 180.0] {
            assert!(
                Compass {
                    error_deg: good,
                    ..Compass::default()
                }
                .validate()
                .is_ok()
            );
        }
    }
}
