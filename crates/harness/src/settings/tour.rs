//! The settings of a tour (`[settings.tour]`) and of unsupervised place learning
//! (`[settings.unsupervised]`), with their checks (docs/DECISIONS.md, "Unsupervised place
//! learning").

use crate::settings::error::SettingsError;
use crate::settings::limits::check_shift_cells;
use serde::{Deserialize, Serialize};

/// Largest number of stops of a tour.
pub const MAX_TOUR_STOPS: usize = 100_000;

/// A tour: how many stops, and the drift of the odometry between stops.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TourSettings {
    /// Number of stops (each one grid).
    pub stops: usize,
    /// Standard deviation of the odometry's translation error per axis, as a fraction of the
    /// path length driven since the previous stop.
    pub drift_translation: f64,
    /// Standard deviation of the heading error of each leg's odometry, degrees: the measured
    /// displacement is the true one turned by this error.
    pub drift_heading_deg: f64,
    /// Side of the raster cells on which path lengths are found, metres.
    pub raster_cell_m: f64,
}

impl Default for TourSettings {
    fn default() -> Self {
        Self {
            stops: 24,
            drift_translation: 0.05,
            drift_heading_deg: 2.0,
            raster_cell_m: 0.1,
        }
    }
}

impl TourSettings {
    /// Checks every value against its allowed range.
    pub fn check(&self) -> Result<(), SettingsError> {
        if !(1..=MAX_TOUR_STOPS).contains(&self.stops) {
            return Err(SettingsError::invalid(
                "tour.stops",
                self.stops,
                format!("1 to {MAX_TOUR_STOPS}"),
            ));
        }
        let t = self.drift_translation;
        if !(t.is_finite() && (0.0..=1.0).contains(&t)) {
            return Err(SettingsError::invalid(
                "tour.drift_translation",
                t,
                "0 ≤ drift_translation ≤ 1",
            ));
        }
        let h = self.drift_heading_deg;
        if !(h.is_finite() && (0.0..=90.0).contains(&h)) {
            return Err(SettingsError::invalid(
                "tour.drift_heading_deg",
                h,
                "0 ≤ drift_heading_deg ≤ 90",
            ));
        }
        let c = self.raster_cell_m;
        if !(c.is_finite() && (0.01..=1.0).contains(&c)) {
            return Err(SettingsError::invalid(
                "tour.raster_cell_m",
                c,
                "0.01 ≤ raster_cell_m ≤ 1",
            ));
        }
        Ok(())
    }
}

/// Unsupervised place learning: when a stop makes a new place, and how expectations narrow the
/// registration window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UnsupervisedSettings {
    /// A stop whose best match has a normalised score below this makes a new place.
    pub threshold: f64,
    /// Half-width, cells, of the registration window around the expected translation when an
    /// expected successor place is checked first.
    pub expectation_window_cells: usize,
}

impl Default for UnsupervisedSettings {
    fn default() -> Self {
        Self {
            threshold: 0.5,
            expectation_window_cells: 6,
        }
    }
}

impl UnsupervisedSettings {
    /// Checks every value against its allowed range.
    pub fn check(&self) -> Result<(), SettingsError> {
        let t = self.threshold;
        if !(t.is_finite() && (-2.0..=2.0).contains(&t)) {
            return Err(SettingsError::invalid(
                "unsupervised.threshold",
                t,
                "−2 ≤ threshold ≤ 2 (normalised scores lie in [−1, 1])",
            ));
        }
        check_shift_cells(
            "unsupervised.expectation_window_cells",
            self.expectation_window_cells,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_values_name_their_key_and_range() {
        assert!(TourSettings::default().check().is_ok());
        assert!(UnsupervisedSettings::default().check().is_ok());
        let e = TourSettings {
            stops: 0,
            ..Default::default()
        }
        .check()
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid tour.stops = 0: allowed range is 1 to 100000"
        );
        let e = TourSettings {
            drift_translation: f64::NAN,
            ..Default::default()
        }
        .check()
        .unwrap_err();
        assert!(e.to_string().contains("tour.drift_translation"), "{e}");
        let e = TourSettings {
            drift_heading_deg: 91.0,
            ..Default::default()
        }
        .check()
        .unwrap_err();
        assert!(e.to_string().contains("tour.drift_heading_deg"), "{e}");
        let e = UnsupervisedSettings {
            threshold: 3.0,
            ..Default::default()
        }
        .check()
        .unwrap_err();
        assert!(e.to_string().contains("unsupervised.threshold = 3"), "{e}");
    }
}
