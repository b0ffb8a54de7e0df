//! The case library: learning by storing labelled grids, recognition by nearest neighbour.

use crate::error::{LearnerError, invalid};
use crate::metric::{Metric, PreparedGrid};
use crate::nearest_case::{NearestCase, estimated_position};
use crate::registration::{Registration, RegistrationWindow, check_same_geometry};
use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};

/// One stored case: a training grid with its place name and the robot's true position.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The place the grid was taken in.
    pub place: String,
    /// The robot's (first) position when the grid was taken, metres.
    pub position: Point2,
    /// The evidence grid.
    pub grid: EvidenceGrid,
}

impl Case {
    /// The position of a robot whose grid registers against this case at `registration`: the
    /// case's position plus the registration shift in metres ([`estimated_position`]).
    pub fn position_at(&self, registration: &Registration) -> Point2 {
        estimated_position(self.position, registration, self.grid.geometry())
    }
}

/// The answer of [`PlaceLibrary::recognize`].
#[derive(Debug, Clone, PartialEq)]
pub struct Recognition {
    /// The place of the best-matching case.
    pub place: String,
    /// Its registered score.
    pub score: f64,
    /// Index of the best-matching case in [`PlaceLibrary::cases`].
    pub case_index: usize,
    /// The best registration against that case.
    pub registration: Registration,
    /// Position estimate: the case's position plus the registration shift in metres.
    pub estimated_position: Point2,
}

/// A place's generalised grid in a library with two levels (docs/DECISIONS.md §14): its
/// cases registered into its first case's frame, log-odds averaged.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralisedPlace {
    /// The place's name.
    pub place: String,
    /// The generalised grid (the frame case's geometry, centre and clamp).
    pub grid: EvidenceGrid,
}

/// A library of cases, learned incrementally, with each stored grid prepared once; with two
/// levels, also each place's generalised grid.
#[derive(Debug, Clone)]
pub struct PlaceLibrary {
    metric: Metric,
    window: RegistrationWindow,
    cases: Vec<Case>,
    prepared: Vec<PreparedGrid>,
    /// The places' generalised grids, in the order the places were first stored; empty for a
    /// library of cases only.
    pub(crate) generalised: Vec<GeneralisedPlace>,
}

impl PartialEq for PlaceLibrary {
    /// Libraries are equal when metric, window, cases and generalised grids are (the prepared
    /// grids follow).
    fn eq(&self, other: &Self) -> bool {
        self.metric == other.metric
            && self.window == other.window
            && self.cases == other.cases
            && self.generalised == other.generalised
    }
}

impl PlaceLibrary {
    /// An empty library that scores with `metric` over the shifts of `window`.
    ///
    /// Errors when the metric is invalid (e.g. `learner.tau` outside (0, 1)).
    pub fn new(metric: Metric, window: RegistrationWindow) -> Result<Self, LearnerError> {
        metric.validate()?;
        Ok(Self {
            metric,
            window,
            cases: Vec::new(),
            prepared: Vec::new(),
            generalised: Vec::new(),
        })
    }

    /// Stores a training grid (learning). The same place may have many grids. Returns the new
    /// case's index. Forgets the generalised grids, if any (they no longer describe the cases;
    /// [`build_generalised`](Self::build_generalised) makes them again).
    ///
    /// Errors when the place name is empty, the position is not finite, or the grid's geometry
    /// differs from the cases already stored.
    pub fn add(
        &mut self,
        place: impl Into<String>,
        position: Point2,
        grid: EvidenceGrid,
    ) -> Result<usize, LearnerError> {
        let place = place.into();
        if place.trim().is_empty() {
            return Err(invalid(
                "place",
                format!("{place:?}"),
                "a non-empty place name",
            ));
        }
        if !(position.x.is_finite() && position.y.is_finite()) {
            return Err(invalid(
                "case position",
                format!("{position:?}"),
                "finite coordinates",
            ));
        }
        if let Some(first) = self.cases.first() {
            check_same_geometry(grid.geometry(), first.grid.geometry())?;
        }
        self.generalised.clear();
        self.prepared.push(self.metric.prepare(&grid));
        self.cases.push(Case {
            place,
            position,
            grid,
        });
        Ok(self.cases.len() - 1)
    }

    /// The stored grids prepared with the library's metric, in case order.
    pub(crate) fn prepared(&self) -> &[PreparedGrid] {
        &self.prepared
    }

    /// The stored cases, in storage order.
    pub fn cases(&self) -> &[Case] {
        &self.cases
    }

    /// Number of stored cases.
    pub fn len(&self) -> usize {
        self.cases.len()
    }

    /// True when no case is stored.
    pub fn is_empty(&self) -> bool {
        self.cases.is_empty()
    }

    /// The distinct place names, in order of first appearance.
    pub fn place_names(&self) -> Vec<&str> {
        let mut names: Vec<&str> = Vec::new();
        for case in &self.cases {
            if !names.contains(&case.place.as_str()) {
                names.push(&case.place);
            }
        }
        names
    }

    /// The metric the library scores with.
    pub fn metric(&self) -> Metric {
        self.metric
    }

    /// The registration window.
    pub fn window(&self) -> RegistrationWindow {
        self.window
    }

    /// The geometry shared by every case, if any is stored.
    pub fn geometry(&self) -> Option<GridGeometry> {
        self.cases.first().map(|c| *c.grid.geometry())
    }

    /// Recognises the place of a new grid: the nearest neighbour by registered score
    /// ([`NearestCase`]: ties go to the lowest case index), with the position estimate of that
    /// case's registration ([`estimated_position`]).
    ///
    /// Errors when the library is empty or the grid's geometry differs from the cases'.
    pub fn recognize(&self, grid: &EvidenceGrid) -> Result<Recognition, LearnerError> {
        self.recognize_prepared(&self.metric.prepare(grid))
    }

    /// [`recognize`](Self::recognize) for a grid already prepared with this library's metric.
    pub fn recognize_prepared(&self, short: &PreparedGrid) -> Result<Recognition, LearnerError> {
        if self.cases.is_empty() {
            return Err(LearnerError::EmptyLibrary);
        }
        let mut nearest = NearestCase::default();
        for (index, stored) in self.prepared.iter().enumerate() {
            nearest.offer(index, self.metric.register(short, stored, self.window)?);
        }
        let (case_index, registration) = nearest.best().ok_or(LearnerError::EmptyLibrary)?;
        Ok(self.recognition(case_index, *registration))
    }

    /// [`recognize`](Self::recognize), exactly, by a search that visits cases best bound first
    /// and stops when no remaining case can beat the best found
    /// ([`nearest_case`](crate::nearest_case)): much faster for large libraries.
    pub fn recognize_pruned(&self, grid: &EvidenceGrid) -> Result<Recognition, LearnerError> {
        let short = self.metric.prepare(grid);
        let found =
            crate::library_search::nearest_case(self.metric, self.window, &short, &self.prepared)?;
        let (case_index, registration) = found.ok_or(LearnerError::EmptyLibrary)?;
        Ok(self.recognition(case_index, registration))
    }

    /// The recognition of case `case_index` with its registration.
    pub(crate) fn recognition(&self, case_index: usize, registration: Registration) -> Recognition {
        let case = &self.cases[case_index];
        Recognition {
            place: case.place.clone(),
            score: registration.score,
            case_index,
            registration,
            estimated_position: case.position_at(&registration),
        }
    }

    /// The registration of `grid` against every case, in case order.
    pub fn register_all(&self, grid: &EvidenceGrid) -> Result<Vec<Registration>, LearnerError> {
        let short = self.metric.prepare(grid);
        self.prepared
            .iter()
            .map(|stored| self.metric.register(&short, stored, self.window))
            .collect()
    }
}
