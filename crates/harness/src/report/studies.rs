//! The generated `STUDIES.md`: every study's full table, in run order. Each condition is printed
//! once: a condition whose rows (every dataset, every measure) equal those of a condition of an
//! earlier study is referred to where it was first computed, and conditions of one study with
//! equal results collapse into one row that names them all.

use crate::claims::rules::{fmt_cases, pct_ci, points};
use crate::experiment::file::{Experiment, StudyKind};
use crate::experiment::words::condition_words;
use crate::report::measures_table::{tour_context_table, unsupervised_table};
use crate::report::summary::{ConditionSummary, baseline_index, headline, summarise};
use crate::study::results::{StudyOutcome, StudyResults};
use std::fmt::Write as _;

/// The conditions printed so far: their rows and where they were printed (condition words and
/// study title).
type FirstSeen<'a> = Vec<(&'a [crate::protocol::rows::CurveRow], String)>;

/// One printed row: the labels it stands for and its summary; `shared` is where an earlier
/// study printed it.
struct Row {
    labels: Vec<String>,
    summary: ConditionSummary,
    baseline: bool,
    shared: Option<String>,
}

/// The rows of a learning-curve study, each condition once.
fn rows<'a>(exp: &Experiment, results: &'a StudyResults, seen: &mut FirstSeen<'a>) -> Vec<Row> {
    let base = baseline_index(exp, results);
    let summaries = summarise(exp, results);
    let mut out: Vec<(Row, &[crate::protocol::rows::CurveRow])> = Vec::new();
    for (i, ((c, data), s)) in results.conditions.iter().zip(summaries).enumerate() {
        if let Some((row, _)) = out.iter_mut().find(|(_, d)| *d == data.as_slice()) {
            row.labels.push(s.label.clone());
            row.baseline |= i == base;
            continue;
        }
        let shared = seen
            .iter()
            .find(|(d, _)| *d == data.as_slice())
            .map(|(_, w)| w.clone());
        if shared.is_none() {
            seen.push((data, format!("{} ({})", condition_words(c), exp.file.title)));
        }
        out.push((
            Row {
                labels: vec![s.label.clone()],
                summary: s,
                baseline: i == base,
                shared,
            },
            data,
        ));
    }
    out.into_iter().map(|(r, _)| r).collect()
}

/// A study's table: every condition once, identical ones collapsed, shared ones referred to.
fn table<'a>(exp: &Experiment, results: &'a StudyResults, seen: &mut FirstSeen<'a>) -> String {
    let mut md = String::from(
        "| condition | after the last case | mean over the curve | cases to 90% | final vs baseline | curve vs baseline |\n|---|---|---|---|---|---|\n",
    );
    for r in rows(exp, results, seen) {
        let label = match r.labels.len() {
            1 => r.labels[0].clone(),
            n => format!("{} (these {n} give equal results)", r.labels.join("; ")),
        };
        let vs = |d: &Option<crate::protocol::statistics::PairedDifference>| match (r.baseline, d) {
            (true, _) => "baseline".to_string(),
            (false, Some(d)) => points(d),
            (false, None) => "—".into(),
        };
        let numbers = match &r.shared {
            Some(first) => format!("see {first} | ″ | ″"),
            None => format!(
                "{} | {} | {}",
                pct_ci(&r.summary.final_accuracy),
                pct_ci(&r.summary.area),
                fmt_cases(r.summary.cases_to_90)
            ),
        };
        let _ = writeln!(
            md,
            "| {label} | {numbers} | {} | {} |",
            vs(&r.summary.final_vs_baseline),
            vs(&r.summary.area_vs_baseline)
        );
    }
    md
}

/// The text of `STUDIES.md`.
pub fn studies_text(outcomes: &[(Experiment, StudyOutcome)]) -> String {
    let mut md = String::from(
        "# placelearn — every study's table\n\nGenerated with REPORT.md by the same command; do not edit by hand. Numbers are means over datasets with 95% CIs; \"vs baseline\" is the paired per-dataset difference from the study's baseline condition, with how many datasets go each way. A condition computed by an earlier study is referred to there; conditions with equal results share one row.\n\n",
    );
    let mut seen: FirstSeen = Vec::new();
    for (exp, o) in outcomes {
        let datasets = exp
            .conditions
            .first()
            .map_or(0, |c| c.settings.protocol().datasets);
        let _ = writeln!(
            md,
            "## {}\n\n{}\n\nConditions: {}; datasets: {datasets}; CSV: [{}.csv]({}.csv).\n",
            exp.file.title,
            exp.file.description.trim(),
            exp.conditions.len(),
            exp.name(),
            exp.name()
        );
        md.push_str(&match exp.file.kind {
            StudyKind::LearningCurves | StudyKind::Baselines => table(exp, &o.results, &mut seen),
            StudyKind::Unsupervised => unsupervised_table(&o.results),
            StudyKind::TourContext => tour_context_table(&o.results),
        });
        md.push('\n');
        let comparisons = headline(exp, &o.results);
        if !comparisons.is_empty() {
            md.push_str("Paired comparisons (per-dataset differences, 95% CI over datasets):\n\n");
            for line in comparisons {
                let _ = writeln!(md, "- {line}.");
            }
            md.push('\n');
        }
        for f in &exp.file.figures {
            let _ = writeln!(md, "![{}]({}.png)", f.title, f.file);
        }
        md.push('\n');
    }
    md
}
