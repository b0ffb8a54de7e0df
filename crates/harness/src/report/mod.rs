//! The generated report: per-condition summaries, each claim's evidence gathered from the
//! studies and judged by `claims`, and REPORT.md itself. May import: `study` and below (not
//! `figures`).

pub mod evidence;
pub(crate) mod markdown;
pub(crate) mod summary;
pub(crate) mod unsupervised_table;

pub use markdown::{check_claims, write_report, write_timings};
pub use summary::{ConditionSummary, summarise};
pub use unsupervised_table::unsupervised_table;
