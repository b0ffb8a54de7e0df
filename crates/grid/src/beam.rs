//! The sensor model's rule for one cell of one beam, in two parts: what depends on the cell's
//! distance from the transducer (`Beam::radial`), and what depends on its angle off the beam's
//! axis (`Beam::evidence`). The exact path ([`Beam::cell`]) runs both with the standard
//! library's `hypot`, `atan2` and `ln`; the batched path (`beam_batch.rs`) evaluates the same
//! rule four cells at a time with series of known error, and falls back to [`Beam::cell`]
//! wherever its result could differ.

use crate::reading::SonarReading;
use crate::sensor_model::SensorModel;

/// One beam's constants, as the per-cell rule uses them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Beam {
    /// Unit vector of the beam's axis.
    pub dir: (f64, f64),
    /// `cos` of the half-cone.
    pub cos_half: f64,
    /// Half-cone, radians.
    pub half: f64,
    /// How far from the transducer the beam changes cells, metres: past the occupied arc, or to
    /// the end of the empty region when there is no arc.
    pub reach: f64,
    /// The beam's range and whether it ends in an occupied arc.
    pub range: f64,
    pub arc: bool,
    /// The sensor model's `ε`, `R_min`, `k_e`, `k_o`.
    pub eps: f64,
    pub r_min: f64,
    pub k_empty: f64,
    pub k_occupied: f64,
}

/// Which region of the beam a cell lies in, with its radial factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Region {
    /// Closer than `R − ε`: empty space, with `E(δ)`.
    Empty(f64),
    /// On the occupied arc, with `1 − ((δ − R)/ε)²`.
    Arc(f64),
}

/// The part of the rule that depends on the cell's distance: its offset along and across the
/// beam's axis, and its region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Radial {
    pub along: f64,
    pub across: f64,
    pub region: Region,
}

impl Beam {
    /// The beam of `reading` with range `range` (and its occupied arc if `arc`) under `model`.
    pub fn new(model: &SensorModel, reading: &SonarReading, (range, arc): (f64, bool)) -> Self {
        let eps = model.range_uncertainty_m;
        Self {
            dir: (reading.bearing_rad.cos(), reading.bearing_rad.sin()),
            cos_half: reading.halfcone_rad.cos(),
            half: reading.halfcone_rad,
            reach: if arc { range + eps } else { range - eps },
            range,
            arc,
            eps,
            r_min: model.min_range_m,
            k_empty: model.k_empty,
            k_occupied: model.k_occupied,
        }
    }

    /// The evidence (log-odds) the beam adds to the cell whose centre lies `(dx, dy)` from the
    /// transducer; `None` if it adds none.
    #[inline(always)]
    pub fn cell(&self, dx: f64, dy: f64) -> Option<f32> {
        let r = self.radial(dx, dy)?;
        self.evidence(&r, self.angular(r.across.atan2(r.along)))
    }

    /// The distance part of the rule: `None` for a cell beyond the beam's reach, at the
    /// transducer, outside the cone, or between the empty region and the arc.
    #[inline(always)]
    pub fn radial(&self, dx: f64, dy: f64) -> Option<Radial> {
        let delta = dx.hypot(dy);
        if delta > self.reach || delta == 0.0 {
            return None;
        }
        let (dir_x, dir_y) = self.dir;
        let along = dx * dir_x + dy * dir_y;
        if along < delta * self.cos_half {
            return None;
        }
        let across = dir_x * dy - dir_y * dx;
        let empty_end = self.range - self.eps;
        let region = if delta < empty_end {
            let r_min = self.r_min;
            Region::Empty(if delta <= r_min || empty_end <= r_min {
                1.0
            } else {
                1.0 - ((delta - r_min) / (empty_end - r_min)).powi(2)
            })
        } else if self.arc && (delta - self.range).abs() <= self.eps {
            Region::Arc(1.0 - ((delta - self.range) / self.eps).powi(2))
        } else {
            return None;
        };
        Some(Radial {
            along,
            across,
            region,
        })
    }

    /// `A(θ) = 1 − (θ/(ω/2))²` for the angle `theta` off the axis.
    #[inline(always)]
    pub fn angular(&self, theta: f64) -> f64 {
        1.0 - (theta / self.half).powi(2)
    }

    /// The angle part of the rule: the cell's evidence from its radial part and `A(θ)`; `None`
    /// outside the cone's lobe (`A ≤ 0`) or where the probability is exactly the prior's.
    #[inline(always)]
    pub fn evidence(&self, r: &Radial, angular: f64) -> Option<f32> {
        if angular <= 0.0 {
            return None;
        }
        let prob = match r.region {
            Region::Empty(e) => 0.5 - self.k_empty * angular * e,
            Region::Arc(f) => 0.5 + self.k_occupied * angular * f,
        };
        if prob == 0.5 {
            return None;
        }
        Some((prob / (1.0 - prob)).ln() as f32)
    }
}
