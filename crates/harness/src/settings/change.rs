//! The `[settings.change]` table: how much the environment's moveable objects change between
//! days, and which day each encounter of a place is on (docs/DECISIONS.md §13).
//!
//! Grid `i` of every place is taken on day `i` (`days` absent: every encounter of a place on a
//! day of its own, so a test grid never shares its day with a training grid of its place) or on
//! day `i mod days`. The world of a day is the environment with every moveable object displaced
//! uniformly in a disc of `displacement_m`, turned uniformly in `±rotation_deg`, taken away with
//! probability `removal`, and each place given a new box with probability `addition`
//! ([`placelearn_sim::Environment::rearranged`]), drawn from the dataset's change stream. All
//! amounts 0 (the default) is no change: every grid is simulated in the environment as written,
//! bit for bit as without the table, and the table is left out of the canonical settings text.

use crate::settings::error::{InTable, SettingsError};
use crate::settings::limits::MAX_CHANGE_DAYS;
use placelearn_sim::ChangeParams;
use serde::{Deserialize, Serialize};

/// Change in the world between the days the grids are taken on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ChangeSettings {
    /// Largest displacement of a moveable object's centroid, metres (uniform in the disc;
    /// 0 to 20).
    pub displacement_m: f64,
    /// Largest rotation of a moveable object about its centroid either way, degrees (0 to 180).
    pub rotation_deg: f64,
    /// Probability that a moveable object is taken away for a day (0 to 1).
    pub removal: f64,
    /// Probability that a place gets one new box for a day (0 to 1).
    pub addition: f64,
    /// Number of days the encounters are spread over: grid `i` of a place is on day
    /// `i mod days` (1 to 10 000); absent, grid `i` is on day `i`, a day of its own.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub days: Option<usize>,
}

impl ChangeSettings {
    /// The amounts of a day's change, as the simulator takes them.
    pub fn amounts(&self) -> ChangeParams {
        ChangeParams {
            displacement_m: self.displacement_m,
            rotation_deg: self.rotation_deg,
            removal: self.removal,
            addition: self.addition,
        }
    }

    /// True when nothing changes (every amount 0): every day is the environment as written.
    pub fn is_none(&self) -> bool {
        self.amounts().is_none()
    }

    /// The day grid `index` of a place is taken on.
    pub fn day_of(&self, index: usize) -> usize {
        match self.days {
            Some(days) => index % days,
            None => index,
        }
    }

    /// Checks every value; errors name the key (`change.removal`) and its allowed range.
    pub fn check(&self) -> Result<(), SettingsError> {
        self.amounts()
            .validate()
            .map_err(|e| e.in_table("change"))?;
        if let Some(days) = self.days
            && !(1..=MAX_CHANGE_DAYS).contains(&days)
        {
            return Err(SettingsError::invalid(
                "change.days",
                days,
                format!("1 to {MAX_CHANGE_DAYS}"),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_values_name_their_key_and_range() {
        let bad = [
            (
                ChangeSettings {
                    displacement_m: -1.0,
                    ..Default::default()
                },
                "invalid change.displacement_m = -1: allowed range is 0 ≤ displacement_m ≤ 20 (metres)",
            ),
            (
                ChangeSettings {
                    removal: 1.25,
                    ..Default::default()
                },
                "invalid change.removal = 1.25: allowed range is 0 ≤ removal ≤ 1 (a probability)",
            ),
            (
                ChangeSettings {
                    addition: -0.5,
                    ..Default::default()
                },
                "invalid change.addition = -0.5: allowed range is 0 ≤ addition ≤ 1 (a probability)",
            ),
            (
                ChangeSettings {
                    rotation_deg: 181.0,
                    ..Default::default()
                },
                "invalid change.rotation_deg = 181: allowed range is 0 ≤ rotation_deg ≤ 180 (degrees)",
            ),
            (
                ChangeSettings {
                    days: Some(0),
                    ..Default::default()
                },
                "invalid change.days = 0: allowed range is 1 to 10000",
            ),
        ];
        for (settings, message) in bad {
            assert_eq!(settings.check().unwrap_err().to_string(), message);
        }
        assert!(ChangeSettings::default().check().is_ok());
    }

    #[test]
    fn encounters_are_on_their_own_day_unless_days_are_given() {
        let own = ChangeSettings::default();
        assert_eq!(
            (0..4).map(|i| own.day_of(i)).collect::<Vec<_>>(),
            [0, 1, 2, 3]
        );
        let two = ChangeSettings {
            days: Some(2),
            ..Default::default()
        };
        assert_eq!(
            (0..4).map(|i| two.day_of(i)).collect::<Vec<_>>(),
            [0, 1, 0, 1]
        );
    }
}
