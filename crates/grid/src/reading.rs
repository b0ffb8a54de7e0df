//! One sonar reading as plain data, the boundary between the simulator (or a real robot) and
//! the evidence grid, and the check that rejects readings no update can interpret.

use crate::error::GridError;
use crate::geometry::Point2;
use serde::{Deserialize, Serialize};

/// One range reading of one sonar transducer.
///
/// This type knows nothing of how it was produced: the simulator makes it by ray casting, a real
/// robot by its firmware, and both feed the same evidence-grid update.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SonarReading {
    /// Position of the transducer in the world, metres.
    pub origin: Point2,
    /// Direction of the beam axis, radians counter-clockwise from world +x.
    pub bearing_rad: f64,
    /// Measured range, metres. Equal to `max_range_m` when no echo returned.
    pub range_m: f64,
    /// Half of the beam's opening angle, radians.
    pub halfcone_rad: f64,
    /// The sensor's maximum range, metres: a reading at (or beyond) it means "no echo".
    pub max_range_m: f64,
}

impl SonarReading {
    /// True when an echo returned, i.e. the range is below the maximum range.
    pub fn is_echo(&self) -> bool {
        self.range_m < self.max_range_m
    }
}

/// Rejects readings that cannot be interpreted.
pub fn check_reading(r: &SonarReading) -> Result<(), GridError> {
    if !(r.origin.x.is_finite() && r.origin.y.is_finite()) {
        return Err(GridError::InvalidReading(format!(
            "non-finite origin {:?}",
            r.origin
        )));
    }
    if !r.bearing_rad.is_finite() {
        return Err(GridError::InvalidReading(format!(
            "non-finite bearing {}",
            r.bearing_rad
        )));
    }
    if !(r.range_m.is_finite() && r.range_m >= 0.0) {
        return Err(GridError::InvalidReading(format!(
            "range {} m: must be a finite number ≥ 0",
            r.range_m
        )));
    }
    if !(r.max_range_m.is_finite() && r.max_range_m > 0.0) {
        return Err(GridError::InvalidReading(format!(
            "max range {} m: must be a finite number > 0",
            r.max_range_m
        )));
    }
    if !(r.halfcone_rad > 0.0 && r.halfcone_rad < std::f64::consts::FRAC_PI_2) {
        return Err(GridError::InvalidReading(format!(
            "half-cone {}°: allowed range is 0° < halfcone < 90°",
            r.halfcone_rad.to_degrees()
        )));
    }
    Ok(())
}
