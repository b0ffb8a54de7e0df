//! The two-level learner's answers to the test grids of one run (docs/DECISIONS.md §14), for
//! [`run_protocol_answers`](crate::protocol::run_protocol_answers): the same partitions, storage
//! orders and measures as the paper's learner, with each place's generalised grid kept up to
//! date as its cases are stored.
//!
//! After each stored case, its place's generalised grid is rebuilt from the place's stored
//! cases in storage order (the first the frame, every other placed by its registration against
//! the first, read from the score matrix), then, by the mode: the test grids are registered
//! against it (`extra-case`, `prior`), or against each of the place's cases attended by it
//! (`attention`). The other places' registrations are kept. Each test grid's answer is
//! [`two_level_winner`] over the stored cases' registrations (the score matrix's, or the
//! attended ones) and the generalised grids'; the position estimate is the winner's position
//! (a generalised grid's is its frame case's) plus the shift. The own-place estimate is the same
//! rule over the test grid's own place only.

use crate::error::Result;
use crate::protocol::learning_curve::{Answer, TestAnswers};
use crate::protocol::score_matrix::ScoreMatrix;
use crate::simulate::dataset::Dataset;
use placelearn_grid::GridGeometry;
use placelearn_learner::{
    CaseOffer, Decider, FramedCase, Metric, PlaceOffer, PreparedGrid, Registration,
    RegistrationWindow, TwoLevelMode, attended_case, estimated_position, generalised_grid,
    two_level_winner,
};
use rayon::prelude::*;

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
}

/// What a run has stored so far: every case in storage order, per place its cases in storage
/// order (the first is the frame of its generalised grid), and the places in the order they
/// were first stored.
struct Stored {
    order: Vec<usize>,
    cases: Vec<Vec<usize>>,
    places: Vec<usize>,
}

impl<'a> TwoLevelAnswers<'a> {
    /// The learner of `mode` on `dataset`, whose pairwise registrations are `matrix` (under
    /// `metric` and `window`, no rotation); the test grids are prepared once here.
    pub fn new(
        dataset: &'a Dataset,
        matrix: &'a ScoreMatrix,
        (metric, window): (Metric, RegistrationWindow),
        (mode, prior_places, tau): (TwoLevelMode, usize, f32),
        geometry: GridGeometry,
    ) -> Self {
        let prepared = dataset
            .grids
            .par_iter()
            .map(|g| metric.prepare(&g.grid))
            .collect();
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

    /// Registers every test grid of `test` against `stored` (a grid prepared here).
    fn register_tests(&self, test: &[usize], stored: &PreparedGrid) -> Result<Vec<Registration>> {
        test.iter()
            .map(|&t| {
                Ok(self
                    .metric
                    .register(&self.prepared[t], stored, self.window)?)
            })
            .collect()
    }

    /// The answer to test grid number `ti` (dataset grid `t`) after the cases of `stored`,
    /// restricted to the places `keep` says.
    fn answer(
        &self,
        (ti, t): (usize, usize),
        stored: &Stored,
        general: &[Vec<Option<Registration>>],
        attended: &[Vec<Option<Registration>>],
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
                    TwoLevelMode::Attention => attended[ti][case].expect("attended when stored"),
                    _ => *self.matrix.get(t, case),
                },
            })
            .collect();
        let generalised: Vec<PlaceOffer> = stored
            .places
            .iter()
            .filter(|&&p| keep(p))
            .filter_map(|&place| {
                general[ti][place].map(|registration| PlaceOffer {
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
        let n = self.dataset.grids.len();
        let places = self.dataset.places.len();
        let mut stored = Stored {
            order: Vec::with_capacity(train.len()),
            cases: vec![Vec::new(); places],
            places: Vec::new(),
        };
        let mut general = vec![vec![None; places]; test.len()];
        let mut attended = vec![vec![None; n]; test.len()];
        let mut out: Vec<TestAnswers> = test.iter().map(|_| TestAnswers::default()).collect();
        for &s in train {
            let p = self.dataset.grids[s].place;
            if stored.cases[p].is_empty() {
                stored.places.push(p);
            }
            stored.cases[p].push(s);
            stored.order.push(s);
            self.update_place(test, p, &stored, &mut general, &mut attended)?;
            for (ti, &t) in test.iter().enumerate() {
                let truth = self.dataset.grids[t].place;
                let all = self.answer((ti, t), &stored, &general, &attended, |_| true);
                let own = match stored.cases[truth].is_empty() {
                    true => None,
                    false => {
                        self.answer((ti, t), &stored, &general, &attended, |q| q == truth)
                            .position
                    }
                };
                out[ti].answers.push(all);
                out[ti].true_place.push(own);
            }
        }
        Ok(out)
    }

    /// Rebuilds place `p`'s generalised grid from its stored cases and registers the test grids
    /// against what the mode matches: the grid itself, or each of the place's cases attended.
    fn update_place(
        &self,
        test: &[usize],
        p: usize,
        stored: &Stored,
        general: &mut [Vec<Option<Registration>>],
        attended: &mut [Vec<Option<Registration>>],
    ) -> Result<()> {
        if self.mode.is_off() {
            return Ok(());
        }
        let cases = &stored.cases[p];
        let first = cases[0];
        let framed: Vec<FramedCase<'_>> = cases.iter().map(|&c| self.framed(c, first)).collect();
        let grid = generalised_grid(&framed)?;
        if self.mode.registers_generalised() {
            let regs = self.register_tests(test, &self.metric.prepare(&grid))?;
            for (ti, r) in regs.into_iter().enumerate() {
                general[ti][p] = Some(r);
            }
        }
        if self.mode == TwoLevelMode::Attention {
            for (&c, case) in cases.iter().zip(&framed) {
                let weighted = attended_case(case, &grid, self.tau)?;
                let regs = self.register_tests(test, &self.metric.prepare(&weighted))?;
                for (ti, r) in regs.into_iter().enumerate() {
                    attended[ti][c] = Some(r);
                }
            }
        }
        Ok(())
    }
}
