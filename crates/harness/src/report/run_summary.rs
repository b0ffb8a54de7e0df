//! The summary `placelearn run` prints when a study ends: per condition the accuracy after the
//! last stored case and the mean accuracy over the curve (means over datasets with 95% CIs),
//! then the file's paired `[[contrasts]]`. The numbers and their wording are the report's
//! (`summarise`, `contrasts`); only the layout, a plain-text table, is this file's.

use crate::claims::rules::pct_ci;
use crate::experiment::file::{Experiment, StudyKind};
use crate::report::measures_table::{tour_context_table, unsupervised_table};
use crate::report::summary::{contrasts, summarise};
use crate::study::results::StudyResults;
use std::fmt::Write as _;

/// Rows of cells as a plain-text table, each column padded to its widest cell.
fn aligned(rows: &[[String; 3]]) -> String {
    let width = |i: usize| rows.iter().map(|r| r[i].chars().count()).max().unwrap_or(0);
    let widths = [width(0), width(1), width(2)];
    let mut out = String::new();
    for r in rows {
        let line = format!(
            "  {:<w0$}  {:<w1$}  {}",
            r[0],
            r[1],
            r[2],
            w0 = widths[0],
            w1 = widths[1]
        );
        let _ = writeln!(out, "{}", line.trim_end());
    }
    out
}

/// The text `placelearn run` prints after a study: a table per condition, then the contrasts
/// (or, for an unsupervised or tour-context study, its measures per condition, then the
/// contrasts).
pub fn run_summary(exp: &Experiment, results: &StudyResults) -> String {
    let mut out = String::new();
    let table = match exp.file.kind {
        StudyKind::Unsupervised => Some(unsupervised_table(results)),
        StudyKind::TourContext => Some(tour_context_table(results)),
        StudyKind::LearningCurves | StudyKind::Baselines => None,
    };
    if let Some(table) = table {
        out.push_str("Summary (pooled mean ± 95% CI over datasets):\n");
        out.push_str(&table);
        contrast_lines(&mut out, exp, results);
        return out;
    }
    let summaries = summarise(exp, results);
    let datasets = summaries.first().map_or(0, |s| s.final_accuracy.n);
    let _ = writeln!(
        out,
        "Summary (accuracy, mean ± 95% CI over {datasets} dataset(s)):"
    );
    let mut rows = vec![[
        "condition".to_string(),
        "after the last case".to_string(),
        "mean over the curve".to_string(),
    ]];
    rows.extend(
        summaries
            .iter()
            .map(|s| [s.label.clone(), pct_ci(&s.final_accuracy), pct_ci(&s.area)]),
    );
    out.push_str(&aligned(&rows));
    contrast_lines(&mut out, exp, results);
    out
}

/// The study's contrasts, if it declares any, and how many could not be computed.
fn contrast_lines(out: &mut String, exp: &Experiment, results: &StudyResults) {
    let lines = contrasts(exp, results);
    if !exp.file.contrasts.is_empty() {
        let _ = writeln!(
            out,
            "Contrasts (paired per-dataset differences, 95% CI over datasets):"
        );
        for line in &lines {
            let _ = writeln!(out, "  {line}");
        }
        if lines.len() < exp.file.contrasts.len() {
            let _ = writeln!(
                out,
                "  ({} of {} contrast(s) not computed: their two conditions need the same two or more datasets)",
                exp.file.contrasts.len() - lines.len(),
                exp.file.contrasts.len()
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::aligned;

    #[test]
    fn columns_are_padded_to_the_widest_cell() {
        let rows = [
            ["a".to_string(), "1".to_string(), "x".to_string()],
            ["long".to_string(), "22".to_string(), "y".to_string()],
        ];
        assert_eq!(aligned(&rows), "  a     1   x\n  long  22  y\n");
    }
}
