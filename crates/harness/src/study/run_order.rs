//! The order a reproduction runs its studies in: file order, except that a study whose datasets
//! are the first places of another study's datasets (the same grids, so its grids and matrices
//! can be cut from the other's) waits until that study has run. The results do not depend on the
//! order (every cache is exact); only the work does.

use crate::experiment::file::Experiment;
use crate::study::cache_keys::DatasetKey;
use crate::study::wanted::Wanted;
use std::collections::HashMap;
use std::hash::{Hash, Hasher};

/// What a study's datasets are, for the prefix test: by everything but their places, the
/// places of each dataset the study cannot cut from another of its own (its largest).
struct DatasetIndex(HashMap<u64, Vec<Vec<String>>>);

impl DatasetIndex {
    fn of(wanted: &Wanted) -> Self {
        let mut index: HashMap<u64, Vec<Vec<String>>> = HashMap::new();
        for key in wanted.datasets().filter(|k| !k.changes_world) {
            index
                .entry(all_but_places(key))
                .or_default()
                .push(key.places.clone());
        }
        for places in index.values_mut() {
            let all = places.clone();
            places.retain(|p| !all.iter().any(|q| q.len() > p.len() && q.starts_with(p)));
        }
        Self(index)
    }

    /// Whether some dataset of `other` that `other` cannot cut from its own is a strict prefix
    /// of one of these (a grid-for-grid cut of it; see [`DatasetKey::is_prefix_of`]).
    fn serves(&self, other: &DatasetIndex) -> bool {
        other.0.iter().any(|(rest, wanted)| {
            self.0.get(rest).is_some_and(|mine| {
                wanted
                    .iter()
                    .any(|w| mine.iter().any(|m| m.len() > w.len() && m.starts_with(w)))
            })
        })
    }
}

/// A hash of every field of `key` but its places: equal for two keys one of which can be a
/// prefix of the other (a hash collision only costs order, never results).
fn all_but_places(key: &DatasetKey) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (
        &key.environment,
        &key.grid_making,
        key.grids_per_place,
        key.place_shape_bits,
        key.seed,
    )
        .hash(&mut h);
    h.finish()
}

/// The indices of `experiments` in the order to run them: repeatedly the first study (in file
/// order) whose datasets no other study still to run can serve; file order when every study left
/// waits for another (a cycle cannot arise from strict prefixes, but the rule stays total).
pub fn run_order(experiments: &[Experiment]) -> Vec<usize> {
    let index: Vec<DatasetIndex> = experiments
        .iter()
        .map(|e| DatasetIndex::of(&Wanted::of_experiment(e)))
        .collect();
    let mut left: Vec<usize> = (0..experiments.len()).collect();
    let mut order = Vec::with_capacity(left.len());
    while !left.is_empty() {
        let waits = |i: usize| left.iter().any(|&j| j != i && index[j].serves(&index[i]));
        let at = left.iter().position(|&i| !waits(i)).unwrap_or(0);
        order.push(left.remove(at));
    }
    order
}
