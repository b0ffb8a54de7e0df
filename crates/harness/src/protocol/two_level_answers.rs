//! The two-level learner's answers to the test grids of one run (docs/DECISIONS.md §14), for
//! [`run_protocol_answers`](crate::protocol::run_protocol_answers): the same partitions, storage
//! orders and measures as the paper's learner, with each place's generalised grid kept up to
//! date as its cases are stored.
//!
//! After each stored case, its place's generalised grid is made from the place's stored cases
//! (the first stored is the frame, every other placed by its registration against the first,
//! read from the score matrix; summed in the dataset's order), then, by the mode: the test grids
//! are registered against it (`extra-case`, `prior`), or against each of the place's cases
//! attended by it (`attention`). The other places' registrations are kept. Each test grid's
//! answer is [`two_level_winner`] over the stored cases' registrations (the score matrix's, or
//! the attended ones) and the generalised grids'; the position estimate is the winner's
//! position (a generalised grid's is its frame case's) plus the shift. The own-place estimate is
//! the same rule over the test grid's own place only. Registrations are remembered by frame,
//! stored set and test grid ([`GeneralisedScores`]), so runs that reach the same stored cases
//! share them.

use crate::error::Result;
use crate::protocol::generalised_scores::{GeneralisedScores, ScoreKey};
use crate::protocol::learning_curve::{Answer, TestAnswers};
use crate::protocol::score_matrix::ScoreMatrix;
use crate::simulate::dataset::Dataset;
use placelearn_grid::{EvidenceGrid, GridGeometry};
use placelearn_learner::{
    CaseOffer, Decider, FramedCase, GeneralisedGrid, Metric, PlaceOffer, PreparedGrid,
    Registration, RegistrationWindow, TwoLevelMode, attended_case, estimated_position,
    two_level_winner,
};
use rayon::prelude::*;
use std::sync::Arc;

/// The two-level learner on one dataset, ready to answer any run.
#[derive(Debug)]
pub struct TwoLevelAnswers<'a> {
    dataset: &'a Dataset,
    matrix: &'a ScoreMatrix,
    metric: Metric,
    window: RegistrationWindow,
    mode: TwoLevelMode,
    prior_places: usize,
    /// The ternary threshold of the attention's certainty (`learner.tau`).
    tau: f32,
    geometry: GridGeometry,
    /// Every grid of the dataset prepared for `metric` (the test grids' short-term form).
    prepared: Vec<PreparedGrid>,
    /// Each grid's position among its place's grids, when every place has at most 64 (the bit
    /// of a stored set); `None` turns the memory off.
    slots: Option<Vec<u32>>,
    scores: Arc<GeneralisedScores>,
}

/// What a run has stored so far: every case in storage order, per place its cases in storage
/// order (the first is the frame of its generalised grid) and their set, and the places in the
/// order they were first stored.
struct Stored {
    order: Vec<usize>,
    cases: Vec<Vec<usize>>,
    sets: Vec<u64>,
    places: Vec<usize>,
}

/// The registrations of a run's test grids so far: `general[t][p]` against place `p`'s
/// generalised grid, `attended[t][c]` against case `c` attended by its place's, and each
/// case's attended grid they were computed against (an unchanged one is not registered again).
struct Current {
    general: Vec<Vec<Option<Registration>>>,
    attended: Vec<Vec<Option<Registration>>>,
    attended_grids: Vec<Option<EvidenceGrid>>,
}

impl<'a> TwoLevelAnswers<'a> {
    /// The learner of `mode` on `dataset`, whose pairwise registrations are `matrix` (under
    /// `metric` and `window`, no rotation), remembering registrations in `scores` (shared by
    /// every condition with this dataset and registration); the test grids are prepared once.
    pub fn new(
        dataset: &'a Dataset,
        (matrix, scores): (&'a ScoreMatrix, Arc<GeneralisedScores>),
        (metric, window): (Metric, RegistrationWindow),
        (mode, prior_places, tau): (TwoLevelMode, usize, f32),
        geometry: GridGeometry,
    ) -> Self {
        let prepared = dataset
            .grids
            .par_iter()
            .map(|g| metric.prepare(&g.grid))
            .collect();
        let mut seen = vec![0u32; dataset.places.len()];
        let slots: Vec<u32> = dataset
            .grids
            .iter()
            .map(|g| {
                seen[g.place] += 1;
                seen[g.place] - 1
            })
            .collect();
        let slots = slots.iter().all(|&s| s < 64).then_some(slots);
        Self {
            dataset,
            matrix,
            metric,
            window,
            mode,
            prior_places,
            tau,
            geometry,
            prepared,
            slots,
            scores,
        }
    }

    /// Case `c` of a place whose frame case is `first`, placed in the frame.
    fn framed(&self, c: usize, first: usize) -> FramedCase<'a> {
        let shift = match c == first {
            true => (0, 0),
            false => {
                let r = self.matrix.get(c, first);
                (r.shift_rows, r.shift_cols)
            }
        };
        FramedCase::new(&self.dataset.grids[c].grid, shift)
    }

    /// The generalised grid of the place whose stored cases are `cases` (the first the frame),
    /// summed in the dataset's order so that it depends only on the frame and the set.
    fn generalised(&self, cases: &[usize]) -> Result<EvidenceGrid> {
        let first = cases[0];
        let mut sorted = cases.to_vec();
        sorted.sort_unstable();
        let mut general = GeneralisedGrid::new(&self.dataset.grids[first].grid);
        for c in sorted {
            general.add(&self.framed(c, first))?;
        }
        Ok(general.grid()?)
    }

    /// Each test grid's registration against `stored` under the memory keys `key(t)`: the
    /// remembered ones, the others computed against `make()`'s grid (made only when needed).
    fn registrations(
        &self,
        test: &[usize],
        key: impl Fn(usize) -> Option<ScoreKey>,
        make: impl FnOnce() -> Result<EvidenceGrid>,
    ) -> Result<Vec<Registration>> {
        let known: Vec<Option<Registration>> = test
            .iter()
            .map(|&t| key(t).and_then(|k| self.scores.get(&k)))
            .collect();
        if known.iter().all(Option::is_some) {
            return Ok(known.into_iter().flatten().collect());
        }
        let stored = self.metric.prepare(&make()?);
        test.iter()
            .zip(known)
            .map(|(&t, known)| match known {
                Some(r) => Ok(r),
                None => {
                    let r = self
                        .metric
                        .register(&self.prepared[t], &stored, self.window)?;
                    if let Some(k) = key(t) {
                        self.scores.insert(k, r);
                    }
                    Ok(r)
                }
            })
            .collect()
    }

    /// The answer to test grid number `ti` (dataset grid `t`) after the cases of `stored`,
    /// restricted to the places `keep` says.
    fn answer(
        &self,
        (ti, t): (usize, usize),
        stored: &Stored,
        current: &Current,
        keep: impl Fn(usize) -> bool,
    ) -> Answer {
        let grids = &self.dataset.grids;
        let cases: Vec<CaseOffer> = stored
            .order
            .iter()
            .filter(|&&c| keep(grids[c].place))
            .map(|&case| CaseOffer {
                case,
                place: grids[case].place,
                registration: match self.mode {
                    TwoLevelMode::Attention => {
                        current.attended[ti][case].expect("attended when stored")
                    }
                    _ => self.matrix.get(t, case),
                },
            })
            .collect();
        let generalised: Vec<PlaceOffer> = stored
            .places
            .iter()
            .filter(|&&p| keep(p))
            .filter_map(|&place| {
                current.general[ti][place].map(|registration| PlaceOffer {
                    place,
                    registration,
                })
            })
            .collect();
        match two_level_winner(self.mode, self.prior_places, &cases, &generalised) {
            Some((decider, reg)) => {
                let (place, at) = match decider {
                    Decider::Case(c) => (grids[c].place, grids[c].position),
                    Decider::Generalised(p) => (p, grids[stored.cases[p][0]].position),
                };
                Answer {
                    place: Some(place),
                    position: Some(estimated_position(at, &reg, &self.geometry)),
                }
            }
            None => Answer {
                place: None,
                position: None,
            },
        }
    }

    /// What the learner answers about each test grid of `test` after each case of `train` is
    /// stored in that order (see the module docs).
    pub fn answers(&self, test: &[usize], train: &[usize]) -> Result<Vec<TestAnswers>> {
        let places = self.dataset.places.len();
        let mut stored = Stored {
            order: Vec::with_capacity(train.len()),
            cases: vec![Vec::new(); places],
            sets: vec![0; places],
            places: Vec::new(),
        };
        let mut current = Current {
            general: vec![vec![None; places]; test.len()],
            attended: vec![vec![None; self.dataset.grids.len()]; test.len()],
            attended_grids: vec![None; self.dataset.grids.len()],
        };
        let mut out: Vec<TestAnswers> = test.iter().map(|_| TestAnswers::default()).collect();
        for &s in train {
            let p = self.dataset.grids[s].place;
            if stored.cases[p].is_empty() {
                stored.places.push(p);
            }
            stored.cases[p].push(s);
            if let Some(slots) = &self.slots {
                stored.sets[p] |= 1 << slots[s];
            }
            stored.order.push(s);
            self.update_place(test, p, &stored, &mut current)?;
            for (ti, &t) in test.iter().enumerate() {
                let truth = self.dataset.grids[t].place;
                let all = self.answer((ti, t), &stored, &current, |_| true);
                let own = match stored.cases[truth].is_empty() {
                    true => None,
                    false => {
                        self.answer((ti, t), &stored, &current, |q| q == truth)
                            .position
                    }
                };
                out[ti].answers.push(all);
                out[ti].true_place.push(own);
            }
        }
        Ok(out)
    }

    /// Brings place `p`'s registrations up to date after one of its cases was stored: the test
    /// grids against its generalised grid, or against each of its cases attended by it.
    fn update_place(
        &self,
        test: &[usize],
        p: usize,
        stored: &Stored,
        current: &mut Current,
    ) -> Result<()> {
        if self.mode.is_off() {
            return Ok(());
        }
        let cases = &stored.cases[p];
        let (first, set) = (cases[0], stored.sets[p]);
        let remembered = self.slots.is_some();
        // The generalised grid is made at most once per update, when some registration is new.
        let general = std::cell::OnceCell::new();
        let grid = || -> Result<&EvidenceGrid> {
            if general.get().is_none() {
                let _ = general.set(self.generalised(cases)?);
            }
            Ok(general.get().expect("just set"))
        };
        if self.mode.registers_generalised() {
            let key = |t| remembered.then_some((first, set, None, t));
            let regs = self.registrations(test, key, || grid().cloned())?;
            for (ti, r) in regs.into_iter().enumerate() {
                current.general[ti][p] = Some(r);
            }
        }
        if self.mode == TwoLevelMode::Attention {
            for &c in cases {
                let key = |t| remembered.then_some((first, set, Some((c, self.tau.to_bits())), t));
                let known = test
                    .iter()
                    .all(|&t| key(t).is_some_and(|k| self.scores.get(&k).is_some()));
                let weighted = match known {
                    true => None,
                    false => Some(attended_case(&self.framed(c, first), grid()?, self.tau)?),
                };
                // The same attended grid as at the case's last update: the same registrations.
                if weighted.is_some() && weighted == current.attended_grids[c] {
                    continue;
                }
                let regs = self.registrations(test, key, || {
                    weighted.clone().map_or_else(
                        || Ok(attended_case(&self.framed(c, first), grid()?, self.tau)?),
                        Ok,
                    )
                })?;
                for (ti, r) in regs.into_iter().enumerate() {
                    current.attended[ti][c] = Some(r);
                }
                // A remembered registration leaves the grid unknown (None), so a later update
                // never compares against a grid these registrations were not made against.
                current.attended_grids[c] = weighted;
            }
        }
        Ok(())
    }
}
