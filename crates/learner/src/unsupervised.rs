//! Learning places without labels from a sequence of stops (docs/DECISIONS.md, "Unsupervised
//! place learning").
//!
//! At each stop the new grid is recognised by the one rule, [`NearestCase`] (highest registered
//! score, ties to the case stored first). When the winner's [normalised
//! score](crate::normalised_score) is at least the threshold the grid is stored under the
//! winner's place; otherwise (or with an empty library) it starts a new place. Each case keeps
//! its offset from its place's frame (the centre of the place's first case): the winner's offset
//! plus the registration shift in metres.
//!
//! The [`TopologicalMap`] joins the places of consecutive stops. **Expectations**: when asked,
//! the places joined to the previous stop's place are checked first, each of their cases
//! registered only over a window of `expectation_half_cells` around the expected shift (the
//! previous stop's offset plus the odometry, less the edge's mean frame translation and the
//! case's offset); if the best of those is recognised with a normalised score at or above the
//! threshold it is the answer, else the full search runs as without expectations (so then the
//! answer is the same). Registrations and shifts searched are counted per stop: a deterministic
//! measure of cost.

use crate::error::LearnerError;
use crate::metric::{Metric, PreparedGrid};
use crate::nearest_case::NearestCase;
use crate::normalised_score::normalised_score;
use crate::registration::{Registration, RegistrationWindow};
use crate::topological_map::TopologicalMap;
use crate::window_around::{WindowAround, register_ternary_around};
use placelearn_grid::{EvidenceGrid, GridGeometry};

/// The parameters of unsupervised learning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnsupervisedParams {
    /// A winner's normalised score below this starts a new place.
    pub threshold: f64,
    /// The full registration window.
    pub window: RegistrationWindow,
    /// Half-width, cells, of the window around an expected shift.
    pub expectation_half_cells: usize,
}

/// A stored case: its place and its offset from the place's frame.
#[derive(Debug, Clone)]
pub struct LearnedCase {
    /// The learned place.
    pub place: usize,
    /// Offset of the case's centre from its place's frame, metres (east, north).
    pub offset_m: (f64, f64),
    grid: PreparedGrid,
}

/// What happened at one stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopOutcome {
    /// The learned place the stop was stored under.
    pub place: usize,
    /// Whether the stop started that place.
    pub new_place: bool,
    /// The winner's normalised score (`None` with an empty library).
    pub normalised: Option<f64>,
    /// Registrations computed at this stop.
    pub registrations: usize,
    /// Shifts searched by those registrations.
    pub shifts: usize,
    /// Whether an expected place was accepted without the full search.
    pub expected: bool,
}

/// An unsupervised learner: its cases, the map, and where the previous stop was.
#[derive(Debug, Clone)]
pub struct UnsupervisedLearner {
    metric: Metric,
    params: UnsupervisedParams,
    geometry: Option<GridGeometry>,
    cases: Vec<LearnedCase>,
    map: TopologicalMap,
    previous: Option<(usize, (f64, f64))>,
}

/// The winner among offered registrations: its case, registration and normalised score.
type Winner = (usize, Registration, f64);

impl UnsupervisedLearner {
    /// A learner with no cases. Only the ternary metric has a normalised score.
    pub fn new(metric: Metric, params: UnsupervisedParams) -> Result<Self, LearnerError> {
        metric.validate()?;
        if !matches!(metric, Metric::Ternary { .. }) {
            return Err(LearnerError::MetricMismatch(format!(
                "unsupervised learning needs the ternary metric (its normalised score), not {}",
                metric.label()
            )));
        }
        if !params.threshold.is_finite() {
            return Err(LearnerError::InvalidParameter {
                key: "threshold",
                value: params.threshold.to_string(),
                allowed: "a finite number",
            });
        }
        Ok(Self {
            metric,
            params,
            geometry: None,
            cases: Vec::new(),
            map: TopologicalMap::default(),
            previous: None,
        })
    }

    /// The stored cases, in storage order.
    pub fn cases(&self) -> &[LearnedCase] {
        &self.cases
    }

    /// The topological map.
    pub fn map(&self) -> &TopologicalMap {
        &self.map
    }

    /// Number of learned places.
    pub fn places(&self) -> usize {
        self.map.places()
    }

    fn ternary<'a>(&self, p: &'a PreparedGrid) -> &'a crate::TernaryGrid {
        match p {
            PreparedGrid::Ternary(t) => t,
            PreparedGrid::MoravecBlackwell(_) => unreachable!("the learner is ternary"),
        }
    }

    fn check_geometry(&mut self, grid: &EvidenceGrid) -> Result<GridGeometry, LearnerError> {
        let g = *grid.geometry();
        match self.geometry {
            None => self.geometry = Some(g),
            Some(have) => crate::check_same_geometry(&g, &have)?,
        }
        Ok(g)
    }

    /// The winner of a full search over every case, with registrations and shifts counted.
    fn full_search(
        &self,
        short: &PreparedGrid,
        geometry: &GridGeometry,
        cost: &mut (usize, usize),
    ) -> Result<Option<Winner>, LearnerError> {
        let mut nearest = NearestCase::default();
        for (i, case) in self.cases.iter().enumerate() {
            nearest.offer(
                i,
                self.metric
                    .register(short, &case.grid, self.params.window)?,
            );
            cost.0 += 1;
            cost.1 += self.params.window.shift_count(geometry);
        }
        Ok(self.winner(short, &nearest))
    }

    fn winner(&self, short: &PreparedGrid, nearest: &NearestCase) -> Option<Winner> {
        nearest.best().map(|(i, r)| {
            let n = normalised_score(self.ternary(short), self.ternary(&self.cases[i].grid), r);
            (i, *r, n)
        })
    }

    /// The winner among the cases of the places joined to the previous stop's, each searched
    /// around its expected shift.
    fn expected_search(
        &self,
        short: &PreparedGrid,
        geometry: &GridGeometry,
        odometry_m: (f64, f64),
        cost: &mut (usize, usize),
    ) -> Result<Option<Winner>, LearnerError> {
        let Some((from, offset)) = self.previous else {
            return Ok(None);
        };
        let mut nearest = NearestCase::default();
        for (place, frame) in self.map.neighbours(from) {
            // Where the new stop should stand in `place`'s frame.
            let expected = (
                offset.0 + odometry_m.0 - frame.0,
                offset.1 + odometry_m.1 - frame.1,
            );
            for (i, case) in self
                .cases
                .iter()
                .enumerate()
                .filter(|(_, c)| c.place == place)
            {
                let (dx, dy) = (expected.0 - case.offset_m.0, expected.1 - case.offset_m.1);
                let window = WindowAround {
                    centre_rows: (-dy / geometry.cell_m).round().clamp(-1e6, 1e6) as i32,
                    centre_cols: (dx / geometry.cell_m).round().clamp(-1e6, 1e6) as i32,
                    half: self.params.expectation_half_cells,
                };
                let (r, searched) =
                    register_ternary_around(self.ternary(short), self.ternary(&case.grid), window)?;
                cost.0 += 1;
                cost.1 += searched;
                if let Some(r) = r {
                    nearest.offer(i, r);
                }
            }
        }
        Ok(self.winner(short, &nearest))
    }

    /// Learns from the grid of the next stop, reached with `odometry_m` (east, north, metres)
    /// from the previous stop; with `expectations` the map's expected places are checked first.
    pub fn observe(
        &mut self,
        grid: &EvidenceGrid,
        odometry_m: (f64, f64),
        expectations: bool,
    ) -> Result<StopOutcome, LearnerError> {
        let geometry = self.check_geometry(grid)?;
        let short = self.metric.prepare(grid);
        let mut cost = (0, 0);
        let threshold = self.params.threshold;
        let mut expected = false;
        let mut winner = None;
        if expectations {
            winner = self
                .expected_search(&short, &geometry, odometry_m, &mut cost)?
                .filter(|w| w.2 >= threshold);
            expected = winner.is_some();
        }
        if winner.is_none() {
            winner = self.full_search(&short, &geometry, &mut cost)?;
        }
        let normalised = winner.map(|w| w.2);
        let (place, offset_m, new_place) = match winner {
            Some((i, r, n)) if n >= threshold => {
                let (dx, dy) = r.shift_m(&geometry);
                let o = self.cases[i].offset_m;
                (self.cases[i].place, (o.0 + dx, o.1 + dy), false)
            }
            _ => (self.map.add_place(), (0.0, 0.0), true),
        };
        self.map.add_case(place);
        if let Some((from, o)) = self.previous {
            let frame = (
                o.0 + odometry_m.0 - offset_m.0,
                o.1 + odometry_m.1 - offset_m.1,
            );
            self.map.add_move(from, place, odometry_m, frame);
        }
        self.previous = Some((place, offset_m));
        self.cases.push(LearnedCase {
            place,
            offset_m,
            grid: short,
        });
        Ok(StopOutcome {
            place,
            new_place,
            normalised,
            registrations: cost.0,
            shifts: cost.1,
            expected,
        })
    }

    /// The learned place of `grid` by the full search (nothing is learned): the winner's place
    /// and normalised score; `None` with an empty library.
    pub fn recognize(&self, grid: &EvidenceGrid) -> Result<Option<(usize, f64)>, LearnerError> {
        if let Some(have) = self.geometry {
            crate::check_same_geometry(grid.geometry(), &have)?;
        }
        let short = self.metric.prepare(grid);
        let winner = self.full_search(&short, grid.geometry(), &mut (0, 0))?;
        Ok(winner.map(|(i, _, n)| (self.cases[i].place, n)))
    }
}
