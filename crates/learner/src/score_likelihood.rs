//! From registration scores to likelihoods over places (docs/DECISIONS.md §15): each place's
//! best registered score `s_k` (its nearest case, the one recognition rule within the place)
//! gives `ln L(k) = (s_k − max_j s_j) / T`, a softmax with temperature `T`; a place without a
//! stored case has likelihood 0. `T` is fitted on training grids only: each training grid
//! recognised among the others ([`LooExample`]), the `T` that gives the true places the highest
//! total log-probability under the softmax wins, searched over `scale · 10^(k/8)`,
//! `k = −24 … 16`, where `scale` is the mean spread (best minus worst score) of the examples
//! (ties to the larger `T`, the flatter likelihood).

use crate::error::LearnerError;

/// One training grid recognised among the other training grids: each place's best score
/// (`None` for a place with no other case) and the grid's true place.
#[derive(Debug, Clone, PartialEq)]
pub struct LooExample {
    /// Per place, the best registered score of its cases (the grid itself left out).
    pub best_scores: Vec<Option<f64>>,
    /// The grid's true place.
    pub place: usize,
}

/// A softmax of the per-place best scores with a temperature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScoreLikelihood {
    temperature: f64,
}

/// `ln Σ exp(x)` of finite-or-−∞ values (−∞ when every value is −∞).
pub(crate) fn log_sum_exp(values: impl Iterator<Item = f64> + Clone) -> f64 {
    let max = values.clone().fold(f64::NEG_INFINITY, f64::max);
    if max == f64::NEG_INFINITY {
        return max;
    }
    max + values.map(|v| (v - max).exp()).sum::<f64>().ln()
}

impl ScoreLikelihood {
    /// A softmax with temperature `temperature` (finite, > 0), in score units.
    pub fn new(temperature: f64) -> Result<Self, LearnerError> {
        if !(temperature.is_finite() && temperature > 0.0) {
            return Err(LearnerError::InvalidParameter {
                key: "temperature",
                value: temperature.to_string(),
                allowed: "finite and > 0",
            });
        }
        Ok(Self { temperature })
    }

    /// The temperature, in score units.
    pub fn temperature(&self) -> f64 {
        self.temperature
    }

    /// `ln L(k)` of each place: `(s_k − max s) / T`, −∞ for a place without a score.
    pub fn log_likelihoods(&self, best_scores: &[Option<f64>]) -> Vec<f64> {
        let max = best_scores
            .iter()
            .flatten()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        best_scores
            .iter()
            .map(|s| match s {
                Some(s) => (s - max) / self.temperature,
                None => f64::NEG_INFINITY,
            })
            .collect()
    }

    /// The total log-probability of the examples' true places under the softmax.
    fn log_probability(&self, examples: &[LooExample]) -> f64 {
        examples
            .iter()
            .map(|e| {
                let l = self.log_likelihoods(&e.best_scores);
                l[e.place] - log_sum_exp(l.iter().copied())
            })
            .sum()
    }

    /// The temperature fitted on `examples` (see the module); examples whose true place has no
    /// score are left out. With no usable example, or scores without spread, `T = 1`.
    pub fn fitted(examples: &[LooExample]) -> Self {
        let usable: Vec<LooExample> = examples
            .iter()
            .filter(|e| e.best_scores.get(e.place).is_some_and(Option::is_some))
            .cloned()
            .collect();
        let spreads: Vec<f64> = usable
            .iter()
            .map(|e| {
                let s = e.best_scores.iter().flatten();
                s.clone().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
                    - s.fold(f64::INFINITY, |a, &b| a.min(b))
            })
            .collect();
        let scale = spreads.iter().sum::<f64>() / spreads.len().max(1) as f64;
        if usable.is_empty() || !(scale.is_finite() && scale > 0.0) {
            return Self { temperature: 1.0 };
        }
        let mut best = (f64::NEG_INFINITY, Self { temperature: scale });
        for k in -24..=16 {
            let candidate = Self {
                temperature: scale * 10f64.powf(f64::from(k) / 8.0),
            };
            let p = candidate.log_probability(&usable);
            if p >= best.0 {
                best = (p, candidate);
            }
        }
        best.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example(scores: &[f64], place: usize) -> LooExample {
        LooExample {
            best_scores: scores.iter().map(|&s| Some(s)).collect(),
            place,
        }
    }

    #[test]
    fn the_best_place_has_log_likelihood_zero_and_a_missing_one_minus_infinity() {
        let l = ScoreLikelihood::new(2.0).unwrap();
        assert_eq!(
            l.log_likelihoods(&[Some(10.0), None, Some(6.0)]),
            vec![0.0, f64::NEG_INFINITY, -2.0]
        );
    }

    #[test]
    fn separable_examples_fit_a_cold_softmax_and_random_ones_a_warm_one() {
        // The true place always scores best by 10: the colder the better.
        let clean = vec![example(&[20.0, 10.0, 0.0], 0); 6];
        let cold = ScoreLikelihood::fitted(&clean);
        // The true place is best only a third of the time: a flatter softmax.
        let mixed: Vec<_> = (0..6).map(|i| example(&[20.0, 10.0, 0.0], i % 3)).collect();
        let warm = ScoreLikelihood::fitted(&mixed);
        assert!(cold.temperature() < warm.temperature());
        // Colder than a tenth of the spread (colder still changes no probability in f64, and
        // ties go to the warmer).
        assert!(cold.temperature() < 2.0, "{}", cold.temperature());
    }

    #[test]
    fn no_usable_example_gives_temperature_one_and_bad_temperatures_are_refused() {
        let none = LooExample {
            best_scores: vec![Some(1.0), None],
            place: 1,
        };
        assert_eq!(ScoreLikelihood::fitted(&[none]).temperature(), 1.0);
        assert!(ScoreLikelihood::new(0.0).is_err());
        assert!(ScoreLikelihood::new(f64::INFINITY).is_err());
    }

    #[test]
    fn log_sum_exp_of_nothing_is_minus_infinity() {
        assert_eq!(
            log_sum_exp([f64::NEG_INFINITY].into_iter()),
            f64::NEG_INFINITY
        );
        assert!((log_sum_exp([0.0, 0.0].into_iter()) - 2f64.ln()).abs() < 1e-12);
    }
}
