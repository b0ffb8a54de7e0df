//! A small model of the cases a place needs, fitted on the studies that record coverage and
//! tested on the studies marked `predicts = true`, which it never sees while fitting:
//!
//! accuracy = 1/k + (1 − 1/k) · σ(b₀ + b₁ · ln(cases per place per m² of place) + b₂ · log₂ k)
//!
//! (σ the logistic function): the chance level of k places, and above it a logistic in the
//! coverage density and the number of places. Fitted by least squares on the logit of the
//! accuracy above chance, one point per condition and number of stored cases (one-position
//! grids where a study has both), on the pooled curves.

use crate::experiment::file::{Condition, Experiment};
use crate::protocol::measure::Measure;
use crate::protocol::rows::{CurveRow, curve};
use crate::protocol::{density, place_area_m2};
use crate::study::results::{StudyOutcome, StudyResults};

/// The logit's argument is clamped to this distance from 0 and 1.
const CLAMP: f64 = 0.005;

/// One observation: coverage density, number of places, accuracy.
pub(crate) type Point = (f64, usize, f64);

/// The fitted coefficients `[b₀, b₁, b₂]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CoverageModel(pub [f64; 3]);

fn features(density: f64, k: usize) -> [f64; 3] {
    [1.0, density.ln(), (k as f64).log2()]
}

impl CoverageModel {
    /// The least-squares fit on `points` (density > 0), or `None` when the normal equations are
    /// singular (fewer than three independent points).
    pub(crate) fn fit(points: &[Point]) -> Option<Self> {
        let mut a = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for &(density, k, accuracy) in points.iter().filter(|p| p.0 > 0.0 && p.1 >= 2) {
            let chance = 1.0 / k as f64;
            let above = ((accuracy - chance) / (1.0 - chance)).clamp(CLAMP, 1.0 - CLAMP);
            let y = (above / (1.0 - above)).ln();
            let x = features(density, k);
            for i in 0..3 {
                b[i] += x[i] * y;
                for j in 0..3 {
                    a[i][j] += x[i] * x[j];
                }
            }
        }
        solve(a, b).map(CoverageModel)
    }

    /// The predicted accuracy at `density` cases per place per m² among `k` places.
    pub(crate) fn predict(&self, density: f64, k: usize) -> f64 {
        let x = features(density, k);
        let z: f64 = self.0.iter().zip(x).map(|(b, x)| b * x).sum();
        let chance = 1.0 / k as f64;
        chance + (1.0 - chance) / (1.0 + (-z).exp())
    }
}

/// Solves `a · x = b` by Gaussian elimination with partial pivoting.
fn solve(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
    for col in 0..3 {
        let pivot = (col..3).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() < 1e-12 {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        let pivot_row = a[col];
        for row in col + 1..3 {
            let f = a[row][col] / pivot_row[col];
            for (x, p) in a[row].iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 3];
    for row in (0..3).rev() {
        let rest: f64 = (row + 1..3).map(|c| a[row][c] * x[c]).sum();
        x[row] = (b[row] - rest) / a[row][row];
    }
    Some(x)
}

/// A study's conditions that record coverage (`protocol.coverage`), one-position grids where
/// the study has both, by increasing number of places: the conditions of the report's
/// cases-needed section and of this model.
pub(crate) fn coverage_conditions(results: &StudyResults) -> Vec<(&Condition, &[CurveRow])> {
    let recorded: Vec<(&Condition, &[CurveRow])> = results
        .conditions
        .iter()
        .filter(|(_, rows)| place_area_m2(rows).is_some())
        .map(|(c, rows)| (c, rows.as_slice()))
        .collect();
    let one = recorded
        .iter()
        .any(|(c, _)| c.settings.strategy().positions == 1);
    let mut chosen: Vec<(&Condition, &[CurveRow])> = recorded
        .into_iter()
        .filter(|(c, _)| !one || c.settings.strategy().positions == 1)
        .collect();
    chosen.sort_by_key(|(c, _)| c.settings.protocol().places_per_run());
    chosen
}

/// A condition's points: the pooled accuracy after each number of stored cases at the coverage
/// density it gives.
fn points(c: &Condition, rows: &[CurveRow]) -> Vec<Point> {
    let k = c.settings.protocol().places_per_run();
    let Some(area) = place_area_m2(rows) else {
        return Vec::new();
    };
    curve(rows, Measure::Accuracy)
        .into_iter()
        .map(|p| (density(p.n_train as f64, k, area), k, p.mean))
        .collect()
}

/// The model fitted on every study that records coverage and does not predict.
pub(crate) fn fit_on(outcomes: &[(Experiment, StudyOutcome)]) -> Option<(CoverageModel, usize)> {
    let points: Vec<Point> = outcomes
        .iter()
        .filter(|(e, _)| !e.file.predicts)
        .flat_map(|(_, o)| coverage_conditions(&o.results))
        .flat_map(|(c, rows)| points(c, rows))
        .collect();
    Some((CoverageModel::fit(&points)?, points.len()))
}

/// One table row per condition of every study marked `predicts`: its coverage density after
/// the last case, the measured and the predicted accuracy there, and the mean absolute error
/// over the whole curve, in points.
pub(crate) fn prediction_rows(
    model: &CoverageModel,
    outcomes: &[(Experiment, StudyOutcome)],
) -> Vec<String> {
    outcomes
        .iter()
        .filter(|(e, _)| e.file.predicts)
        .flat_map(|(e, o)| {
            coverage_conditions(&o.results)
                .into_iter()
                .enumerate()
                .filter_map(move |(i, (c, rows))| {
                    let p = points(c, rows);
                    let &(density, k, measured) = p.last()?;
                    let error = p
                        .iter()
                        .map(|&(d, k, a)| (model.predict(d, k) - a).abs())
                        .sum::<f64>()
                        / p.len() as f64;
                    Some(format!(
                        "| {} | {k} | {density:.2} | {:.1}% | {:.1}% | {:.1} |",
                        if i == 0 { e.file.title.as_str() } else { "″" },
                        100.0 * measured,
                        100.0 * model.predict(density, k),
                        100.0 * error
                    ))
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_model_recovers_the_coefficients_it_was_drawn_from() {
        let truth = CoverageModel([1.5, 0.8, -0.6]);
        let points: Vec<Point> = [2usize, 4, 8, 16]
            .iter()
            .flat_map(|&k| {
                [0.05, 0.1, 0.2, 0.4, 0.8]
                    .iter()
                    .map(move |&d| (d, k, truth.predict(d, k)))
            })
            .collect();
        let fitted = CoverageModel::fit(&points).expect("a fit");
        for (f, t) in fitted.0.iter().zip(truth.0) {
            assert!((f - t).abs() < 1e-9, "{fitted:?}");
        }
        // Chance at no coverage, near 1 at much.
        assert!((truth.predict(1e-9, 4) - 0.25).abs() < 1e-6);
        assert!(truth.predict(1e6, 4) > 0.999);
        // One k only: log₂ k is collinear with the constant.
        let flat: Vec<Point> = points.iter().filter(|p| p.1 == 4).copied().collect();
        assert_eq!(CoverageModel::fit(&flat), None);
    }
}
