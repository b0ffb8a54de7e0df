//! A small model of the cases a place needs, fitted on the studies that record coverage and
//! tested on the studies marked `predicts = true`, which it never sees while fitting:
//!
//! accuracy = 1/k + (1 − 1/k) · σ(b₀ + b₁ · ln(cases per place per m² of place) + b₂ · log₂ k
//! [+ b₃ · logit(distinctiveness above chance)])
//!
//! (σ the logistic function): the chance level of k places, and above it a logistic in the
//! coverage density and the number of places, and in the second form also in how distinct the
//! places are from their grids alone (the condition's pooled leave-one-out accuracy,
//! [`Measure::LooAccuracy`], above chance). Fitted by least squares on the logit of the accuracy
//! above chance, one point per condition and number of stored cases (one-position grids where a
//! study has both), on the pooled curves.

use crate::experiment::file::{Condition, Experiment};
use crate::protocol::measure::Measure;
use crate::protocol::rows::{CurveRow, curve};
use crate::protocol::{density, place_area_m2};
use crate::study::results::{StudyOutcome, StudyResults};

/// The logit's argument is clamped to this distance from 0 and 1.
const CLAMP: f64 = 0.005;

/// One observation of a condition after some number of stored cases.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Point {
    /// Coverage density: cases per place per m² of place.
    pub density: f64,
    /// Places of a run.
    pub k: usize,
    /// The condition's leave-one-out accuracy (distinctiveness), when recorded.
    pub distinctiveness: Option<f64>,
    /// Pooled accuracy.
    pub accuracy: f64,
}

/// Which terms a model has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Terms {
    /// Coverage density and number of places.
    Coverage,
    /// Those and distinctiveness.
    WithDistinctiveness,
}

/// A fitted model: its terms and coefficients `[b₀, b₁, b₂(, b₃)]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CoverageModel {
    /// The terms.
    pub terms: Terms,
    /// The coefficients, in the order of the terms.
    pub coefficients: Vec<f64>,
}

/// The logit of `x` above the chance level of `k` places, `x` clamped away from chance and 1.
fn logit_above_chance(x: f64, k: usize) -> f64 {
    let chance = 1.0 / k as f64;
    let above = ((x - chance) / (1.0 - chance)).clamp(CLAMP, 1.0 - CLAMP);
    (above / (1.0 - above)).ln()
}

/// The features of a point, or `None` when the terms need what it lacks.
fn features(terms: Terms, p: &Point) -> Option<Vec<f64>> {
    let mut x = vec![1.0, p.density.ln(), (p.k as f64).log2()];
    if terms == Terms::WithDistinctiveness {
        x.push(logit_above_chance(p.distinctiveness?, p.k));
    }
    Some(x)
}

impl CoverageModel {
    /// The least-squares fit on `points` (density > 0, k ≥ 2; with distinctiveness, only the
    /// points that have it), or `None` when the normal equations are singular.
    pub(crate) fn fit(terms: Terms, points: &[Point]) -> Option<Self> {
        let n = match terms {
            Terms::Coverage => 3,
            Terms::WithDistinctiveness => 4,
        };
        let mut a = vec![vec![0.0; n]; n];
        let mut b = vec![0.0; n];
        for p in points.iter().filter(|p| p.density > 0.0 && p.k >= 2) {
            let Some(x) = features(terms, p) else {
                continue;
            };
            let y = logit_above_chance(p.accuracy, p.k);
            for i in 0..n {
                b[i] += x[i] * y;
                for j in 0..n {
                    a[i][j] += x[i] * x[j];
                }
            }
        }
        solve(a, b).map(|coefficients| CoverageModel {
            terms,
            coefficients,
        })
    }

    /// The predicted accuracy at a point (its accuracy unused), or `None` when the model needs a
    /// distinctiveness the point lacks.
    pub(crate) fn predict(&self, p: &Point) -> Option<f64> {
        let x = features(self.terms, p)?;
        let z: f64 = self.coefficients.iter().zip(x).map(|(b, x)| b * x).sum();
        let chance = 1.0 / p.k as f64;
        Some(chance + (1.0 - chance) / (1.0 + (-z).exp()))
    }
}

/// Solves `a · x = b` by Gaussian elimination with partial pivoting.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for col in 0..n {
        let pivot = (col..n).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() < 1e-12 {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        let pivot_row = a[col].clone();
        for row in col + 1..n {
            let f = a[row][col] / pivot_row[col];
            for (x, p) in a[row].iter_mut().zip(&pivot_row).skip(col) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let rest: f64 = (row + 1..n).map(|c| a[row][c] * x[c]).sum();
        x[row] = (b[row] - rest) / a[row][row];
    }
    Some(x)
}

/// A study's conditions that record coverage (`protocol.coverage`), one-position grids where
/// the study has both, by increasing number of places: the conditions of the report's
/// cases-needed section and of this model.
pub(crate) fn coverage_conditions(results: &StudyResults) -> Vec<(&Condition, &[CurveRow])> {
    recorded_conditions(results, false)
}

/// [`coverage_conditions`] of the control with a cap on the competing cases
/// (`protocol.competing_cases`), which is not the learner's own protocol: only those, in the
/// same order.
pub(crate) fn capped_conditions(results: &StudyResults) -> Vec<(&Condition, &[CurveRow])> {
    recorded_conditions(results, true)
}

/// The conditions that record coverage, with (`capped`) or without a cap on the competing
/// cases: one-position grids where a study has both, by increasing number of places.
fn recorded_conditions(results: &StudyResults, capped: bool) -> Vec<(&Condition, &[CurveRow])> {
    let recorded: Vec<(&Condition, &[CurveRow])> = results
        .conditions
        .iter()
        .filter(|(c, rows)| {
            place_area_m2(rows).is_some()
                && c.settings.protocol().competing_cases.is_some() == capped
        })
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
/// density it gives, with the condition's pooled distinctiveness.
fn points(c: &Condition, rows: &[CurveRow]) -> Vec<Point> {
    let k = c.settings.protocol().places_per_run();
    let Some(area) = place_area_m2(rows) else {
        return Vec::new();
    };
    let distinctiveness = rows
        .iter()
        .find(|r| r.dataset.is_none() && r.measure == Measure::LooAccuracy)
        .map(|r| r.mean);
    curve(rows, Measure::Accuracy)
        .into_iter()
        .map(|p| Point {
            density: density(p.n_train as f64, k, area),
            k,
            distinctiveness,
            accuracy: p.mean,
        })
        .collect()
}

/// The model of `terms` fitted on every study that records coverage and does not predict, and
/// the number of points it was fitted on.
pub(crate) fn fit_on(
    terms: Terms,
    outcomes: &[(Experiment, StudyOutcome)],
) -> Option<(CoverageModel, usize)> {
    let points: Vec<Point> = outcomes
        .iter()
        .filter(|(e, _)| !e.file.predicts)
        .flat_map(|(_, o)| coverage_conditions(&o.results))
        .flat_map(|(c, rows)| points(c, rows))
        .filter(|p| features(terms, p).is_some())
        .collect();
    Some((CoverageModel::fit(terms, &points)?, points.len()))
}

/// The mean absolute error of `model` over `points`, in points of accuracy (`None` when it
/// cannot predict them).
fn mean_error_points(model: &CoverageModel, points: &[Point]) -> Option<f64> {
    let errors: Option<Vec<f64>> = points
        .iter()
        .map(|p| model.predict(p).map(|a| (a - p.accuracy).abs()))
        .collect();
    let errors = errors?;
    Some(100.0 * errors.iter().sum::<f64>() / errors.len().max(1) as f64)
}

/// One table row per condition of every study marked `predicts`: its coverage density and
/// distinctiveness after the last case, the measured accuracy there and each model's
/// prediction, and each model's mean absolute error over the whole curve, in points.
pub(crate) fn prediction_rows(
    models: &[&CoverageModel],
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
                    let at_last = p.last()?;
                    let mut row = format!(
                        "| {} | {} | {:.2} | {} | {:.1}% |",
                        if i == 0 { e.file.title.as_str() } else { "″" },
                        at_last.k,
                        at_last.density,
                        at_last
                            .distinctiveness
                            .map_or("—".into(), |d| format!("{:.1}%", 100.0 * d)),
                        100.0 * at_last.accuracy,
                    );
                    for model in models {
                        let predicted = model.predict(at_last);
                        let error = mean_error_points(model, &p);
                        row.push_str(&format!(
                            " {} ({}) |",
                            predicted.map_or("—".into(), |a| format!("{:.1}%", 100.0 * a)),
                            error.map_or("—".into(), |e| format!("{e:.1}")),
                        ));
                    }
                    Some(row)
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_model_recovers_the_coefficients_it_was_drawn_from() {
        let point = |density, k, distinctiveness| Point {
            density,
            k,
            distinctiveness: Some(distinctiveness),
            accuracy: 0.0,
        };
        for (terms, truth) in [
            (Terms::Coverage, vec![1.5, 0.8, -0.6]),
            (Terms::WithDistinctiveness, vec![1.5, 0.8, -0.6, 0.7]),
        ] {
            let truth = CoverageModel {
                terms,
                coefficients: truth,
            };
            let points: Vec<Point> = [2usize, 4, 8, 16]
                .iter()
                .flat_map(|&k| {
                    [0.05, 0.1, 0.2, 0.4, 0.8]
                        .iter()
                        .enumerate()
                        .map(move |(i, &d)| {
                            // Distinctiveness varies apart from k and density.
                            point(d, k, 0.6 + 0.07 * ((i * 3 + k) % 5) as f64)
                        })
                })
                .map(|p| Point {
                    accuracy: truth.predict(&p).unwrap(),
                    ..p
                })
                .collect();
            let fitted = CoverageModel::fit(terms, &points).expect("a fit");
            for (f, t) in fitted.coefficients.iter().zip(&truth.coefficients) {
                assert!((f - t).abs() < 1e-9, "{fitted:?}");
            }
            // Chance at no coverage, near 1 at much.
            assert!((truth.predict(&point(1e-9, 4, 0.9)).unwrap() - 0.25).abs() < 1e-6);
            assert!(truth.predict(&point(1e6, 4, 0.9)).unwrap() > 0.999);
            // One k only: log₂ k is collinear with the constant.
            let flat: Vec<Point> = points.iter().filter(|p| p.k == 4).copied().collect();
            assert_eq!(CoverageModel::fit(terms, &flat), None);
        }
        // Without a recorded distinctiveness the second form cannot predict.
        let m = CoverageModel {
            terms: Terms::WithDistinctiveness,
            coefficients: vec![0.0; 4],
        };
        let bare = Point {
            distinctiveness: None,
            ..point(0.1, 4, 0.5)
        };
        assert_eq!(m.predict(&bare), None);
    }
}
