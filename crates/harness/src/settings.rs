//! Every knob of one experimental condition, as written under `[settings]` in an experiment
//! file, and its validation before any work starts.

use placelearn_grid::{DEFAULT_CLAMP_LOG_ODDS, GridGeometry, SensingStrategy, SensorModel};
use placelearn_learner::{Metric, RegistrationWindow};
use placelearn_sim::{RobotSpec, SonarParams};
use serde::{Deserialize, Serialize};

/// Grid shape and clamp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GridSettings {
    /// Rows of every grid.
    pub rows: usize,
    /// Columns of every grid.
    pub cols: usize,
    /// Cell side, metres.
    pub cell_m: f64,
    /// Largest magnitude of a cell's log-odds.
    pub clamp_log_odds: f32,
}

impl Default for GridSettings {
    fn default() -> Self {
        let g = GridGeometry::default();
        Self {
            rows: g.rows,
            cols: g.cols,
            cell_m: g.cell_m,
            clamp_log_odds: DEFAULT_CLAMP_LOG_ODDS,
        }
    }
}

impl GridSettings {
    /// The grid geometry.
    pub fn geometry(&self) -> GridGeometry {
        GridGeometry {
            rows: self.rows,
            cols: self.cols,
            cell_m: self.cell_m,
        }
    }
}

/// Which cell match, in files: `learner.metric = "ternary"` (with `learner.tau`) or
/// `learner.metric = "moravec-blackwell"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum MetricKind {
    /// The paper's ternary F.
    #[default]
    Ternary,
    /// Moravec & Blackwell's log match.
    MoravecBlackwell,
}

/// The match metric and registration window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearnerSettings {
    /// The cell match.
    pub metric: MetricKind,
    /// Confidence threshold of the ternary match, on certainty 2p − 1 (ignored otherwise).
    pub tau: f32,
    /// Largest registration shift in rows and columns, cells; `None` = half the grid.
    pub max_shift_cells: Option<usize>,
}

impl Default for LearnerSettings {
    fn default() -> Self {
        Self {
            metric: MetricKind::Ternary,
            tau: 2.0 / 3.0,
            max_shift_cells: None,
        }
    }
}

impl LearnerSettings {
    /// The learner's metric.
    pub fn metric(&self) -> Metric {
        match self.metric {
            MetricKind::Ternary => Metric::Ternary { tau: self.tau },
            MetricKind::MoravecBlackwell => Metric::MoravecBlackwell,
        }
    }

    /// The registration window for grids of `geometry`.
    pub fn window(&self, geometry: &GridGeometry) -> RegistrationWindow {
        match self.max_shift_cells {
            Some(s) => RegistrationWindow {
                max_shift_rows: s,
                max_shift_cols: s,
            },
            None => RegistrationWindow::half_grid(geometry),
        }
    }
}

/// The experimental protocol: which places, how many grids, runs and cases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ProtocolSettings {
    /// Places whose grids make the dataset, in order.
    pub places: Vec<String>,
    /// Grids generated per place (the pool).
    pub grids_per_place: usize,
    /// Runs (random partitions and storage orders) per condition, or per subset of places.
    pub runs: usize,
    /// Training cases stored per run; the curve is recorded after each one.
    pub n_train: usize,
    /// Test cases per run.
    pub n_test: usize,
    /// When set, every subset of this many of `places` is run separately and the curves are
    /// averaged over subsets (Figure 5).
    pub subset_size: Option<usize>,
}

impl Default for ProtocolSettings {
    fn default() -> Self {
        Self {
            places: [
                "lower-left-room",
                "lower-right-room",
                "middle-right-room",
                "upper-left-room",
                "left-of-table",
                "right-of-table",
            ]
            .map(String::from)
            .to_vec(),
            grids_per_place: 6,
            runs: 400,
            n_train: 33,
            n_test: 3,
            subset_size: None,
        }
    }
}

/// All the settings of one condition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    /// Robot body and ring.
    pub robot: RobotSpec,
    /// Sonar physics.
    pub sonar: SonarParams,
    /// Sensing strategy.
    pub strategy: SensingStrategy,
    /// Grid shape.
    pub grid: GridSettings,
    /// Sensor model.
    pub sensor_model: SensorModel,
    /// Metric and registration.
    pub learner: LearnerSettings,
    /// Protocol.
    pub protocol: ProtocolSettings,
}

impl Settings {
    /// Checks every value and the consistency of the protocol; the message names the key and
    /// the allowed range. `known_places` are the environment's place names.
    pub fn validate(&self, known_places: &[&str]) -> Result<(), String> {
        self.robot.validate().map_err(|e| e.to_string())?;
        self.sonar.validate().map_err(|e| e.to_string())?;
        self.strategy.validate().map_err(|e| e.to_string())?;
        self.grid.geometry().validate().map_err(|e| e.to_string())?;
        if !(self.grid.clamp_log_odds.is_finite()
            && self.grid.clamp_log_odds > 0.0
            && self.grid.clamp_log_odds <= 20.0)
        {
            return Err(format!(
                "invalid grid.clamp_log_odds = {}: allowed range is 0 < clamp_log_odds ≤ 20",
                self.grid.clamp_log_odds
            ));
        }
        self.sensor_model.validate().map_err(|e| e.to_string())?;
        self.learner
            .metric()
            .validate()
            .map_err(|e| e.to_string())?;
        if let Some(s) = self.learner.max_shift_cells
            && s > 4096
        {
            return Err(format!(
                "invalid learner.max_shift_cells = {s}: allowed range is 0 to 4096"
            ));
        }
        let p = &self.protocol;
        if p.places.is_empty() {
            return Err("protocol.places is empty: name at least one place".into());
        }
        for (i, name) in p.places.iter().enumerate() {
            if !known_places.contains(&name.as_str()) {
                return Err(format!(
                    "protocol.places[{i}] = {name:?} is not a place of the environment; known places: {}",
                    known_places.join(", ")
                ));
            }
            if p.places[..i].contains(name) {
                return Err(format!("protocol.places[{i}] = {name:?} is listed twice"));
            }
        }
        if !(1..=10_000).contains(&p.grids_per_place) {
            return Err(format!(
                "invalid protocol.grids_per_place = {}: allowed range is 1 to 10000",
                p.grids_per_place
            ));
        }
        if !(1..=1_000_000).contains(&p.runs) {
            return Err(format!(
                "invalid protocol.runs = {}: allowed range is 1 to 1000000",
                p.runs
            ));
        }
        if p.n_train == 0 || p.n_test == 0 {
            return Err(format!(
                "invalid protocol.n_train = {}, n_test = {}: both must be at least 1",
                p.n_train, p.n_test
            ));
        }
        let places_in_pool = match p.subset_size {
            Some(k) if k == 0 || k > p.places.len() => {
                return Err(format!(
                    "invalid protocol.subset_size = {k}: allowed range is 1 to {} (the number of places)",
                    p.places.len()
                ));
            }
            Some(k) => k,
            None => p.places.len(),
        };
        let pool = places_in_pool * p.grids_per_place;
        if p.n_train + p.n_test > pool {
            return Err(format!(
                "protocol.n_train + n_test = {} exceeds the pool of {pool} grids ({places_in_pool} places × {} grids_per_place)",
                p.n_train + p.n_test,
                p.grids_per_place
            ));
        }
        let cells = self.grid.geometry().cells() as u128;
        let grids = (p.places.len() * p.grids_per_place) as u128;
        let bytes = grids * cells * 4 + grids * grids * 32;
        if bytes > 8 << 30 {
            return Err(format!(
                "the dataset would need about {} MiB ({grids} grids of {cells} cells and their score matrix): allowed at most 8192 MiB",
                bytes >> 20
            ));
        }
        Ok(())
    }
}
