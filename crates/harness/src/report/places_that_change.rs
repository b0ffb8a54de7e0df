//! The report's section on the paper's next step, places that change: for each study that
//! compares a learner against the paper's (`learner.two_level` against `"off"`, the two levels
//! of grid; `learner.context` against `"none"`, recent places as context), one line with each
//! learner's paired difference from the paper's at every amount of change, and the verdict it
//! gives: which learners are clearly better under change (95% CI of the paired difference above
//! 0), and which clearly worse anywhere.

use crate::claims::rules::{pct, points_short};
use crate::experiment::file::{Condition, Experiment};
use crate::experiment::words::{describe_in, values_in_words};
use crate::protocol::measure::Measure;
use crate::protocol::rows::CurveRow;
use crate::protocol::statistics::{Estimate, PairedDifference};
use crate::report::summary::{final_measure_words, pairable, per_dataset};
use crate::study::results::{StudyOutcome, StudyResults};
use std::fmt::Write;

/// The learner keys the section compares, each with the paper's value.
const LEARNERS: [(&str, &str); 2] = [("learner.two_level", "off"), ("learner.context", "none")];

/// The key of the amount of change: a condition with a positive value is under change.
const CHANGE_KEY: &str = "change.displacement_m";

/// The learner key study `results` sweeps and the paper's value of it, if it sweeps one.
fn learner_key(results: &StudyResults) -> Option<(&'static str, &'static str)> {
    LEARNERS.into_iter().find(|(key, base)| {
        let has = |want: bool| {
            results
                .conditions
                .iter()
                .any(|(c, _)| c.value(key).is_some_and(|v| (v == *base) == want))
        };
        has(true) && has(false)
    })
}

/// Whether the section reports the study (so that "Beyond the paper" leaves it out).
pub(crate) fn in_section(results: &StudyResults) -> bool {
    learner_key(results).is_some()
}

/// Condition `c`'s sweep values other than `key`.
fn others(c: &Condition, key: &str) -> Vec<(String, String)> {
    c.values.iter().filter(|(k, _)| k != key).cloned().collect()
}

/// Whether condition `c` is under change.
fn under_change(c: &Condition) -> bool {
    c.value(CHANGE_KEY)
        .and_then(|v| v.parse::<f64>().ok())
        .is_some_and(|d| d > 0.0)
}

/// One amount of change: its words, the paper's learner's mean, and each other learner's words
/// and paired difference from it.
struct Level {
    words: String,
    changed: bool,
    base: f64,
    learners: Vec<(String, PairedDifference)>,
}

/// The amounts of change of study `results` in condition order, each with its learners.
fn levels(exp: &Experiment, results: &StudyResults, (key, base): (&str, &str)) -> Vec<Level> {
    let values = |(c, rows): &(Condition, Vec<CurveRow>)| {
        per_dataset(rows, Measure::Accuracy, exp.final_cases(c))
    };
    results
        .conditions
        .iter()
        .filter(|(c, _)| c.value(key) == Some(base))
        .filter_map(|b| {
            let b_values = values(b);
            let learners: Vec<(String, PairedDifference)> = results
                .conditions
                .iter()
                .filter(|(c, _)| c.value(key) != Some(base) && others(c, key) == others(&b.0, key))
                .filter_map(|a| {
                    let a_values = values(a);
                    pairable(&a_values, &b_values).then(|| {
                        let v = a.0.value(key).unwrap_or_default();
                        (
                            describe_in(&a.0, key, v),
                            PairedDifference::of(&a_values, &b_values),
                        )
                    })
                })
                .collect();
            (!learners.is_empty()).then(|| Level {
                words: values_in_words(&b.0, &others(&b.0, key)).unwrap_or_else(|| "base".into()),
                changed: under_change(&b.0),
                base: Estimate::of(&b_values).mean,
                learners,
            })
        })
        .collect()
}

/// The verdict of a study's levels against the paper's learner, `paper` in words.
fn verdict(levels: &[Level], paper: &str) -> String {
    let list = |pick: &dyn Fn(&Level, &PairedDifference) -> bool| {
        let mut names: Vec<String> = Vec::new();
        for l in levels {
            for (name, d) in &l.learners {
                if pick(l, d) {
                    names.push(format!("{name} ({})", l.words));
                }
            }
        }
        names
    };
    let better = list(&|l, d| l.changed && d.clearly_positive());
    let worse = list(&|_, d| d.clearly_negative());
    let mut text = match better.is_empty() {
        true => format!(
            "Verdict: under change no other learner is clearly better than {paper} (each 95% CI includes 0 or lies below it): no support here for the paper's suggestion."
        ),
        false => format!(
            "Verdict: under change clearly better than {paper}: {}.",
            better.join("; ")
        ),
    };
    if !worse.is_empty() {
        let _ = write!(text, " Clearly worse: {}.", worse.join("; "));
    }
    text
}

/// The line of one study: its title, each amount of change with the paper's learner's mean and
/// the others' paired differences in points, and the verdict.
fn study_line(exp: &Experiment, results: &StudyResults) -> Option<String> {
    let (key, base) = learner_key(results)?;
    let levels = levels(exp, results, (key, base));
    let first = results
        .conditions
        .iter()
        .find(|(c, _)| c.value(key) == Some(base))?;
    let paper = describe_in(&first.0, key, base);
    let n = levels.first()?.learners.first()?.1.estimate.n;
    let parts: Vec<String> = levels
        .iter()
        .map(|l| {
            let diffs: Vec<String> = l
                .learners
                .iter()
                .map(|(name, d)| format!("{name} {}", points_short(d)))
                .collect();
            format!(
                "{}: {} {}, {}",
                l.words,
                paper,
                pct(l.base),
                diffs.join(", ")
            )
        })
        .collect();
    Some(format!(
        "**{}** ({}, mean over {n} datasets; paired differences in points, 95% CI): {}. {}",
        exp.file.title,
        final_measure_words(exp, Measure::Accuracy),
        parts.join("; "),
        verdict(&levels, &paper)
    ))
}

/// Writes the section, when some study compares a learner for places that change.
pub(crate) fn places_that_change_section(md: &mut String, outcomes: &[(Experiment, StudyOutcome)]) {
    let lines: Vec<String> = outcomes
        .iter()
        .filter_map(|(exp, o)| study_line(exp, &o.results))
        .collect();
    if lines.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "## Places that change: the paper's next step\n\nThe paper plans two levels of evidence grid (each place's encounters averaged beside its cases) and suggests recent places as context; both are tested where the furniture moves between days (docs/DECISIONS.md §13–15).\n"
    );
    for line in lines {
        let _ = writeln!(md, "{line}\n");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn level(changed: bool, diffs: &[(&str, [f64; 3])]) -> Level {
        let base = [0.5, 0.6, 0.7];
        Level {
            words: if changed { "moved" } else { "in place" }.into(),
            changed,
            base: 0.6,
            learners: diffs
                .iter()
                .map(|(name, d)| {
                    let a: Vec<f64> = base.iter().zip(d).map(|(b, d)| b + d).collect();
                    (name.to_string(), PairedDifference::of(&a, &base))
                })
                .collect(),
        }
    }

    #[test]
    fn only_a_clear_gain_under_change_supports_the_suggestion() {
        let clear_gain = [0.10, 0.11, 0.12];
        let clear_loss = [-0.10, -0.11, -0.12];
        let unclear = [0.10, -0.05, 0.02];
        let none = verdict(
            &[
                level(false, &[("x", clear_gain)]),
                level(true, &[("x", unclear)]),
            ],
            "cases only",
        );
        assert!(
            none.contains("no other learner is clearly better"),
            "{none}"
        );
        assert!(!none.contains("Clearly worse"), "{none}");
        let some = verdict(
            &[
                level(false, &[("x", clear_loss)]),
                level(true, &[("x", clear_gain), ("y", unclear)]),
            ],
            "cases only",
        );
        assert!(
            some.contains("clearly better than cases only: x (moved)."),
            "{some}"
        );
        assert!(some.contains("Clearly worse: x (in place)."), "{some}");
        assert!(!some.contains("y ("), "{some}");
    }
}
