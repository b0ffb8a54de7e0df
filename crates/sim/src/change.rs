//! How much the world changes between days (docs/DECISIONS.md §13): the amounts by which each
//! moveable object is displaced, turned, taken away, and how often a new object appears in a
//! place. One day's draw of them is an [`Environment::rearranged`](crate::Environment::rearranged).

use crate::error::{SimError, invalid};
use serde::{Deserialize, Serialize};

/// Largest displacement of a moveable object, metres.
pub const MAX_DISPLACEMENT_M: f64 = 20.0;
/// Largest rotation of a moveable object either way, degrees.
pub const MAX_CHANGE_ROTATION_DEG: f64 = 180.0;
/// Placements drawn for a moved or added object before it is left where it was (moved) or not
/// added at all.
pub const MAX_PLACEMENT_ATTEMPTS: usize = 50;

/// The amounts of one day's change to every moveable object. All zero (the default) is no
/// change: every day is the environment as written.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ChangeParams {
    /// Largest displacement of a moveable object, metres: its centroid moves to a point uniform
    /// in the disc of this radius (0 to [`MAX_DISPLACEMENT_M`]).
    pub displacement_m: f64,
    /// Largest rotation of a moveable object about its centroid, degrees: uniform in
    /// `±rotation_deg` (0 to [`MAX_CHANGE_ROTATION_DEG`]).
    pub rotation_deg: f64,
    /// Probability that a moveable object is taken away for the day (0 to 1).
    pub removal: f64,
    /// Probability that a place gets one new box for the day (0 to 1): sides uniform in
    /// 0.3–0.8 m, turned uniformly, centred uniformly in the place.
    pub addition: f64,
}

impl ChangeParams {
    /// True when nothing changes: every amount is 0.
    pub fn is_none(&self) -> bool {
        self.displacement_m == 0.0
            && self.rotation_deg == 0.0
            && self.removal == 0.0
            && self.addition == 0.0
    }

    /// True when objects move or turn (rather than only disappear or appear).
    pub fn moves(&self) -> bool {
        self.displacement_m > 0.0 || self.rotation_deg > 0.0
    }

    /// Checks every amount against its range; the error names the field and the range.
    pub fn validate(&self) -> Result<(), SimError> {
        if !(0.0..=MAX_DISPLACEMENT_M).contains(&self.displacement_m) {
            return Err(invalid(
                "displacement_m",
                self.displacement_m,
                "0 ≤ displacement_m ≤ 20 (metres)",
            ));
        }
        if !(0.0..=MAX_CHANGE_ROTATION_DEG).contains(&self.rotation_deg) {
            return Err(invalid(
                "rotation_deg",
                self.rotation_deg,
                "0 ≤ rotation_deg ≤ 180 (degrees)",
            ));
        }
        if !(0.0..=1.0).contains(&self.removal) {
            return Err(invalid(
                "removal",
                self.removal,
                "0 ≤ removal ≤ 1 (a probability)",
            ));
        }
        if !(0.0..=1.0).contains(&self.addition) {
            return Err(invalid(
                "addition",
                self.addition,
                "0 ≤ addition ≤ 1 (a probability)",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_amount_is_checked_and_named() {
        assert!(ChangeParams::default().validate().is_ok());
        assert!(ChangeParams::default().is_none());
        let cases = [
            (
                ChangeParams {
                    displacement_m: -0.5,
                    ..Default::default()
                },
                "invalid displacement_m = -0.5: allowed range is 0 ≤ displacement_m ≤ 20 (metres)",
            ),
            (
                ChangeParams {
                    rotation_deg: 200.0,
                    ..Default::default()
                },
                "invalid rotation_deg = 200: allowed range is 0 ≤ rotation_deg ≤ 180 (degrees)",
            ),
            (
                ChangeParams {
                    removal: 1.5,
                    ..Default::default()
                },
                "invalid removal = 1.5: allowed range is 0 ≤ removal ≤ 1 (a probability)",
            ),
            (
                ChangeParams {
                    addition: -0.1,
                    ..Default::default()
                },
                "invalid addition = -0.1: allowed range is 0 ≤ addition ≤ 1 (a probability)",
            ),
            (
                ChangeParams {
                    removal: f64::NAN,
                    ..Default::default()
                },
                "invalid removal = NaN: allowed range is 0 ≤ removal ≤ 1 (a probability)",
            ),
        ];
        for (params, message) in cases {
            assert_eq!(params.validate().unwrap_err().to_string(), message);
            assert!(!params.is_none());
        }
        let moving = ChangeParams {
            rotation_deg: 10.0,
            ..Default::default()
        };
        assert!(moving.moves() && !moving.is_none());
    }
}
