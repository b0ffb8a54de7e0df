//! The paper's sensing strategies: how many ring scans, from how many positions, make one grid.

use crate::error::{GridError, invalid};
use crate::evidence_grid::EvidenceGrid;
use crate::geometry::Point2;
use crate::grid_geometry::GridGeometry;
use crate::reading::SonarReading;
use crate::sensor_model::SensorModel;
use serde::{Deserialize, Serialize};

/// How the readings of one evidence grid are gathered (paper §5).
///
/// One-position: `scans_per_position` (45) scans of the whole ring from one position, the turret
/// turned `turret_step_deg` (1°) between scans, 45 × 16 = 720 readings. Two-position: the same
/// again at a second random position within `nearby_radius_m` of the first, in the same place;
/// all readings are fused into one grid centred on the first position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensingStrategy {
    /// Number of positions the robot scans from (1 or 2).
    pub positions: usize,
    /// Ring scans taken at each position.
    pub scans_per_position: usize,
    /// Turret rotation between successive scans, degrees.
    pub turret_step_deg: f64,
    /// Largest distance of the second position from the first, metres (two-position only).
    pub nearby_radius_m: f64,
}

impl Default for SensingStrategy {
    fn default() -> Self {
        Self::one_position()
    }
}

impl SensingStrategy {
    /// The paper's one-position strategy: 45 scans 1° apart.
    pub const fn one_position() -> Self {
        Self {
            positions: 1,
            scans_per_position: 45,
            turret_step_deg: 1.0,
            nearby_radius_m: 1.0,
        }
    }

    /// The paper's two-position strategy: 45 scans 1° apart at each of two positions at most
    /// 1 m apart ("nearby" is not quantified in the paper; 1 m is this project's choice).
    pub const fn two_position() -> Self {
        Self {
            positions: 2,
            ..Self::one_position()
        }
    }

    /// A short name: `one-position`, `two-position`, or `N-position`.
    pub fn name(&self) -> String {
        match self.positions {
            1 => "one-position".into(),
            2 => "two-position".into(),
            n => format!("{n}-position"),
        }
    }

    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), GridError> {
        if !(1..=16).contains(&self.positions) {
            return Err(invalid("positions", self.positions, "1 to 16"));
        }
        if !(1..=3600).contains(&self.scans_per_position) {
            return Err(invalid(
                "scans_per_position",
                self.scans_per_position,
                "1 to 3600",
            ));
        }
        if !(self.turret_step_deg.is_finite() && self.turret_step_deg.abs() <= 360.0) {
            return Err(invalid(
                "turret_step_deg",
                self.turret_step_deg,
                "-360 to 360 degrees",
            ));
        }
        if !(self.nearby_radius_m.is_finite() && self.nearby_radius_m > 0.0) {
            return Err(invalid(
                "nearby_radius_m",
                self.nearby_radius_m,
                "a finite number > 0 (metres)",
            ));
        }
        Ok(())
    }

    /// Turret headings of the scans at one position, starting from `base_heading_rad`.
    pub fn turret_headings(&self, base_heading_rad: f64) -> Vec<f64> {
        let step = self.turret_step_deg.to_radians();
        (0..self.scans_per_position)
            .map(|i| base_heading_rad + i as f64 * step)
            .collect()
    }
}

/// Builds one evidence grid centred on `first_position` from a batch of readings (see
/// [`SensorModel::fuse`]: the order of the readings does not matter).
pub fn build_grid(
    geometry: GridGeometry,
    clamp_log_odds: f32,
    model: &SensorModel,
    first_position: Point2,
    readings: &[SonarReading],
) -> Result<EvidenceGrid, GridError> {
    model.validate()?;
    let mut evidence = crate::evidence::Evidence::new(geometry, first_position)?;
    evidence.add(model, readings)?;
    evidence.to_grid(clamp_log_odds)
}
