//! The report's table of an unsupervised study: per condition, each unsupervised measure's
//! pooled mean ± 95% CI over datasets.

use crate::experiment::words::condition_words;
use crate::protocol::measure::Measure;
use crate::study::results::StudyResults;

/// The report's table of an unsupervised study: per condition, the pooled mean ± 95% CI of each
/// measure of [`Measure::UNSUPERVISED`] (over datasets).
pub fn unsupervised_table(results: &StudyResults) -> String {
    let mut md = String::from("| condition |");
    for m in Measure::UNSUPERVISED {
        md.push_str(&format!(" {} |", m.words()));
    }
    md.push_str("\n|---|");
    md.push_str(&"---|".repeat(Measure::UNSUPERVISED.len()));
    md.push('\n');
    for (c, rows) in &results.conditions {
        md.push_str(&format!("| {} |", condition_words(c)));
        for m in Measure::UNSUPERVISED {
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
