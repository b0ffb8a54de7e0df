//! The scan plan of a grid: where the robot scans from and in which direction its turret starts,
//! and the readings it takes there. Grid `index` of a place is a pure function of the seed, the
//! place's position in the environment file and `index`, so a dataset, the command-line tool
//! (`placelearn grid --place P --index I`), the benchmarks and the tests all make the same grid.
//!
//! Under compass error (`robot.compass_error_deg`) the plan also holds the grid's heading error,
//! drawn from its own stream ([`STREAM_COMPASS`]) so that the positions, headings and noise of
//! every grid are those of a perfect compass; the grid is built in the robot's believed frame.

use crate::error::Result;
use crate::seeds::{STREAM_COMPASS, STREAM_NOISE, STREAM_POSITIONS, rng_for};
use crate::settings::checked::SimulationSettings;
use placelearn_grid::{EvidenceGrid, Point2, Pose, SonarReading, readings_in_believed_frame};
use placelearn_sim::{Environment, Place, sample_nearby_position, sample_position};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Where one grid's readings are taken: one position per position of the sensing strategy (the
/// first is the grid's centre) and the turret heading of the first scan at each.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanPlan {
    /// Scan positions; the grid is centred on the first.
    pub positions: Vec<Point2>,
    /// Turret heading of the first scan, radians counter-clockwise from +x; each further scan
    /// turns it by the strategy's step.
    pub heading_rad: f64,
    /// The compass error of this grid, degrees counter-clockwise: the robot believes its
    /// heading is the true one plus this (0 for a perfect compass).
    pub compass_error_deg: f64,
}

impl ScanPlan {
    /// The plan of grid `index` of place number `place` of `env` (its position in the
    /// environment file) under `seed`: a uniform collision-free position in the place, a uniform
    /// heading, and for multi-position strategies further positions nearby in the same place;
    /// the compass error drawn from the grid's compass stream (nothing drawn for a perfect
    /// compass).
    pub fn for_grid(
        env: &Environment,
        settings: &SimulationSettings,
        seed: u64,
        place: usize,
        index: usize,
    ) -> Result<Self> {
        let region = place_at(env, place)?;
        let mut rng = rng_for(seed, &[STREAM_POSITIONS, place as u64, index as u64]);
        let first = sample_position(env, settings.robot(), region, &mut rng)?;
        let heading_rad = rng.random_range(0.0..std::f64::consts::TAU);
        let plan = Self::starting_at(env, settings, region, first, heading_rad, &mut rng)?;
        let mut compass = rng_for(seed, &[STREAM_COMPASS, place as u64, index as u64]);
        Ok(plan.with_compass_error_deg(settings.robot().compass().draw_error_deg(&mut compass)))
    }

    /// The same plan with compass error `compass_error_deg` (degrees counter-clockwise).
    pub fn with_compass_error_deg(self, compass_error_deg: f64) -> Self {
        Self {
            compass_error_deg,
            ..self
        }
    }

    /// A plan whose first position and heading are given; further positions (multi-position
    /// strategies) are drawn near `first` inside `place` from `rng`. Its compass is perfect (see
    /// [`ScanPlan::with_compass_error_deg`]).
    pub fn starting_at(
        env: &Environment,
        settings: &SimulationSettings,
        place: &Place,
        first: Point2,
        heading_rad: f64,
        rng: &mut ChaCha8Rng,
    ) -> Result<Self> {
        let strategy = settings.strategy();
        let mut positions = vec![first];
        for _ in 1..strategy.positions {
            positions.push(sample_nearby_position(
                env,
                settings.robot(),
                place,
                first,
                strategy.nearby_radius_m,
                rng,
            )?);
        }
        Ok(Self {
            positions,
            heading_rad,
            compass_error_deg: 0.0,
        })
    }

    /// The noise generator of grid `index` of place number `place` under `seed`.
    pub fn noise_for_grid(seed: u64, place: usize, index: usize) -> ChaCha8Rng {
        rng_for(seed, &[STREAM_NOISE, place as u64, index as u64])
    }

    /// The poses of every ring scan, in scan order: at each position, the strategy's scans with
    /// the turret turned by its step between them.
    pub fn poses(&self, settings: &SimulationSettings) -> Vec<Pose> {
        let headings = settings.strategy().turret_headings(self.heading_rad);
        self.positions
            .iter()
            .flat_map(|&position| {
                headings.iter().map(move |&heading_rad| Pose {
                    position,
                    heading_rad,
                })
            })
            .collect()
    }

    /// The readings of every scan of the plan, in scan order, the range error drawn from
    /// `noise` as the sonar's `noise_scope` says.
    pub fn readings(
        &self,
        env: &Environment,
        settings: &SimulationSettings,
        noise: &mut ChaCha8Rng,
    ) -> Vec<SonarReading> {
        settings
            .sonar()
            .scan_rings(env, settings.robot(), &self.poses(settings), noise)
    }

    /// The readings as the robot records them: in its believed frame, turned by the plan's
    /// compass error about the first position (the readings themselves, bit for bit, for a
    /// perfect compass).
    pub fn believed<'a>(
        &self,
        readings: &'a [SonarReading],
    ) -> Result<std::borrow::Cow<'a, [SonarReading]>> {
        Ok(readings_in_believed_frame(
            readings,
            self.positions[0],
            self.compass_error_deg.to_radians(),
        )?)
    }

    /// The evidence grid of `readings` (true, world-frame readings) taken along this plan,
    /// centred on its first position and built in the robot's believed frame.
    pub fn grid(
        &self,
        settings: &SimulationSettings,
        readings: &[SonarReading],
    ) -> Result<EvidenceGrid> {
        Ok(settings.build_grid(self.positions[0], &self.believed(readings)?)?)
    }
}

/// Place number `place` of `env`.
fn place_at(env: &Environment, place: usize) -> Result<&Place> {
    env.places().get(place).ok_or_else(|| {
        crate::HarnessError::Sim(placelearn_sim::SimError::UnknownPlace {
            name: format!("number {place}"),
            known: format!("{} places", env.places().len()),
        })
    })
}

/// Grid `index` of place number `place` of `env` under `seed`: its plan and its grid.
pub fn simulate_grid(
    env: &Environment,
    settings: &SimulationSettings,
    seed: u64,
    place: usize,
    index: usize,
) -> Result<(ScanPlan, EvidenceGrid)> {
    let plan = ScanPlan::for_grid(env, settings, seed, place, index)?;
    let mut noise = ScanPlan::noise_for_grid(seed, place, index);
    let readings = plan.readings(env, settings, &mut noise);
    let grid = plan.grid(settings, &readings)?;
    Ok((plan, grid))
}
