//! One sonar reading as plain data, the boundary between the simulator (or a real robot) and
//! the evidence grid.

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
