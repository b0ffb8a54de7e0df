//! The results of one study, in condition order, and how its run went: what every later stage
//! (CSV, figures, claims, report, shards) takes from the runner.

use crate::error::{HarnessError, Result};
use crate::experiment::file::{Condition, Experiment};
use crate::protocol::rows::{ConditionRows, CurveRow, StudyTable};
use std::path::Path;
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

    /// The results of `exp` as another process wrote them to `path` (its `<study>.csv`): the same
    /// values as the run computed (the CSV writes each `f64` in its shortest form that reads back
    /// exactly, as resuming an interrupted run relies on too). Refuses a file whose conditions
    /// are not the study's, in order.
    pub fn read(exp: &Experiment, path: &Path) -> Result<Self> {
        let table = StudyTable::read(path)?;
        let expected: Vec<Vec<String>> = exp
            .conditions
            .iter()
            .map(|c| c.values.iter().map(|(_, v)| v.clone()).collect())
            .collect();
        let found: Vec<Vec<String>> = table.conditions.iter().map(|c| c.values.clone()).collect();
        if table.study != exp.name() || found != expected {
            return Err(HarnessError::config(
                path,
                format!(
                    "holds study {:?} with {} condition(s), not the {} condition(s) of {} in order",
                    table.study,
                    found.len(),
                    expected.len(),
                    exp.path.display()
                ),
            ));
        }
        Ok(Self {
            name: exp.name().to_string(),
            keys: exp.sweep_keys(),
            seed: exp.file.seed,
            conditions: exp
                .conditions
                .iter()
                .cloned()
                .zip(table.conditions.into_iter().map(|c| c.rows))
                .collect(),
        })
    }
}

/// How a study went.
#[derive(Debug, Clone)]
pub struct StudyOutcome {
    /// Its results.
    pub results: StudyResults,
    /// Wall time.
    pub elapsed: Duration,
    /// Units (a dataset of a condition each) taken from an interrupted earlier run instead of
    /// recomputed.
    pub resumed: usize,
}
