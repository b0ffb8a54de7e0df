//! The order a reproduction runs its studies in: file order, except that a study whose datasets
//! are the first places of another study's datasets (the same grids, so its grids and matrices
//! can be cut from the other's) waits until that study has run. The results do not depend on the
//! order (every cache is exact); only the work does.

use crate::experiment::file::Experiment;
use crate::study::cache_keys::DatasetKey;
use crate::study::wanted::Wanted;
use std::collections::HashMap;
use std::hash::{Hash, Hasher};

/// A study's datasets, for the prefix test: grouped by everything but their places, those the
/// study cannot cut from another of its own (its largest).
struct DatasetIndex(HashMap<u64, Vec<DatasetKey>>);

impl DatasetIndex {
    fn of(wanted: &Wanted) -> Self {
        let mut index: HashMap<u64, Vec<DatasetKey>> = HashMap::new();
        for key in wanted.datasets().filter(|k| !k.changes_world) {
            let mut h = std::collections::hash_map::DefaultHasher::new();
            key.all_but_places().hash(&mut h);
            index.entry(h.finish()).or_default().push(key.clone());
        }
        for keys in index.values_mut() {
            let all = keys.clone();
            keys.retain(|k| !all.iter().any(|bigger| cuts(k, bigger)));
        }
        Self(index)
    }

    /// Whether some dataset of `other` that `other` cannot cut from its own can be cut from one
    /// of these.
    fn serves(&self, other: &DatasetIndex) -> bool {
        other.0.iter().any(|(group, wanted)| {
            self.0
                .get(group)
                .is_some_and(|mine| wanted.iter().any(|w| mine.iter().any(|m| cuts(w, m))))
        })
    }
}

/// Whether `small` is a strict prefix of `big` ([`DatasetKey::is_prefix_of`], fewer places).
fn cuts(small: &DatasetKey, big: &DatasetKey) -> bool {
    small.places.len() < big.places.len() && small.is_prefix_of(big)
}

/// The indices of `experiments` in the order to run them: repeatedly the first study (in file
/// order) whose datasets no other study still to run can serve; file order when every study left
/// waits for another (a cycle cannot arise from strict prefixes, but the rule stays total).
pub fn run_order(experiments: &[Experiment]) -> Vec<usize> {
    let index: Vec<DatasetIndex> = experiments
        .iter()
        .map(|e| DatasetIndex::of(&Wanted::of_experiment(e)))
        .collect();
    // serves[j][i]: study j can serve study i.
    let serves: Vec<Vec<bool>> = index
        .iter()
        .map(|j| index.iter().map(|i| j.serves(i)).collect())
        .collect();
    let mut left: Vec<usize> = (0..experiments.len()).collect();
    let mut order = Vec::with_capacity(left.len());
    while !left.is_empty() {
        let waits = |i: usize| left.iter().any(|&j| j != i && serves[j][i]);
        let at = left.iter().position(|&i| !waits(i)).unwrap_or(0);
        order.push(left.remove(at));
    }
    order
}
