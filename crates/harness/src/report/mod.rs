//! The generated report: per-condition summaries, each claim's evidence gathered from the
//! studies and judged by `claims`, REPORT.md (`markdown`, with its fixed text in `setup`, its
//! short tables in `section_table` and the places-that-change verdicts in
//! `places_that_change`), STUDIES.md (`studies`) and the summary `placelearn run` prints
//! (`run_summary`); the page's shape is checked by `shape`. May import: `study` and below
//! (not `figures`).

pub(crate) mod cases_needed;
pub(crate) mod coverage_model;
pub mod evidence;
pub(crate) mod markdown;
pub(crate) mod measures_table;
pub(crate) mod places_that_change;
pub(crate) mod run_summary;
pub(crate) mod section_table;
pub(crate) mod setup;
pub mod shape;
pub(crate) mod studies;
pub(crate) mod summary;

pub use markdown::{check_claims, report_text, write_report, write_timings};
pub use measures_table::{measures_table, tour_context_table, unsupervised_table};
pub use run_summary::run_summary;
pub use studies::studies_text;
pub use summary::{ConditionSummary, summarise};
