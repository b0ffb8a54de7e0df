//! Every knob of one experimental condition as written under `[settings]` in an experiment file
//! (or in a CLI settings file): the raw, unchecked form. [`Settings::check`] turns it into the
//! [`CheckedSettings`](crate::settings::CheckedSettings) that datasets, studies and the protocol take.

use placelearn_grid::{DEFAULT_CLAMP_LOG_ODDS, GridGeometry, SensingStrategy, SensorModel};
use placelearn_learner::{
    DEFAULT_PRIOR_PLACES, MbLogBase, MetricKind, RecognitionContext, RotationWindow, TwoLevelMode,
};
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
    /// σ of the Gaussian blur of the log-odds after fusion and before matching, cells
    /// (`placelearn_grid::smooth_log_odds`: truncated at 3σ, 0 outside the grid); 0, the default,
    /// smooths nothing. Left out of the canonical text when 0, so no study without it changes.
    #[serde(skip_serializing_if = "is_zero")]
    pub smooth_sigma_cells: f64,
}

/// Whether a σ is 0 (serde's test for leaving it out).
pub(crate) fn is_zero(value: &f64) -> bool {
    *value == 0.0
}

impl Default for GridSettings {
    fn default() -> Self {
        let g = GridGeometry::default();
        Self {
            rows: g.rows,
            cols: g.cols,
            cell_m: g.cell_m,
            clamp_log_odds: DEFAULT_CLAMP_LOG_ODDS,
            smooth_sigma_cells: 0.0,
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

/// The match metric, the registration window and the rotations searched.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearnerSettings {
    /// The cell match: `"ternary"` (with `tau`) or `"moravec-blackwell"`.
    pub metric: MetricKind,
    /// Confidence threshold of the ternary match, on certainty 2p − 1 (ignored otherwise).
    pub tau: f32,
    /// Largest registration shift in rows and columns, cells; `None` = half the grid.
    pub max_shift_cells: Option<usize>,
    /// Base of the Moravec/Blackwell logarithm: `"2"` (default; unknown cells score 0), `"e"`
    /// or `"10"` (ignored by the ternary match).
    pub mb_log_base: MbLogBase,
    /// Largest rotation of the short-term grid searched either way, degrees (Θ, in `[0, 180]`);
    /// 0 (the default) searches none: the paper's translation-only registration.
    pub rotation_window_deg: f64,
    /// Spacing of the rotations searched, degrees (Δ > 0, at most the window when it is on).
    pub rotation_step_deg: f64,
    /// How recognition uses each place's generalised grid (docs/DECISIONS.md §14): `"off"`
    /// (the default: cases only, the paper's learner), `"extra-case"`, `"prior"` or
    /// `"attention"`. Left out of the canonical text when off.
    #[serde(skip_serializing_if = "TwoLevelMode::is_off")]
    pub two_level: TwoLevelMode,
    /// Places whose cases compete under `two_level = "prior"` (1 to 10 000; default 2). Left
    /// out of the canonical text at its default.
    #[serde(skip_serializing_if = "is_default_prior_places")]
    pub prior_places: usize,
    /// What a tour's recognition knows besides the stop's grid (docs/DECISIONS.md §15):
    /// `"none"` (the default: nearest case) or `"recent-places"` (a forward filter over places
    /// with the training tour's moves); only studies of `kind = "tour-context"` take another
    /// value than the default. Left out of the canonical text when none.
    #[serde(skip_serializing_if = "RecognitionContext::is_none")]
    pub context: RecognitionContext,
}

/// Whether `prior_places` is its default (serde's test for leaving it out).
fn is_default_prior_places(value: &usize) -> bool {
    *value == DEFAULT_PRIOR_PLACES
}

impl Default for LearnerSettings {
    fn default() -> Self {
        Self {
            metric: MetricKind::Ternary,
            tau: placelearn_learner::DEFAULT_TAU,
            max_shift_cells: None,
            mb_log_base: MbLogBase::Two,
            rotation_window_deg: RotationWindow::off().rotation_window_deg,
            rotation_step_deg: RotationWindow::off().rotation_step_deg,
            two_level: TwoLevelMode::Off,
            prior_places: DEFAULT_PRIOR_PLACES,
            context: RecognitionContext::None,
        }
    }
}

/// The experimental protocol: how many independent datasets, which places, how many grids, runs
/// and cases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ProtocolSettings {
    /// Independent draws of the whole dataset (positions, headings, noise), each from its own
    /// derived seed; the runs below happen inside each. Verdicts use the variation between
    /// datasets.
    pub datasets: usize,
    /// Places whose grids make the dataset, in order (may be empty with `place_count`).
    pub places: Vec<String>,
    /// When set, each dataset uses this many places drawn at random (from its seed) from
    /// `places`, or from every place of the environment when `places` is empty; a larger count
    /// keeps the places of a smaller one, so conditions that differ only in the count share
    /// grids.
    pub place_count: Option<usize>,
    /// When set, the training cases per run are this many per place of a run (`n_train` is
    /// then ignored): the protocol for comparing different numbers of places.
    pub train_per_place: Option<usize>,
    /// Grids generated per place (the pool).
    pub grids_per_place: usize,
    /// Runs (random partitions and storage orders) per dataset, or per dataset and subset of
    /// places.
    pub runs: usize,
    /// Training cases stored per run; the curve is recorded after each one.
    pub n_train: usize,
    /// Test cases per run.
    pub n_test: usize,
    /// When set, every subset of this many of `places` is run separately and the curves are
    /// averaged over subsets (Figure 5).
    pub subset_size: Option<usize>,
    /// Every place region scaled by this factor about its centroid before positions are drawn
    /// (1: the regions of the environment file; smaller: places of smaller extent).
    pub place_scale: f64,
    /// When set, every place region is cut to the part within this radius (metres) of its
    /// centre before positions are drawn: places of one fixed extent, whatever the size of the
    /// room (the fixed-extent scaling studies). Not combined with `place_scale`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub place_radius_m: Option<f64>,
    /// Record coverage and margin: per training count, the distance from each test grid to the
    /// nearest stored case of its own place (`coverage_m`) and the score margin of its own place
    /// over the best other (`margin`), and once per condition the mean area of the places
    /// (`place_area_m2`). Off by default: those rows are only in the studies that ask.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub coverage: bool,
    /// When set, each test grid competes against every stored case of its own place and only
    /// the first this-many stored cases of the other places, in storage order: the control that
    /// holds the number of competing cases fixed while the number of places varies. Unset: every
    /// stored case competes. Only for the evidence-grid library's own protocol (not with
    /// `learner.two_level`, nor for the baselines' other methods).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub competing_cases: Option<usize>,
}

impl ProtocolSettings {
    /// What shapes the place regions, exactly: `[place_scale, place_radius_m]` as `f64` bits
    /// (the radius 0 when unset). Datasets and environments are cached by it.
    pub fn place_shape_bits(&self) -> [u64; 2] {
        [
            self.place_scale.to_bits(),
            self.place_radius_m.unwrap_or(0.0).to_bits(),
        ]
    }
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
            place_count: None,
            train_per_place: None,
            datasets: 20,
            grids_per_place: 6,
            runs: 400,
            n_train: 33,
            n_test: 3,
            subset_size: None,
            place_scale: 1.0,
            place_radius_m: None,
            coverage: false,
            competing_cases: None,
        }
    }
}

/// All the settings of one condition, as written in a file. Every table and key is optional;
/// defaults are the paper's.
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
    /// A tour through the environment (studies of `kind = "unsupervised"`).
    pub tour: crate::settings::tour::TourSettings,
    /// Unsupervised place learning (studies of `kind = "unsupervised"`).
    pub unsupervised: crate::settings::tour::UnsupervisedSettings,
    /// Change in the world between the days the grids are taken on (none by default).
    pub change: crate::settings::change::ChangeSettings,
    /// What a generated building makes alike, one factor at a time (nothing by default; only
    /// with `environment = { generated = … }`).
    #[serde(skip_serializing_if = "placelearn_sim::BuildingVariation::is_default")]
    pub building: placelearn_sim::BuildingVariation,
}
