//! The unit of a study's work, one dataset of one condition, and the order units run in: the
//! runner and the shards both walk a study unit by unit, dataset by dataset.

use crate::experiment::file::{Condition, Experiment};
use crate::protocol::rows::{CurveRow, StudyTable};
use crate::study::results::StudyResults;
use serde::{Deserialize, Serialize};

/// One unit of work: dataset `dataset` of condition `condition` (indices into the experiment).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Unit {
    /// Index of the condition in the experiment's sweep order.
    pub condition: usize,
    /// The dataset.
    pub dataset: usize,
}

/// Every unit of a study, dataset by dataset (all conditions of dataset 0, then of dataset 1, …)
/// so that a shard's contiguous slice shares simulated datasets between its conditions.
pub fn study_units(exp: &Experiment) -> Vec<Unit> {
    let most = exp
        .conditions
        .iter()
        .map(|c| c.settings.protocol().datasets)
        .max()
        .unwrap_or(0);
    (0..most)
        .flat_map(|dataset| {
            exp.conditions
                .iter()
                .enumerate()
                .filter(move |(_, c)| dataset < c.settings.protocol().datasets)
                .map(move |(condition, _)| Unit { condition, dataset })
        })
        .collect()
}

/// The rows of units, grouped by condition in unit order (the table a part's CSV holds).
pub(crate) fn units_table(exp: &Experiment, rows: &[(Unit, Vec<CurveRow>)]) -> StudyTable {
    let mut results = StudyResults {
        name: exp.name().to_string(),
        keys: exp.sweep_keys(),
        seed: exp.file.seed,
        conditions: Vec::new(),
    };
    for (u, r) in rows {
        let c: &Condition = &exp.conditions[u.condition];
        match results
            .conditions
            .iter_mut()
            .find(|(k, _)| k.values == c.values)
        {
            Some((_, all)) => all.extend(r.iter().cloned()),
            None => results.conditions.push((c.clone(), r.clone())),
        }
    }
    results.table()
}
