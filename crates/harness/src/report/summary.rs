//! A study's numbers for the report: per condition (in words) the accuracy after the last stored
//! case and over the whole curve, with 95% CIs over datasets, the cases needed for 90%, and the
//! paired difference from the study's baseline condition; and a one-line summary of the largest
//! effect, which the report cites under the claims the study explains.

use crate::claims::rules::{pct_ci, points};
use crate::experiment::file::{Condition, Experiment, StudyKind};
use crate::experiment::words::condition_words;
use crate::protocol::measure::{Measure, NEAREST_BINS};
use crate::protocol::rows::cases_to;
use crate::protocol::rows::{CurveRow, curve, dataset_values};
use crate::protocol::statistics::{Estimate, PairedDifference};
use crate::study::results::StudyResults;

/// One condition's numbers.
#[derive(Debug, Clone)]
pub struct ConditionSummary {
    /// The condition in words (`base` without a sweep).
    pub label: String,
    /// Accuracy after the last stored case, over datasets.
    pub final_accuracy: Estimate,
    /// Mean accuracy over the curve, over datasets.
    pub area: Estimate,
    /// Cases to 90% on the pooled curve.
    pub cases_to_90: Option<f64>,
    /// Paired difference of the final accuracy from the baseline (`None` for the baseline).
    pub final_vs_baseline: Option<PairedDifference>,
    /// Paired difference of the mean accuracy over the curve from the baseline.
    pub area_vs_baseline: Option<PairedDifference>,
}

pub(crate) fn per_dataset(rows: &[CurveRow], measure: Measure, n_train: usize) -> Vec<f64> {
    dataset_values(rows, measure, n_train)
        .into_iter()
        .map(|(_, v)| v)
        .collect()
}

/// Whether the two conditions' per-dataset values can be paired (same datasets).
pub(crate) fn pairable(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.len() >= 2
}

/// The index of the study's baseline condition: the first matching `baseline`, or 0.
pub fn baseline_index(exp: &Experiment, results: &StudyResults) -> usize {
    if exp.file.baseline.is_empty() {
        return 0;
    }
    results
        .conditions
        .iter()
        .position(|(c, _)| c.matches(&exp.file.baseline))
        .unwrap_or(0)
}

/// Every condition's numbers, baseline first compared with nothing.
pub fn summarise(exp: &Experiment, results: &StudyResults) -> Vec<ConditionSummary> {
    let base = baseline_index(exp, results);
    let values = |(c, rows): &(Condition, Vec<CurveRow>)| {
        let n = exp.final_cases(c);
        (
            per_dataset(rows, Measure::Accuracy, n),
            per_dataset(rows, Measure::AccuracyArea, n),
        )
    };
    let (base_final, base_area) = results.conditions.get(base).map(values).unwrap_or_default();
    results
        .conditions
        .iter()
        .enumerate()
        .map(|(i, entry)| {
            let (fin, area) = values(entry);
            let vs = |a: &[f64], b: &[f64]| {
                (i != base && pairable(a, b)).then(|| PairedDifference::of(a, b))
            };
            ConditionSummary {
                label: condition_words(&entry.0),
                final_accuracy: Estimate::of(&fin),
                area: Estimate::of(&area),
                cases_to_90: cases_to(&curve(&entry.1, Measure::Accuracy), 0.9),
                final_vs_baseline: vs(&fin, &base_final),
                area_vs_baseline: vs(&area, &base_area),
            }
        })
        .collect()
}

/// Accuracy by distance to the nearest same-place stored case of the baseline condition, if
/// the study recorded it: `< 0.5 m: 99.1% ± 0.4%, …`.
pub fn by_distance(exp: &Experiment, results: &StudyResults) -> Option<String> {
    let (c, rows) = results.conditions.get(baseline_index(exp, results))?;
    let n = exp.final_cases(c);
    let parts: Vec<String> = (0..NEAREST_BINS)
        .filter_map(|b| {
            let m = Measure::AccuracyNearest(b as u8);
            let v = per_dataset(rows, m, n);
            (!v.is_empty()).then(|| format!("{}: {}", m.words(), pct_ci(&Estimate::of(&v))))
        })
        .collect();
    (!parts.is_empty()).then(|| parts.join("; "))
}

/// The per-dataset values of the contrast's measure for the condition `filter` picks.
pub(crate) fn contrast_values(
    exp: &Experiment,
    results: &StudyResults,
    filter: &toml::Table,
    measure: Measure,
) -> Vec<f64> {
    results
        .conditions
        .iter()
        .find(|(c, _)| c.matches(filter))
        .map(|(c, rows)| per_dataset(rows, measure, exp.final_cases(c)))
        .unwrap_or_default()
}

/// Measure `measure` of a study's conditions at their last case, in words: accuracy "after the
/// last case", or "on the second tour" of a tour study.
pub(crate) fn final_measure_words(exp: &Experiment, measure: Measure) -> String {
    match measure {
        Measure::Accuracy if exp.file.kind == StudyKind::TourContext => {
            "accuracy on the second tour".to_string()
        }
        Measure::Accuracy => "accuracy after the last case".to_string(),
        m => m.words(),
    }
}

/// The study's declared contrasts, each `name: a X against b Y: paired difference`.
pub fn contrasts(exp: &Experiment, results: &StudyResults) -> Vec<String> {
    exp.file
        .contrasts
        .iter()
        .filter_map(|spec| {
            let a = contrast_values(exp, results, &spec.a, spec.measure);
            let b = contrast_values(exp, results, &spec.b, spec.measure);
            if !pairable(&a, &b) {
                return None;
            }
            let words = |filter: &toml::Table| {
                results
                    .conditions
                    .iter()
                    .find(|(c, _)| c.matches(filter))
                    .map_or(String::new(), |(c, _)| condition_words(c))
            };
            Some(format!(
                "{}: {} {} ({}) against {} ({}): {}",
                spec.name,
                final_measure_words(exp, spec.measure),
                pct_ci(&Estimate::of(&a)),
                words(&spec.a),
                pct_ci(&Estimate::of(&b)),
                words(&spec.b),
                points(&PairedDifference::of(&a, &b))
            ))
        })
        .collect()
}

/// The numbers the report cites for a study under the claims it explains: its contrasts, and
/// the accuracy by distance when the study draws it.
pub fn headline(exp: &Experiment, results: &StudyResults) -> Vec<String> {
    let mut lines = contrasts(exp, results);
    let draws_distance = exp
        .file
        .figures
        .iter()
        .any(|f| f.kind == crate::experiment::file::FigureKind::ByDistance);
    if draws_distance && let Some(d) = by_distance(exp, results) {
        lines.push(format!("accuracy after the last case by the distance to the nearest stored case of the test grid's place: {d}"));
    }
    lines
}
