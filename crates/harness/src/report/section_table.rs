//! The short table of a section of REPORT.md: per condition the accuracy after the last case,
//! the mean accuracy over the curve, and the cases to 70% and to 90% on the pooled curve. A study
//! with more than [`MAX_ROWS`] conditions that sweeps the sensing strategy prints one row per
//! other setting, each cell holding every strategy's value (`87.7% / 90.1%`).

use crate::claims::rules::{fmt_cases, pct, pct_ci};
use crate::experiment::file::{Condition, Experiment};
use crate::experiment::words::{condition_words, describe_in};
use crate::protocol::measure::Measure;
use crate::protocol::rows::{CurveRow, cases_to, curve, dataset_values};
use crate::protocol::statistics::Estimate;
use crate::study::results::StudyResults;

/// The most rows a section's table has.
pub const MAX_ROWS: usize = 8;

/// The sweep key of the sensing strategy, the one a long table folds into its cells.
const STRATEGY_KEY: &str = "strategy.positions";

/// One condition's four numbers, as cells.
fn cells(c: &Condition, rows: &[CurveRow], with_ci: bool) -> [String; 4] {
    let n = c.settings.protocol().n_train;
    let est = |m: Measure| {
        Estimate::of(
            &dataset_values(rows, m, n)
                .into_iter()
                .map(|(_, v)| v)
                .collect::<Vec<_>>(),
        )
    };
    let show = |e: Estimate| if with_ci { pct_ci(&e) } else { pct(e.mean) };
    let pooled = curve(rows, Measure::Accuracy);
    [
        show(est(Measure::Accuracy)),
        show(est(Measure::AccuracyArea)),
        fmt_cases(cases_to(&pooled, 0.7)),
        fmt_cases(cases_to(&pooled, 0.9)),
    ]
}

/// A condition's label: its sweep values in words (without `skip`).
fn label(c: &Condition, skip: Option<&str>) -> String {
    let words: Vec<String> = c
        .values
        .iter()
        .filter(|(k, _)| Some(k.as_str()) != skip)
        .map(|(k, v)| describe_in(c, k, v))
        .collect();
    if words.is_empty() {
        return "the study's one condition".into();
    }
    if skip.is_none() && c.values.len() == words.len() {
        return condition_words(c);
    }
    words.join(", ")
}

/// A row of a section's table: its label and its four cells.
pub type TableRow = (String, [String; 4]);

/// The table rows of one study: `(label, cells)`, at most [`MAX_ROWS`] when the strategy folds.
pub fn study_rows(results: &StudyResults) -> (Option<Vec<String>>, Vec<TableRow>) {
    let fold = results.conditions.len() > MAX_ROWS
        && results
            .conditions
            .iter()
            .all(|(c, _)| c.value(STRATEGY_KEY).is_some());
    if !fold {
        let rows = results
            .conditions
            .iter()
            .map(|(c, rows)| (label(c, None), cells(c, rows, true)))
            .collect();
        return (None, rows);
    }
    let mut strategies: Vec<String> = Vec::new();
    let mut grouped: Vec<(String, Vec<[String; 4]>)> = Vec::new();
    for (c, rows) in &results.conditions {
        let s = describe_in(c, STRATEGY_KEY, c.value(STRATEGY_KEY).unwrap_or(""));
        if !strategies.contains(&s) {
            strategies.push(s);
        }
        let l = label(c, Some(STRATEGY_KEY));
        let cell = cells(c, rows, false);
        match grouped.iter_mut().find(|(g, _)| *g == l) {
            Some((_, v)) => v.push(cell),
            None => grouped.push((l, vec![cell])),
        }
    }
    let rows = grouped
        .into_iter()
        .map(|(l, per)| {
            let joined: [String; 4] = std::array::from_fn(|i| {
                per.iter()
                    .map(|c| c[i].clone())
                    .collect::<Vec<_>>()
                    .join(" / ")
            });
            (l, joined)
        })
        .collect();
    (Some(strategies), rows)
}

/// The Markdown table of one study of a section, headed by the study's title (so that no two
/// tables print the same header line).
pub fn section_table(exp: &Experiment, results: &StudyResults) -> String {
    let (folded, rows) = study_rows(results);
    let first = match &folded {
        Some(s) => format!("{} ({})", exp.file.title, s.join(" / ")),
        None => exp.file.title.clone(),
    };
    let mut md = format!(
        "| {first} | after the last case | mean over the curve | cases to 70% | cases to 90% |\n|---|---|---|---|---|\n"
    );
    for (l, c) in rows {
        md.push_str(&format!(
            "| {l} | {} | {} | {} | {} |\n",
            c[0], c[1], c[2], c[3]
        ));
    }
    md
}
