//! Plain planar geometry shared by every crate: points and robot poses in metres and radians.

use serde::{Deserialize, Serialize};

/// A point in the world plane, in metres.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Point2 {
    /// East coordinate, metres.
    pub x: f64,
    /// North coordinate, metres.
    pub y: f64,
}

impl Point2 {
    /// A point from its coordinates in metres.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// Euclidean distance to `other`, metres.
    pub fn distance(self, other: Point2) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }

    /// This point rotated about `pivot` by `angle_rad`, counter-clockwise.
    pub fn rotated_about(self, pivot: Point2, angle_rad: f64) -> Point2 {
        let (sin, cos) = angle_rad.sin_cos();
        let (dx, dy) = (self.x - pivot.x, self.y - pivot.y);
        Point2::new(pivot.x + cos * dx - sin * dy, pivot.y + sin * dx + cos * dy)
    }
}

/// A robot pose: position in metres and heading in radians, counter-clockwise from the world +x
/// axis (the robot's compass gives the heading exactly).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position of the robot's centre.
    pub position: Point2,
    /// Heading of the sonar turret, radians counter-clockwise from +x.
    pub heading_rad: f64,
}

impl Pose {
    /// A pose from coordinates in metres and a heading in radians.
    pub const fn new(x: f64, y: f64, heading_rad: f64) -> Self {
        Self {
            position: Point2::new(x, y),
            heading_rad,
        }
    }
}
