//! Where the protocol reads registrations from, and which of them it needs exactly.
//!
//! Recognition keeps, as the stored cases are offered one at a time, the nearest case (a later
//! case wins only with a higher score), the own place's nearest case, and the best score of
//! each kind (own place, other places) for the margins. A case whose score is at most the best
//! it competes with changes none of these, so its registration is not needed: it is asked for
//! only *above* that floor ([`PairRegistrations::registration_above`]), which a lazy score
//! matrix answers with a search that stops as soon as no shift can beat the floor. Every answer,
//! position and margin is exactly what the full registrations give (property test
//! `tests/deciding_offers.rs`).

use placelearn_learner::Registration;

/// The registrations of a dataset's ordered pairs of grids (a [`ScoreMatrix`], or a closure
/// that registers afresh).
///
/// [`ScoreMatrix`]: crate::protocol::ScoreMatrix
pub trait PairRegistrations: Sync {
    /// The registration of test grid `test` against stored grid `stored` (`test ≠ stored`).
    fn registration(&self, test: usize, stored: usize) -> Registration;

    /// [`PairRegistrations::registration`] when its score is more than `floor`, `None` when
    /// it is at most `floor`.
    fn registration_above(&self, test: usize, stored: usize, floor: f64) -> Option<Registration> {
        self.registration(test, stored).into_option_above(floor)
    }
}

impl<F: Fn(usize, usize) -> Registration + Sync> PairRegistrations for F {
    fn registration(&self, test: usize, stored: usize) -> Registration {
        self(test, stored)
    }
}

/// The offers of the stored cases `cases` (in storage order; `None` for a case that does not
/// compete) to test grid `test` that can change an answer: a competing case with its
/// registration when its score is more than the best score so far among the cases it competes
/// with — its own place's (`own(case)`), or the other places' when `margins` are kept, or else
/// all cases — and `None` otherwise. Fed to [`recognition_trace_among`], [`margins_among`] or
/// the own place's [`NearestCase`], these offers give exactly the answers of all the offers.
///
/// [`recognition_trace_among`]: crate::protocol::learning_curve::recognition_trace_among
/// [`margins_among`]: crate::protocol::learning_curve::margins_among
/// [`NearestCase`]: placelearn_learner::NearestCase
pub fn deciding_offers(
    registrations: &dyn PairRegistrations,
    test: usize,
    cases: impl IntoIterator<Item = Option<usize>>,
    own: impl Fn(usize) -> bool,
    margins: bool,
) -> Vec<Option<(usize, Registration)>> {
    let (mut best_own, mut best_other) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    cases
        .into_iter()
        .map(|case| {
            let case = case?;
            let is_own = own(case);
            let floor = match (is_own, margins) {
                (true, _) => best_own,
                (false, true) => best_other,
                (false, false) => best_own.max(best_other),
            };
            let registration = registrations.registration_above(test, case, floor)?;
            let best = match is_own {
                true => &mut best_own,
                false => &mut best_other,
            };
            *best = best.max(registration.score);
            Some((case, registration))
        })
        .collect()
}
