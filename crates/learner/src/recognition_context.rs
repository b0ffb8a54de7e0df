//! Whether recognition on a tour uses the recent places as context (`learner.context`,
//! docs/DECISIONS.md §15).

use serde::{Deserialize, Serialize};

/// What a tour's recognition of a stop knows besides the stop's grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RecognitionContext {
    /// Nothing: each stop is recognised alone by [`NearestCase`](crate::NearestCase), the
    /// paper's rule.
    #[default]
    None,
    /// The recent places: a forward filter over places ([`PlaceFilter`](crate::PlaceFilter))
    /// with the moves of the training tour.
    RecentPlaces,
}

impl RecognitionContext {
    /// True for no context (serde's test for leaving the key out).
    pub fn is_none(&self) -> bool {
        *self == RecognitionContext::None
    }

    /// The name in files.
    pub fn name(self) -> &'static str {
        match self {
            RecognitionContext::None => "none",
            RecognitionContext::RecentPlaces => "recent-places",
        }
    }
}
