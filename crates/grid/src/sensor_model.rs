//! The sonar sensor model (Moravec & Elfes lineage) and the Bayesian log-odds update.

use crate::error::{GridError, invalid};
use crate::evidence_grid::EvidenceGrid;
use crate::geometry::Point2;
use crate::grid_geometry::GridGeometry;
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
            return Err(invalid(
                "sensor_model.k_empty",
                self.k_empty,
                "0 < k_empty < 0.5",
            ));
        }
        if !open_half(self.k_occupied) {
            return Err(invalid(
                "sensor_model.k_occupied",
                self.k_occupied,
                "0 < k_occupied < 0.5",
            ));
        }
        if !(self.range_uncertainty_m.is_finite() && self.range_uncertainty_m > 0.0) {
            return Err(invalid(
                "sensor_model.range_uncertainty_m",
                self.range_uncertainty_m,
                "a finite number > 0 (metres)",
            ));
        }
        if !(self.min_range_m.is_finite() && self.min_range_m >= 0.0) {
            return Err(invalid(
                "sensor_model.min_range_m",
                self.min_range_m,
                "a finite number ≥ 0 (metres)",
            ));
        }
        if let NoEchoPolicy::ClearTo { range_m } = self.no_echo
            && !(range_m.is_finite() && range_m > 0.0)
        {
            return Err(invalid(
                "sensor_model.no_echo.range_m",
                range_m,
                "a finite number > 0 (metres)",
            ));
        }
        Ok(())
    }

    /// Folds one reading into the grid with the Bayesian log-odds update, clamping after it.
    ///
    /// Errors on a reading with a NaN or negative range, a non-finite origin or bearing, or a
    /// half-cone outside (0, 90°).
    pub fn update(&self, grid: &mut EvidenceGrid, reading: &SonarReading) -> Result<(), GridError> {
        self.fuse(grid, std::slice::from_ref(reading))
    }

    /// Folds a batch of readings into the grid: their evidence is summed, then added to the
    /// grid and clamped once, so the result does not depend on the order of the batch (up to
    /// float rounding). Every reading is checked before the grid changes.
    pub fn fuse(
        &self,
        grid: &mut EvidenceGrid,
        readings: &[SonarReading],
    ) -> Result<(), GridError> {
        for r in readings {
            check_reading(r)?;
        }
        let geometry = *grid.geometry();
        let centre = grid.centre();
        let mut evidence = vec![0.0f32; geometry.cells()];
        for r in readings {
            self.accumulate(&mut evidence, &geometry, centre, r);
        }
        grid.add_evidence(&evidence);
        Ok(())
    }

    /// Adds the log-odds evidence of one (checked) reading to `evidence`.
    fn accumulate(
        &self,
        evidence: &mut [f32],
        geometry: &GridGeometry,
        centre: Point2,
        reading: &SonarReading,
    ) {
        let (range, occupied_arc) = if reading.is_echo() {
            (reading.range_m, true)
        } else {
            match self.no_echo {
                NoEchoPolicy::Ignore => return,
                NoEchoPolicy::ClearTo { range_m } => (
                    range_m.min(reading.max_range_m) + self.range_uncertainty_m,
                    false,
                ),
            }
        };
        self.apply_beam(evidence, geometry, centre, reading, range, occupied_arc);
    }

    /// Cell-by-cell evidence of one beam of range `range` (with or without its occupied arc).
    fn apply_beam(
        &self,
        evidence: &mut [f32],
        geometry: &GridGeometry,
        centre: Point2,
        reading: &SonarReading,
        range: f64,
        arc: bool,
    ) {
        let eps = self.range_uncertainty_m;
        let r_min = self.min_range_m;
        let half = reading.halfcone_rad;
        let reach = if arc { range + eps } else { range - eps };
        if reach <= 0.0 {
            return;
        }
        let cell = geometry.cell_m;
        let (ox, oy) = (reading.origin.x, reading.origin.y);
        let (dir_x, dir_y) = (reading.bearing_rad.cos(), reading.bearing_rad.sin());
        // Bounding box of the sector, in fractional cell indices.
        let (r0, c0) = geometry.fractional_index(centre, reading.origin);
        let span = reach / cell + 1.0;
        let row_lo = (r0 - span).floor().max(0.0) as usize;
        let col_lo = (c0 - span).floor().max(0.0) as usize;
        let row_hi = ((r0 + span).ceil().max(0.0) as usize).min(geometry.rows);
        let col_hi = ((c0 + span).ceil().max(0.0) as usize).min(geometry.cols);
        let cos_half = half.cos();
        let empty_end = range - eps;
        for row in row_lo..row_hi {
            for col in col_lo..col_hi {
                let p = geometry.cell_centre(centre, row, col);
                let (dx, dy) = (p.x - ox, p.y - oy);
                let delta = dx.hypot(dy);
                if delta > reach || delta == 0.0 {
                    continue;
                }
                let along = dx * dir_x + dy * dir_y;
                if along < delta * cos_half {
                    continue;
                }
                let across = dir_x * dy - dir_y * dx;
                let theta = across.atan2(along);
                let angular = 1.0 - (theta / half).powi(2);
                if angular <= 0.0 {
                    continue;
                }
                let prob = if delta < empty_end {
                    let e = if delta <= r_min || empty_end <= r_min {
                        1.0
                    } else {
                        1.0 - ((delta - r_min) / (empty_end - r_min)).powi(2)
                    };
                    0.5 - self.k_empty * angular * e
                } else if arc && (delta - range).abs() <= eps {
                    0.5 + self.k_occupied * angular * (1.0 - ((delta - range) / eps).powi(2))
                } else {
                    continue;
                };
                if prob == 0.5 {
                    continue;
                }
                let delta_l = (prob / (1.0 - prob)).ln() as f32;
                evidence[row * geometry.cols + col] += delta_l;
            }
        }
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
