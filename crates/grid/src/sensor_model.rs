//! The sonar sensor model (Moravec & Elfes lineage): its parameters, their allowed ranges, and
//! what range a reading's beam covers. The rule it applies to one cell is in `beam.rs`, the
//! cells one beam covers in `beam_footprint.rs`, and the Bayesian log-odds update of a grid
//! ([`SensorModel::update`], [`SensorModel::fuse`]) in `evidence.rs`.

use crate::error::{GridError, invalid};
use crate::reading::SonarReading;
use serde::{Deserialize, Serialize};

/// What a reading without echo (range = maximum range) does to the grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case", tag = "policy", deny_unknown_fields)]
pub enum NoEchoPolicy {
    /// Ignore the reading: a missing echo may be a specular reflection off a near wall, so it
    /// says nothing reliable about free space (the default).
    #[default]
    Ignore,
    /// Treat the beam as free out to `range_m` (no occupied arc).
    ClearTo {
        /// How far the beam is taken to be free, metres.
        range_m: f64,
    },
}

/// Parameters of the sonar sensor model.
///
/// For a reading of range R, half beam width ω/2, angle θ off the beam axis and distance δ from
/// the transducer: `A(θ) = 1 − (θ/(ω/2))²`; in the empty region `δ < R − ε`,
/// `p = 0.5 − k_e·A(θ)·E(δ)` with `E(δ) = 1 − ((δ − R_min)/(R − ε − R_min))²` (1 for δ < R_min);
/// on the occupied arc `|δ − R| ≤ ε`, `p = 0.5 + k_o·A(θ)·(1 − ((δ − R)/ε)²)`. Each cell's
/// log-odds then grows by `logit(p)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorModel {
    /// Strength `k_e` of the evidence for empty space, in (0, 0.5).
    pub k_empty: f64,
    /// Strength `k_o` of the evidence for an obstacle on the arc, in (0, 0.5).
    pub k_occupied: f64,
    /// Half-thickness `ε` of the occupied arc, metres (> 0).
    pub range_uncertainty_m: f64,
    /// The sonar's minimum range `R_min`, metres (≥ 0).
    pub min_range_m: f64,
    /// Handling of readings without echo.
    pub no_echo: NoEchoPolicy,
}

impl Default for SensorModel {
    /// k_e 0.3, k_o 0.4, ε 0.2 m (between one and two 0.15 m cells), R_min 0.15 m, no-echo
    /// readings ignored.
    fn default() -> Self {
        Self {
            k_empty: 0.3,
            k_occupied: 0.4,
            range_uncertainty_m: 0.2,
            min_range_m: 0.15,
            no_echo: NoEchoPolicy::Ignore,
        }
    }
}

impl SensorModel {
    /// Checks every parameter against its allowed range.
    pub fn validate(&self) -> Result<(), GridError> {
        let open_half = |v: f64| v.is_finite() && v > 0.0 && v < 0.5;
        if !open_half(self.k_empty) {
            return Err(invalid("k_empty", self.k_empty, "0 < k_empty < 0.5"));
        }
        if !open_half(self.k_occupied) {
            return Err(invalid(
                "k_occupied",
                self.k_occupied,
                "0 < k_occupied < 0.5",
            ));
        }
        if !(self.range_uncertainty_m.is_finite() && self.range_uncertainty_m > 0.0) {
            return Err(invalid(
                "range_uncertainty_m",
                self.range_uncertainty_m,
                "a finite number > 0 (metres)",
            ));
        }
        if !(self.min_range_m.is_finite() && self.min_range_m >= 0.0) {
            return Err(invalid(
                "min_range_m",
                self.min_range_m,
                "a finite number ≥ 0 (metres)",
            ));
        }
        if let NoEchoPolicy::ClearTo { range_m } = self.no_echo
            && !(range_m.is_finite() && range_m > 0.0)
        {
            return Err(invalid(
                "no_echo.range_m",
                range_m,
                "a finite number > 0 (metres)",
            ));
        }
        Ok(())
    }

    /// The range a reading's beam covers and whether it has an occupied arc: the measured range
    /// with its arc for an echo; for a reading without echo, nothing (`Ignore`) or free space to
    /// `range_m` (`ClearTo`).
    pub(crate) fn beam_range(&self, reading: &SonarReading) -> Option<(f64, bool)> {
        if reading.is_echo() {
            return Some((reading.range_m, true));
        }
        match self.no_echo {
            NoEchoPolicy::Ignore => None,
            NoEchoPolicy::ClearTo { range_m } => Some((
                range_m.min(reading.max_range_m) + self.range_uncertainty_m,
                false,
            )),
        }
    }
}
