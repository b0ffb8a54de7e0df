//! The results of one study, in condition order, and how its run went: what every later stage
//! (CSV, figures, claims, report, shards) takes from the runner.

use crate::experiment::file::Condition;
use crate::protocol::rows::{ConditionRows, CurveRow, StudyTable};
use std::time::Duration;

/// The results of one study, in condition order.
#[derive(Debug, Clone)]
pub struct StudyResults {
    /// The study's name.
    pub name: String,
    /// Sweep keys (CSV condition columns).
    pub keys: Vec<String>,
    /// The base seed.
    pub seed: u64,
    /// Each condition with its rows.
    pub conditions: Vec<(Condition, Vec<CurveRow>)>,
}

impl StudyResults {
    /// The study as a CSV table.
    pub fn table(&self) -> StudyTable {
        StudyTable {
            study: self.name.clone(),
            keys: self.keys.clone(),
            seed: self.seed,
            conditions: self
                .conditions
                .iter()
                .map(|(c, rows)| ConditionRows {
                    values: c.values.iter().map(|(_, v)| v.clone()).collect(),
                    rows: rows.clone(),
                })
                .collect(),
        }
    }

    /// The whole CSV text.
    pub fn to_csv(&self) -> String {
        self.table().to_csv()
    }
}

/// How a study went.
#[derive(Debug, Clone)]
pub struct StudyOutcome {
    /// Its results.
    pub results: StudyResults,
    /// Wall time.
    pub elapsed: Duration,
    /// Conditions taken from an interrupted earlier run instead of recomputed.
    pub resumed: usize,
}
