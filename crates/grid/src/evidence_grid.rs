//! The evidence grid: per-cell log-odds of occupancy, centred on the robot, aligned with the world.

use crate::error::{GridError, invalid};
use crate::geometry::Point2;
use crate::grid_geometry::GridGeometry;

/// Default clamp on the magnitude of a cell's log-odds: 4.0, i.e. p ∈ [0.018, 0.982].
pub const DEFAULT_CLAMP_LOG_ODDS: f32 = 4.0;

/// Probability from log-odds: `p = 1 / (1 + e^-L)`.
pub fn probability_from_log_odds(l: f32) -> f32 {
    1.0 / (1.0 + (-l).exp())
}

/// Log-odds from probability: `L = ln(p / (1 - p))`.
pub fn log_odds_from_probability(p: f64) -> f64 {
    (p / (1.0 - p)).ln()
}

/// An R × C grid of occupancy evidence in log-odds, prior p = 0.5 (L = 0).
///
/// Cells are square and aligned with the world axes; the grid is centred on `centre`, the
/// robot's (first) position. Every cell's log-odds stays within `±clamp_log_odds`, so no cell is
/// ever certain.
#[derive(Debug, Clone, PartialEq)]
pub struct EvidenceGrid {
    geometry: GridGeometry,
    centre: Point2,
    clamp_log_odds: f32,
    log_odds: Vec<f32>,
}

impl EvidenceGrid {
    /// An empty grid (every cell at the prior) with the default clamp.
    pub fn new(geometry: GridGeometry, centre: Point2) -> Result<Self, GridError> {
        Self::with_clamp(geometry, centre, DEFAULT_CLAMP_LOG_ODDS)
    }

    /// An empty grid with a given clamp on the log-odds magnitude (finite, > 0).
    pub fn with_clamp(
        geometry: GridGeometry,
        centre: Point2,
        clamp_log_odds: f32,
    ) -> Result<Self, GridError> {
        geometry.validate()?;
        if !(clamp_log_odds.is_finite() && clamp_log_odds > 0.0) {
            return Err(invalid(
                "clamp_log_odds",
                clamp_log_odds,
                "a finite number > 0",
            ));
        }
        if !(centre.x.is_finite() && centre.y.is_finite()) {
            return Err(invalid(
                "grid centre",
                format!("{centre:?}"),
                "finite coordinates",
            ));
        }
        Ok(Self {
            geometry,
            centre,
            clamp_log_odds,
            log_odds: vec![0.0; geometry.cells()],
        })
    }

    /// A grid from stored log-odds (row-major); values are clamped.
    pub fn from_log_odds(
        geometry: GridGeometry,
        centre: Point2,
        clamp_log_odds: f32,
        log_odds: Vec<f32>,
    ) -> Result<Self, GridError> {
        let mut grid = Self::with_clamp(geometry, centre, clamp_log_odds)?;
        if log_odds.len() != geometry.cells() {
            return Err(GridError::GeometryMismatch(format!(
                "{} values for a {}×{} grid",
                log_odds.len(),
                geometry.rows,
                geometry.cols
            )));
        }
        if log_odds.iter().any(|l| l.is_nan()) {
            return Err(GridError::InvalidReading("NaN log-odds value".into()));
        }
        grid.log_odds = log_odds
            .into_iter()
            .map(|l| l.clamp(-clamp_log_odds, clamp_log_odds))
            .collect();
        Ok(grid)
    }

    /// The grid's shape.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.geometry.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.geometry.cols
    }

    /// The world point at the grid's centre (the robot's first position), metres.
    pub fn centre(&self) -> Point2 {
        self.centre
    }

    /// The clamp on the log-odds magnitude.
    pub fn clamp_log_odds(&self) -> f32 {
        self.clamp_log_odds
    }

    /// Row-major log-odds of every cell.
    pub fn log_odds(&self) -> &[f32] {
        &self.log_odds
    }

    /// Row-major log-odds of every cell, for writers inside this crate that keep them within
    /// the clamp.
    pub(crate) fn log_odds_mut(&mut self) -> &mut [f32] {
        &mut self.log_odds
    }

    /// Log-odds of cell (row, col).
    pub fn log_odds_at(&self, row: usize, col: usize) -> f32 {
        self.log_odds[row * self.geometry.cols + col]
    }

    /// Probability of occupancy of cell (row, col).
    pub fn probability(&self, row: usize, col: usize) -> f32 {
        probability_from_log_odds(self.log_odds_at(row, col))
    }

    /// Certainty `c = 2p − 1 ∈ (−1, 1)` of cell (row, col): positive for occupied.
    pub fn certainty(&self, row: usize, col: usize) -> f32 {
        2.0 * self.probability(row, col) - 1.0
    }

    /// Adds `delta` log-odds to the cell with row-major index `index`, then clamps.
    pub fn add_log_odds(&mut self, index: usize, delta: f32) {
        let c = self.clamp_log_odds;
        let cell = &mut self.log_odds[index];
        *cell = (*cell + delta).clamp(-c, c);
    }

    /// Adds a whole grid's worth of log-odds evidence (row-major, same geometry), then clamps.
    pub fn add_evidence(&mut self, evidence: &[f32]) {
        assert_eq!(
            evidence.len(),
            self.log_odds.len(),
            "evidence of another geometry"
        );
        let c = self.clamp_log_odds;
        for (cell, e) in self.log_odds.iter_mut().zip(evidence) {
            *cell = (*cell + e).clamp(-c, c);
        }
    }

    /// Number of cells whose log-odds differ from the prior.
    pub fn touched_cells(&self) -> usize {
        self.log_odds.iter().filter(|&&l| l != 0.0).count()
    }
}
