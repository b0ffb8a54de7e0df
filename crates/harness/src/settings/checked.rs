//! Settings that passed every check (the linfa pattern: raw settings → `check` → a type only the
//! check can make). Datasets, score matrices, studies and the protocol take these types, so no
//! unchecked value reaches the work.

use crate::settings::change::ChangeSettings;
use crate::settings::error::{InTable, SettingsError};
use crate::settings::limits::{
    MAX_CLAMP_LOG_ODDS, MAX_DATASET_MIB, MAX_PRIOR_PLACES, check_shift_cells,
};
use crate::settings::raw::{LearnerSettings, ProtocolSettings, Settings};
use crate::settings::tour::{TourSettings, UnsupervisedSettings};
use placelearn_grid::{GridGeometry, SensingStrategy, SensorModel};
use placelearn_learner::{Metric, RegistrationWindow, RotationWindow};
use placelearn_sim::BuildingVariation;
use placelearn_sim::{RobotSpec, SonarParams};
use serde::Serialize;

/// Checked settings of everything that makes and compares grids: robot, sonar, sensing
/// strategy, grid, sensor model and learner (no protocol). The command-line tool uses this alone.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationSettings {
    robot: RobotSpec,
    sonar: SonarParams,
    strategy: SensingStrategy,
    geometry: GridGeometry,
    clamp_log_odds: f32,
    #[serde(skip_serializing_if = "crate::settings::raw::is_zero")]
    smooth_sigma_cells: f64,
    sensor_model: SensorModel,
    learner: LearnerSettings,
    #[serde(skip_serializing_if = "ChangeSettings::is_none")]
    change: ChangeSettings,
}

impl SimulationSettings {
    /// The robot.
    pub fn robot(&self) -> &RobotSpec {
        &self.robot
    }
    /// The sonar physics.
    pub fn sonar(&self) -> &SonarParams {
        &self.sonar
    }
    /// The sensing strategy.
    pub fn strategy(&self) -> &SensingStrategy {
        &self.strategy
    }
    /// The grid geometry.
    pub fn geometry(&self) -> GridGeometry {
        self.geometry
    }
    /// The clamp on a cell's log-odds.
    pub fn clamp_log_odds(&self) -> f32 {
        self.clamp_log_odds
    }
    /// σ of the blur of every grid's log-odds before matching, cells (0: none).
    pub fn smooth_sigma_cells(&self) -> f64 {
        self.smooth_sigma_cells
    }
    /// The grid of fused `evidence`: clamped, then smoothed by `grid.smooth_sigma_cells` (the
    /// one step from evidence to a grid, shared by [`build_grid`](Self::build_grid) and the
    /// simulation cache).
    pub fn grid_of(
        &self,
        evidence: &placelearn_grid::Evidence,
    ) -> Result<placelearn_grid::EvidenceGrid, placelearn_grid::GridError> {
        placelearn_grid::smooth_log_odds(
            evidence.to_grid(self.clamp_log_odds)?,
            self.smooth_sigma_cells,
        )
    }
    /// The sensor model.
    pub fn sensor_model(&self) -> &SensorModel {
        &self.sensor_model
    }
    /// The learner's settings as written.
    pub fn learner(&self) -> &LearnerSettings {
        &self.learner
    }
    /// Change in the world between days (none: every grid in the environment as written).
    pub fn change(&self) -> &ChangeSettings {
        &self.change
    }
    /// The cell match.
    pub fn metric(&self) -> Metric {
        Metric::with_log_base(
            self.learner.metric,
            self.learner.tau,
            self.learner.mb_log_base,
        )
    }
    /// The evidence grid of `readings` with these settings' grid and sensor model, centred on
    /// `centre` (the robot's first position): the one way every grid of the harness is built.
    pub fn build_grid(
        &self,
        centre: placelearn_grid::Point2,
        readings: &[placelearn_grid::SonarReading],
    ) -> Result<placelearn_grid::EvidenceGrid, placelearn_grid::GridError> {
        placelearn_grid::smooth_log_odds(
            placelearn_grid::build_grid(
                self.geometry,
                self.clamp_log_odds,
                &self.sensor_model,
                centre,
                readings,
            )?,
            self.smooth_sigma_cells,
        )
    }

    /// The rotations of the short-term grid registration searches (off: none).
    pub fn rotations(&self) -> RotationWindow {
        RotationWindow::new(
            self.learner.rotation_window_deg,
            self.learner.rotation_step_deg,
        )
    }

    /// Whether the condition has a heading to estimate: the compass errs or registration
    /// searches rotations. Otherwise every heading error is exactly 0 (see
    /// [`Experiment::records_heading`](crate::experiment::Experiment::records_heading)).
    pub fn has_heading(&self) -> bool {
        self.robot.compass_error_deg > 0.0 || !self.rotations().is_off()
    }

    /// The registration window.
    pub fn window(&self) -> RegistrationWindow {
        match self.learner.max_shift_cells {
            Some(s) => RegistrationWindow::new(s, s),
            None => RegistrationWindow::half_grid(&self.geometry),
        }
    }
}

/// A checked protocol: its places exist in the environment and its pool is large enough.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckedProtocol(ProtocolSettings);

impl std::ops::Deref for CheckedProtocol {
    type Target = ProtocolSettings;
    fn deref(&self) -> &ProtocolSettings {
        &self.0
    }
}

impl CheckedProtocol {
    /// Number of places of a dataset: the place count, or every listed place.
    pub fn places_per_dataset(&self) -> usize {
        self.place_count.unwrap_or(self.places.len())
    }

    /// Number of places one run discriminates: the subset size, or every place of the dataset.
    pub fn places_per_run(&self) -> usize {
        self.subset_size.unwrap_or(self.places_per_dataset())
    }
}

/// Every setting of one condition, checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckedSettings {
    simulation: SimulationSettings,
    protocol: CheckedProtocol,
    tour: TourSettings,
    unsupervised: UnsupervisedSettings,
    #[serde(skip_serializing_if = "BuildingVariation::is_default")]
    building: BuildingVariation,
}

impl CheckedSettings {
    /// The settings that make and compare grids.
    pub fn simulation(&self) -> &SimulationSettings {
        &self.simulation
    }
    /// The protocol.
    pub fn protocol(&self) -> &CheckedProtocol {
        &self.protocol
    }
    /// The tour (studies of `kind = "unsupervised"`).
    pub fn tour(&self) -> &TourSettings {
        &self.tour
    }
    /// Unsupervised place learning (studies of `kind = "unsupervised"`).
    pub fn unsupervised(&self) -> &UnsupervisedSettings {
        &self.unsupervised
    }
    /// What a generated building makes alike (`[building]`).
    pub fn building(&self) -> &BuildingVariation {
        &self.building
    }
}

impl std::ops::Deref for CheckedSettings {
    type Target = SimulationSettings;
    fn deref(&self) -> &SimulationSettings {
        &self.simulation
    }
}

impl Settings {
    /// Checks everything but the protocol: each value against its allowed range.
    pub fn check_simulation(&self) -> Result<SimulationSettings, SettingsError> {
        self.robot.validate().map_err(|e| e.in_table("robot"))?;
        self.sonar.validate().map_err(|e| e.in_table("sonar"))?;
        self.strategy
            .validate()
            .map_err(|e| e.in_table("strategy"))?;
        let geometry = self.grid.geometry();
        geometry.validate().map_err(|e| e.in_table("grid"))?;
        let clamp = self.grid.clamp_log_odds;
        if !(clamp.is_finite() && clamp > 0.0 && clamp <= MAX_CLAMP_LOG_ODDS) {
            return Err(SettingsError::invalid(
                "grid.clamp_log_odds",
                clamp,
                format!("0 < clamp_log_odds ≤ {MAX_CLAMP_LOG_ODDS}"),
            ));
        }
        placelearn_grid::check_smooth_sigma(self.grid.smooth_sigma_cells)
            .map_err(|e| e.in_table("grid"))?;
        self.sensor_model
            .validate()
            .map_err(|e| e.in_table("sensor_model"))?;
        if let Some(s) = self.learner.max_shift_cells {
            check_shift_cells("learner.max_shift_cells", s)?;
        }
        self.change.check()?;
        let simulation = SimulationSettings {
            robot: self.robot,
            sonar: self.sonar,
            strategy: self.strategy,
            geometry,
            clamp_log_odds: clamp,
            smooth_sigma_cells: self.grid.smooth_sigma_cells,
            sensor_model: self.sensor_model,
            learner: self.learner,
            change: self.change,
        };
        simulation
            .metric()
            .validate()
            .map_err(|e| e.in_table("learner"))?;
        simulation
            .rotations()
            .validate()
            .map_err(|e| e.in_table("learner"))?;
        let learner = &self.learner;
        if !(1..=MAX_PRIOR_PLACES).contains(&learner.prior_places) {
            return Err(SettingsError::invalid(
                "learner.prior_places",
                learner.prior_places,
                format!("1 to {MAX_PRIOR_PLACES}"),
            ));
        }
        if !learner.two_level.is_off() && simulation.has_heading() {
            return Err(SettingsError::invalid(
                "learner.two_level",
                learner.two_level.name(),
                "\"off\" under compass error or a rotation search (robot.compass_error_deg > 0 or learner.rotation_window_deg > 0): generalised grids are translation-only",
            ));
        }
        Ok(simulation)
    }

    /// [`check`](Self::check) against the places of `env`.
    pub fn check_in(
        &self,
        env: &placelearn_sim::Environment,
    ) -> Result<CheckedSettings, SettingsError> {
        let names: Vec<&str> = env.places().iter().map(|p| p.name.as_str()).collect();
        self.check(&names)
    }

    /// Checks every value and the consistency of the protocol against the environment's place
    /// names `known_places`.
    pub fn check(&self, known_places: &[&str]) -> Result<CheckedSettings, SettingsError> {
        let simulation = self.check_simulation()?;
        let mut p = self.protocol.clone();
        if p.places.is_empty() && p.place_count.is_some() {
            // A count of places drawn from every place of the environment.
            p.places = known_places.iter().map(|s| s.to_string()).collect();
        }
        if p.places.is_empty() {
            return Err(SettingsError::NoPlaces);
        }
        for (index, name) in p.places.iter().enumerate() {
            if !known_places.contains(&name.as_str()) {
                return Err(SettingsError::UnknownPlace {
                    index,
                    name: name.clone(),
                    known: known_places.join(", "),
                });
            }
            if p.places[..index].contains(name) {
                return Err(SettingsError::DuplicatePlace {
                    index,
                    name: name.clone(),
                });
            }
        }
        let range = |key: &str, value: usize, lo: usize, hi: usize| {
            if (lo..=hi).contains(&value) {
                Ok(())
            } else {
                Err(SettingsError::invalid(
                    format!("protocol.{key}"),
                    value,
                    format!("{lo} to {hi}"),
                ))
            }
        };
        range("datasets", p.datasets, 1, 10_000)?;
        if let Some(k) = p.place_count {
            range("place_count", k, 1, p.places.len())?;
        }
        range("grids_per_place", p.grids_per_place, 1, 10_000)?;
        range("runs", p.runs, 1, 1_000_000)?;
        range("n_train", p.n_train, 1, 1_000_000)?;
        range("n_test", p.n_test, 1, 1_000_000)?;
        if !(p.place_scale.is_finite() && p.place_scale > 0.0 && p.place_scale <= 1.0) {
            return Err(SettingsError::invalid(
                "protocol.place_scale",
                p.place_scale,
                "0 < place_scale ≤ 1",
            ));
        }
        if let Some(r) = p.place_radius_m {
            if !(r.is_finite() && r > 0.0 && r <= 50.0) {
                return Err(SettingsError::invalid(
                    "protocol.place_radius_m",
                    r,
                    "0 < place_radius_m ≤ 50",
                ));
            }
            if p.place_scale != 1.0 {
                return Err(SettingsError::invalid(
                    "protocol.place_radius_m",
                    r,
                    "unset when protocol.place_scale is not 1 (one way of shrinking places at a time)",
                ));
            }
        }
        if let Some(n) = p.competing_cases {
            range("competing_cases", n, 1, 1_000_000)?;
            if !self.learner.two_level.is_off() {
                return Err(SettingsError::invalid(
                    "protocol.competing_cases",
                    n,
                    "unset with learner.two_level (the cap is a rule of the plain library's recognition)",
                ));
            }
        }
        let per_dataset = p.place_count.unwrap_or(p.places.len());
        let places_in_pool = match p.subset_size {
            Some(k) => {
                range("subset_size", k, 1, per_dataset)?;
                k
            }
            None => per_dataset,
        };
        if let Some(t) = p.train_per_place {
            range("train_per_place", t, 1, 100_000)?;
            p.n_train = t * places_in_pool;
        }
        let pool = places_in_pool * p.grids_per_place;
        if p.n_train + p.n_test > pool {
            return Err(SettingsError::PoolTooSmall {
                needed: p.n_train + p.n_test,
                pool,
                places: places_in_pool,
                grids_per_place: p.grids_per_place,
            });
        }
        let cells = simulation.geometry.cells() as u128;
        let grids = (per_dataset * p.grids_per_place) as u128;
        let bytes = grids * cells * 4 + grids * grids * 32;
        if bytes > MAX_DATASET_MIB << 20 {
            return Err(SettingsError::TooLarge {
                mib: bytes >> 20,
                grids,
                cells,
                limit_mib: MAX_DATASET_MIB,
            });
        }
        self.tour.check()?;
        self.unsupervised.check()?;
        Ok(CheckedSettings {
            simulation,
            protocol: CheckedProtocol(p),
            tour: self.tour,
            unsupervised: self.unsupervised,
            building: self.building,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn library_errors_get_their_table_prefix() {
        let mut s = Settings::default();
        s.sonar.error = 2.0;
        let e = s.check_simulation().unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid sonar.error = 2: allowed range is 0 ≤ error < 1"
        );
        let mut s = Settings::default();
        s.learner.tau = 1.5;
        assert!(
            s.check_simulation()
                .unwrap_err()
                .to_string()
                .starts_with("invalid learner.tau = 1.5")
        );
    }

    #[test]
    fn a_bad_smoothing_sigma_names_its_key_and_range() {
        let mut s = Settings::default();
        s.grid.smooth_sigma_cells = -1.0;
        assert_eq!(
            s.check_simulation().unwrap_err().to_string(),
            "invalid grid.smooth_sigma_cells = -1: allowed range is 0 ≤ smooth_sigma_cells ≤ 16 \
             (0: no smoothing)"
        );
        s.grid.smooth_sigma_cells = 1.5;
        assert_eq!(s.check_simulation().unwrap().smooth_sigma_cells(), 1.5);
    }

    #[test]
    fn without_smoothing_the_canonical_text_has_no_smoothing_key() {
        let plain = toml::to_string(&Settings::default().check_simulation().unwrap()).unwrap();
        assert!(!plain.contains("smooth"));
        let mut s = Settings::default();
        s.grid.smooth_sigma_cells = 0.5;
        let smoothed = toml::to_string(&s.check_simulation().unwrap()).unwrap();
        assert!(smoothed.contains("smooth_sigma_cells = 0.5"));
    }

    #[test]
    fn two_level_settings_are_checked_and_left_out_when_off() {
        let plain = toml::to_string(&Settings::default().check_simulation().unwrap()).unwrap();
        assert!(!plain.contains("two_level") && !plain.contains("prior_places"));
        let mut s = Settings::default();
        s.learner.two_level = placelearn_learner::TwoLevelMode::Prior;
        s.learner.prior_places = 3;
        let text = toml::to_string(&s.check_simulation().unwrap()).unwrap();
        assert!(text.contains("two_level = \"prior\"") && text.contains("prior_places = 3"));
        s.learner.prior_places = 0;
        assert_eq!(
            s.check_simulation().unwrap_err().to_string(),
            "invalid learner.prior_places = 0: allowed range is 1 to 10000"
        );
        s.learner.prior_places = 2;
        s.learner.rotation_window_deg = 10.0;
        assert!(s.check_simulation().unwrap_err().to_string().starts_with(
            "invalid learner.two_level = prior: allowed range is \"off\" under compass"
        ));
    }

    #[test]
    fn a_cap_on_competing_cases_is_checked_and_left_out_when_unset() {
        let s = Settings::default();
        let places: Vec<&str> = s.protocol.places.iter().map(String::as_str).collect();
        let plain = toml::to_string(s.check(&places).unwrap().protocol()).unwrap();
        assert!(!plain.contains("competing_cases"));
        let mut capped = s.clone();
        capped.protocol.competing_cases = Some(0);
        assert_eq!(
            capped.check(&places).unwrap_err().to_string(),
            "invalid protocol.competing_cases = 0: allowed range is 1 to 1000000"
        );
        capped.protocol.competing_cases = Some(8);
        assert_eq!(
            capped.check(&places).unwrap().protocol().competing_cases,
            Some(8)
        );
        capped.learner.two_level = placelearn_learner::TwoLevelMode::Prior;
        assert!(capped.check(&places).unwrap_err().to_string().starts_with(
            "invalid protocol.competing_cases = 8: allowed range is unset with learner.two_level"
        ));
    }

    #[test]
    fn the_protocol_is_checked_against_the_places() {
        let s = Settings::default();
        let places: Vec<&str> = s.protocol.places.iter().map(String::as_str).collect();
        let checked = s.check(&places).unwrap();
        assert_eq!(checked.protocol().places_per_run(), 6);
        assert!(matches!(
            s.check(&places[..5]).unwrap_err(),
            SettingsError::UnknownPlace { index: 5, .. }
        ));
        let mut small = s.clone();
        small.protocol.grids_per_place = 2;
        assert!(matches!(
            small.check(&places).unwrap_err(),
            SettingsError::PoolTooSmall { pool: 12, .. }
        ));
    }
}
