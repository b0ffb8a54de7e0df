//! Sonar physics: a cone of rays, specular reflection at grazing angles, range noise,
//! range limits and inch quantisation.

use crate::environment::{Environment, RayHit};
use crate::error::{SimError, invalid};
use crate::error_model::{ErrorModel, standard_normal};
use crate::robot::RobotSpec;
use placelearn_grid::{Pose, SonarReading};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// One inch in metres: the Nomad reported ranges in whole inches.
pub const INCH_M: f64 = 0.0254;

/// Which readings share one draw of the range error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum NoiseScope {
    /// Every reading draws its own error (independent noise): the default.
    #[default]
    Reading,
    /// One draw per ring scan, shared by its sonars (e.g. a supply or timing error).
    Scan,
    /// One draw per transducer for the whole grid: a fixed bias of each sonar.
    Transducer,
}

/// What a noisy echo whose range lands beyond the maximum range reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum FarEcho {
    /// The maximum range, i.e. "no echo" (the Nomad's behaviour): the default.
    #[default]
    NoEcho,
    /// The largest range that still is an echo: one inch below the maximum.
    Clamp,
}

/// The simulator's sonar parameters, named as in the paper (`halfcone`, `critical`, `error`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SonarParams {
    /// Half of each transducer's opening angle, degrees (paper default 12.5: a 25° field).
    pub halfcone_deg: f64,
    /// Specular reflection threshold, degrees, measured **from the surface** (grazing angle):
    /// a ray meeting a surface at a grazing angle ≤ this returns no echo (paper default 30).
    pub critical_grazing_deg: f64,
    /// Relative range error (paper sweeps 0, 0.15, 0.30, 0.45; 0.15 is its real-robot estimate).
    pub error: f64,
    /// Distribution of the range error.
    pub error_model: ErrorModel,
    /// Which readings share one draw of the error.
    pub noise_scope: NoiseScope,
    /// What a noisy echo beyond the maximum range reports.
    pub far_echo: FarEcho,
    /// Rays cast evenly over `[−halfcone, +halfcone]` per reading (odd keeps one on the axis).
    pub rays_per_cone: usize,
    /// Shortest reportable range, metres.
    pub min_range_m: f64,
    /// Longest range, metres (255 inches); a reading with no echo reports this.
    pub max_range_m: f64,
    /// Round ranges to whole inches, as the Nomad reported them.
    pub quantise_inches: bool,
}

impl Default for SonarParams {
    fn default() -> Self {
        Self {
            halfcone_deg: 12.5,
            critical_grazing_deg: 30.0,
            error: 0.15,
            error_model: ErrorModel::Uniform,
            noise_scope: NoiseScope::Reading,
            far_echo: FarEcho::NoEcho,
            rays_per_cone: 11,
            min_range_m: 0.15,
            max_range_m: 255.0 * INCH_M,
            quantise_inches: true,
        }
    }
}

impl SonarParams {
    /// Checks every parameter against its allowed range.
    pub fn validate(&self) -> Result<(), SimError> {
        if !(self.halfcone_deg.is_finite() && self.halfcone_deg > 0.0 && self.halfcone_deg < 90.0) {
            return Err(invalid(
                "halfcone_deg",
                self.halfcone_deg,
                "0 < halfcone_deg < 90",
            ));
        }
        if !(self.critical_grazing_deg.is_finite()
            && (0.0..90.0).contains(&self.critical_grazing_deg))
        {
            return Err(invalid(
                "critical_grazing_deg",
                self.critical_grazing_deg,
                "0 ≤ critical_grazing_deg < 90",
            ));
        }
        if !(self.error.is_finite() && (0.0..1.0).contains(&self.error)) {
            return Err(invalid("error", self.error, "0 ≤ error < 1"));
        }
        if !(1..=1001).contains(&self.rays_per_cone) {
            return Err(invalid("rays_per_cone", self.rays_per_cone, "1 to 1001"));
        }
        if !(self.max_range_m.is_finite() && self.max_range_m > 0.0 && self.max_range_m <= 100.0) {
            return Err(invalid(
                "max_range_m",
                self.max_range_m,
                "0 < max_range_m ≤ 100 (metres)",
            ));
        }
        if !(self.min_range_m.is_finite()
            && self.min_range_m >= 0.0
            && self.min_range_m < self.max_range_m)
        {
            return Err(invalid(
                "min_range_m",
                self.min_range_m,
                "0 ≤ min_range_m < max_range_m (metres)",
            ));
        }
        Ok(())
    }

    /// The noise-free range one transducer would report: the nearest echo among the cone's rays,
    /// `None` when every ray is reflected away or meets nothing within range.
    pub fn true_range(
        &self,
        env: &Environment,
        origin: placelearn_grid::Point2,
        bearing: f64,
    ) -> Option<f64> {
        self.nearest_echo(self.cone_hits(env, origin, bearing))
    }

    /// Where each of the cone's rays (`rays_per_cone`, spread evenly over the cone, or one on
    /// its axis) from the transducer at `origin` facing `bearing` first meets a surface within
    /// the maximum range, in ray order.
    pub fn cone_hits<'a>(
        &'a self,
        env: &'a Environment,
        origin: placelearn_grid::Point2,
        bearing: f64,
    ) -> impl Iterator<Item = Option<RayHit>> + 'a {
        let half = self.halfcone_deg.to_radians();
        let k = self.rays_per_cone;
        (0..k).map(move |i| {
            let offset = if k == 1 {
                0.0
            } else {
                -half + 2.0 * half * i as f64 / (k - 1) as f64
            };
            env.cast_ray(origin, bearing + offset, self.max_range_m)
        })
    }

    /// The noise-free range from a transducer's ray hits ([`SonarParams::cone_hits`]): the
    /// nearest hit steeper than the critical grazing angle (the others reflect away), `None` if
    /// there is none.
    pub fn nearest_echo(&self, hits: impl IntoIterator<Item = Option<RayHit>>) -> Option<f64> {
        let critical = self.critical_grazing_deg.to_radians();
        let mut nearest: Option<f64> = None;
        for hit in hits.into_iter().flatten() {
            if hit.grazing_rad > critical && nearest.is_none_or(|d| hit.distance_m < d) {
                nearest = Some(hit.distance_m);
            }
        }
        nearest
    }

    /// The ray hits of every sonar of every scan at `poses` (scan-major, `rays_per_cone` per
    /// sonar): all that the true ranges depend on besides the critical angle, so they can be
    /// cast once for several critical angles ([`SonarParams::true_ranges_from_hits`]).
    pub fn ray_hits(
        &self,
        env: &Environment,
        robot: &RobotSpec,
        poses: &[Pose],
    ) -> Vec<Option<RayHit>> {
        poses
            .iter()
            .flat_map(|&pose| {
                (0..robot.sonar_count).flat_map(move |i| {
                    let (origin, bearing) = robot.sonar_mount(pose, i);
                    self.cone_hits(env, origin, bearing)
                })
            })
            .collect()
    }

    /// The true ranges of [`SonarParams::true_ranges`] from the scans' ray hits
    /// ([`SonarParams::ray_hits`]).
    ///
    /// # Panics
    ///
    /// When `hits` does not hold `rays_per_cone` hits per reading.
    pub fn true_ranges_from_hits(&self, hits: &[Option<RayHit>]) -> Vec<Option<f64>> {
        assert!(
            hits.len().is_multiple_of(self.rays_per_cone),
            "rays_per_cone hits per reading"
        );
        hits.chunks(self.rays_per_cone)
            .map(|cone| self.nearest_echo(cone.iter().copied()))
            .collect()
    }

    /// One draw of the multiplicative range error: `1 + U(−error, +error)` (or `1 + N(0,
    /// error²)`); exactly 1 without drawing when the error is 0.
    pub fn noise_factor<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        match self.error_model {
            ErrorModel::Uniform if self.error > 0.0 => {
                1.0 + rng.random_range(-self.error..=self.error)
            }
            ErrorModel::Gaussian if self.error > 0.0 => 1.0 + self.error * standard_normal(rng),
            _ => 1.0,
        }
    }

    /// The range reported for a true range scaled by an error `factor`: range limits, inch
    /// quantisation and the far-echo rule; `None` (no echo) gives the maximum range.
    pub fn reported_range(&self, true_range: Option<f64>, factor: f64) -> f64 {
        let Some(r) = true_range else {
            return self.max_range_m;
        };
        let mut range = (r * factor).max(self.min_range_m);
        if self.quantise_inches {
            range = (range / INCH_M).round() * INCH_M;
        }
        if range >= self.max_range_m {
            match self.far_echo {
                FarEcho::NoEcho => self.max_range_m,
                FarEcho::Clamp => (self.max_range_m - INCH_M).max(self.min_range_m),
            }
        } else {
            range.max(self.min_range_m)
        }
    }

    /// Applies noise, range limits and quantisation to a true range, drawing the error from
    /// `rng` (only for an echo); `None` (no echo) gives the maximum range.
    pub fn measured_range<R: Rng + ?Sized>(&self, true_range: Option<f64>, rng: &mut R) -> f64 {
        match true_range {
            Some(_) => self.reported_range(true_range, self.noise_factor(rng)),
            None => self.max_range_m,
        }
    }

    /// One scan of the whole ring at `pose`: one reading per sonar, in sensor order, each with
    /// its own error draw (whatever `noise_scope` says: for the other scopes use
    /// [`SonarParams::scan_rings`]).
    pub fn scan_ring<R: Rng + ?Sized>(
        &self,
        env: &Environment,
        robot: &RobotSpec,
        pose: Pose,
        rng: &mut R,
    ) -> Vec<SonarReading> {
        let true_ranges = self.true_ranges(env, robot, &[pose]);
        let mut readings = Vec::with_capacity(true_ranges.len());
        for (i, &r) in true_ranges.iter().enumerate() {
            readings.push(self.reading(robot, pose, i, self.measured_range(r, rng)));
        }
        readings
    }

    /// The ring scans of one grid at `poses`, in order, with the range error drawn from `rng`
    /// as `noise_scope` says: per reading (as [`SonarParams::scan_ring`]), once per scan, or once
    /// per transducer for all the scans.
    pub fn scan_rings<R: Rng + ?Sized>(
        &self,
        env: &Environment,
        robot: &RobotSpec,
        poses: &[Pose],
        rng: &mut R,
    ) -> Vec<SonarReading> {
        let true_ranges = self.true_ranges(env, robot, poses);
        self.readings_from_true_ranges(robot, poses, &true_ranges, rng)
    }

    /// The noise-free range of every sonar of every scan at `poses` (scan-major): what does not
    /// depend on the noise, so it can be computed once for several noise settings.
    pub fn true_ranges(
        &self,
        env: &Environment,
        robot: &RobotSpec,
        poses: &[Pose],
    ) -> Vec<Option<f64>> {
        self.true_ranges_from_hits(&self.ray_hits(env, robot, poses))
    }

    /// The readings of the scans at `poses` given their true ranges ([`SonarParams::true_ranges`]),
    /// the range error drawn from `rng` as `noise_scope` says; [`SonarParams::scan_rings`] is
    /// the two in one.
    ///
    /// # Panics
    ///
    /// When `true_ranges` does not hold one range per sonar per pose.
    pub fn readings_from_true_ranges<R: Rng + ?Sized>(
        &self,
        robot: &RobotSpec,
        poses: &[Pose],
        true_ranges: &[Option<f64>],
        rng: &mut R,
    ) -> Vec<SonarReading> {
        let n = robot.sonar_count;
        assert_eq!(
            true_ranges.len(),
            poses.len() * n,
            "one true range per reading"
        );
        let per_transducer: Vec<f64> = match self.noise_scope {
            NoiseScope::Transducer => (0..n).map(|_| self.noise_factor(rng)).collect(),
            _ => Vec::new(),
        };
        let mut readings = Vec::with_capacity(true_ranges.len());
        for (&pose, ranges) in poses.iter().zip(true_ranges.chunks(n)) {
            let scan_factor = match self.noise_scope {
                NoiseScope::Scan => self.noise_factor(rng),
                _ => 1.0,
            };
            for (i, &r) in ranges.iter().enumerate() {
                let range = match self.noise_scope {
                    NoiseScope::Reading => self.measured_range(r, rng),
                    NoiseScope::Scan => self.reported_range(r, scan_factor),
                    NoiseScope::Transducer => self.reported_range(r, per_transducer[i]),
                };
                readings.push(self.reading(robot, pose, i, range));
            }
        }
        readings
    }

    /// The reading of sonar `i` of the robot at `pose` reporting `range_m`.
    fn reading(&self, robot: &RobotSpec, pose: Pose, i: usize, range_m: f64) -> SonarReading {
        let (origin, bearing) = robot.sonar_mount(pose, i);
        SonarReading {
            origin,
            bearing_rad: bearing,
            range_m,
            halfcone_rad: self.halfcone_deg.to_radians(),
            max_range_m: self.max_range_m,
        }
    }
}
