//! Registrations against generalised grids, remembered by what made the grid: a place's
//! generalised grid is a pure function of its frame case and the set of its stored cases
//! (docs/DECISIONS.md §14: the cases are summed in the dataset's order), so the registration of
//! a test grid against it is too, and runs (and conditions) of one dataset and registration that
//! reach the same stored cases share it. Values are computed the same way whichever run asks
//! first, so the results do not depend on the order of the work.

use placelearn_learner::Registration;
use std::collections::HashMap;
use std::sync::Mutex;

/// What a remembered registration depends on: the frame case, the set of the place's stored
/// cases (bit `k` for the place's `k`-th grid of the dataset), the attended case (`None` for
/// the generalised grid itself) with the attention's threshold bits, and the test grid.
pub type ScoreKey = (usize, u64, Option<(usize, u32)>, usize);

/// Registrations against the generalised grids (and attended cases) of one dataset under one
/// metric and window; safe to share between threads.
#[derive(Debug, Default)]
pub struct GeneralisedScores {
    scores: Mutex<HashMap<ScoreKey, Registration>>,
}

impl GeneralisedScores {
    /// An empty memory.
    pub fn new() -> Self {
        Self::default()
    }

    /// The remembered registration of `key`, if any.
    pub fn get(&self, key: &ScoreKey) -> Option<Registration> {
        self.scores.lock().expect("scores lock").get(key).copied()
    }

    /// Remembers `registration` for `key`.
    pub fn insert(&self, key: ScoreKey, registration: Registration) {
        self.scores
            .lock()
            .expect("scores lock")
            .insert(key, registration);
    }

    /// Number of remembered registrations.
    pub fn len(&self) -> usize {
        self.scores.lock().expect("scores lock").len()
    }

    /// True when nothing is remembered.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
