//! The robot's body and sonar ring layout (a Nomad 200 by default).

use crate::compass::Compass;
use crate::error::{SimError, invalid};
use crate::error_model::ErrorModel;
use placelearn_grid::{Point2, Pose};
use serde::{Deserialize, Serialize};

/// Body radius and sonar ring of the robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotSpec {
    /// Radius of the robot's body, metres.
    pub radius_m: f64,
    /// Number of sonars on the ring, evenly spaced; sensor 0 faces the turret heading, the rest
    /// follow counter-clockwise.
    pub sonar_count: usize,
    /// Distance of each transducer from the robot's centre, metres.
    pub ring_radius_m: f64,
    /// Magnitude of the compass's heading error, degrees, drawn once per grid (see
    /// [`Compass`]): the half-width of a uniform error or the standard deviation of a Gaussian
    /// one, in `[0, 180]`. 0 (the default) is the paper's perfect compass.
    pub compass_error_deg: f64,
    /// Distribution of the compass error: `"uniform"` (the default, `U(−e, +e)`) or
    /// `"gaussian"` (`N(0, e²)`).
    pub compass_error_model: ErrorModel,
}

impl Default for RobotSpec {
    /// The Nomad 200: radius 0.229 m, 16 sonars 22.5° apart on a ring of radius 0.225 m.
    fn default() -> Self {
        Self::nomad_200()
    }
}

impl RobotSpec {
    /// The Nomad 200 of the paper.
    pub const fn nomad_200() -> Self {
        Self {
            radius_m: 0.229,
            sonar_count: 16,
            ring_radius_m: 0.225,
            compass_error_deg: 0.0,
            compass_error_model: ErrorModel::Uniform,
        }
    }

    /// The robot's compass.
    pub const fn compass(&self) -> Compass {
        Compass {
            error_deg: self.compass_error_deg,
            error_model: self.compass_error_model,
        }
    }

    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), SimError> {
        if !(self.radius_m.is_finite() && self.radius_m > 0.0 && self.radius_m <= 5.0) {
            return Err(invalid(
                "radius_m",
                self.radius_m,
                "0 < radius_m ≤ 5 (metres)",
            ));
        }
        if !(1..=360).contains(&self.sonar_count) {
            return Err(invalid("sonar_count", self.sonar_count, "1 to 360"));
        }
        if !(self.ring_radius_m.is_finite()
            && self.ring_radius_m >= 0.0
            && self.ring_radius_m <= self.radius_m)
        {
            return Err(invalid(
                "ring_radius_m",
                self.ring_radius_m,
                "0 ≤ ring_radius_m ≤ radius_m (metres)",
            ));
        }
        // The range is the compass's (one rule); the key is this table's.
        if self.compass().validate().is_err() {
            return Err(invalid(
                "compass_error_deg",
                self.compass_error_deg,
                "0 ≤ compass_error_deg ≤ 180 (degrees)",
            ));
        }
        Ok(())
    }

    /// Position and beam bearing of sonar `index` for the robot at `pose`.
    pub fn sonar_mount(&self, pose: Pose, index: usize) -> (Point2, f64) {
        let bearing =
            pose.heading_rad + index as f64 * std::f64::consts::TAU / self.sonar_count as f64;
        let origin = Point2::new(
            pose.position.x + self.ring_radius_m * bearing.cos(),
            pose.position.y + self.ring_radius_m * bearing.sin(),
        );
        (origin, bearing)
    }
}
