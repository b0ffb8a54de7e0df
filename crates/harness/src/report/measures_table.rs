//! The report's table of a study whose rows are single measures rather than learning curves
//! (unsupervised and tour-context studies): per condition, each measure's pooled mean ± 95% CI
//! over datasets.

use crate::experiment::words::condition_words;
use crate::protocol::measure::Measure;
use crate::study::results::StudyResults;

/// Per condition, the pooled mean ± 95% CI of each of `measures` (over datasets), `—` where a
/// condition has no such row.
pub fn measures_table(results: &StudyResults, measures: &[Measure]) -> String {
    let mut md = String::from("| condition |");
    for m in measures {
        md.push_str(&format!(" {} |", m.words()));
    }
    md.push_str("\n|---|");
    md.push_str(&"---|".repeat(measures.len()));
    md.push('\n');
    for (c, rows) in &results.conditions {
        md.push_str(&format!("| {} |", condition_words(c)));
        for &m in measures {
            let cell = rows
                .iter()
                .find(|r| r.dataset.is_none() && r.measure == m)
                .map_or("—".to_string(), |r| {
                    format!("{:.3} ± {:.3}", r.mean, r.ci95)
                });
            md.push_str(&format!(" {cell} |"));
        }
        md.push('\n');
    }
    md
}

/// The table of an unsupervised study: the measures of [`Measure::UNSUPERVISED`].
pub fn unsupervised_table(results: &StudyResults) -> String {
    measures_table(results, &Measure::UNSUPERVISED)
}

/// The table of a tour-context study: the measures of [`Measure::TOUR_CONTEXT`].
pub fn tour_context_table(results: &StudyResults) -> String {
    measures_table(results, &Measure::TOUR_CONTEXT)
}
