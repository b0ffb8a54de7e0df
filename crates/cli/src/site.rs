//! Where the robot stands for a subcommand: a pose given on the command line, or grid `--index`
//! of a place, whose scan plan is the experiments' grid of that index (the harness's
//! [`ScanPlan`]).

use crate::place_lookup::place_index;
use anyhow::{Context, Result, bail};
use clap::Args;
use placelearn_grid::{EvidenceGrid, Point2, Pose};
use placelearn_harness::{seeds::rng_for, settings::SimulationSettings, simulate::ScanPlan};
use placelearn_sim::Environment;
use rand_chacha::ChaCha8Rng;
use std::path::Path;

/// Stream tag of the random choices made for a pose given on the command line.
const STREAM_CLI_POSE: u64 = 0x434c_4900;
/// Sub-streams of [`STREAM_CLI_POSE`]: further scan positions, sonar noise, and the compass
/// error (`robot.compass_error_deg`).
const CLI_POSITIONS: u64 = 1;
const CLI_NOISE: u64 = 2;
const CLI_COMPASS: u64 = 3;

/// Where the robot stands: a pose, or a random pose in a named place.
#[derive(Debug, Clone, Args)]
pub struct SiteArgs {
    /// East coordinate of the robot's centre, metres (with --y)
    #[arg(
        long,
        allow_negative_numbers = true,
        requires = "y",
        conflicts_with = "place"
    )]
    pub x: Option<f64>,
    /// North coordinate of the robot's centre, metres (with --x)
    #[arg(long, allow_negative_numbers = true, requires = "x")]
    pub y: Option<f64>,
    /// Turret heading, degrees counter-clockwise from east (with --x/--y) [default: 0]
    #[arg(
        long,
        value_name = "DEG",
        allow_negative_numbers = true,
        conflicts_with = "place"
    )]
    pub heading_deg: Option<f64>,
    /// Stand at a random collision-free position and heading in this place instead: grid
    /// --index of the place, drawn exactly as the experiments draw it for the same --seed
    #[arg(long, value_name = "NAME")]
    pub place: Option<String>,
    /// Which grid of --place (different indices give different poses)
    #[arg(long, default_value_t = 0, requires = "place")]
    pub index: usize,
}

/// A resolved site.
#[derive(Debug, Clone)]
pub enum Site {
    /// Pose given on the command line.
    Pose(Pose),
    /// Grid `index` of place number `place` of the environment.
    Place {
        /// Position of the place in the environment file.
        place: usize,
        /// The grid's index.
        index: usize,
    },
}

impl SiteArgs {
    /// The site, checked against the environment (read from `env_path`) and the robot's body.
    pub fn resolve(
        &self,
        env: &Environment,
        env_path: &Path,
        settings: &SimulationSettings,
    ) -> Result<Site> {
        if let Some(name) = &self.place {
            return Ok(Site::Place {
                place: place_index(env, env_path, name)?,
                index: self.index,
            });
        }
        let (Some(x), Some(y)) = (self.x, self.y) else {
            bail!("no pose given: use --x X --y Y [--heading-deg DEG], or --place NAME");
        };
        let heading = self.heading_deg.unwrap_or(0.0);
        if !(x.is_finite() && y.is_finite() && heading.is_finite()) {
            bail!(
                "invalid pose --x {x} --y {y} --heading-deg {heading}: all must be finite numbers"
            );
        }
        let (lo, hi) = env.bounds();
        if !(lo.x..=hi.x).contains(&x) || !(lo.y..=hi.y).contains(&y) {
            bail!(
                "pose ({x}, {y}) m is outside the environment: allowed x {} to {}, y {} to {} metres",
                lo.x,
                hi.x,
                lo.y,
                hi.y
            );
        }
        let radius = settings.robot().radius_m;
        if !env.disc_is_free(Point2::new(x, y), radius) {
            bail!(
                "pose ({x}, {y}) m: the robot's body (radius {radius} m) overlaps a wall or obstacle"
            );
        }
        Ok(Site::Pose(Pose::new(x, y, heading.to_radians())))
    }
}

impl Site {
    /// The scan plan of the site and the generator of its sonar noise: for a place, exactly the
    /// experiments' plan and noise of grid `index` under `seed`.
    pub fn plan(
        &self,
        env: &Environment,
        settings: &SimulationSettings,
        seed: u64,
    ) -> Result<(ScanPlan, ChaCha8Rng)> {
        match *self {
            Site::Place { place, index } => Ok((
                ScanPlan::for_grid(env, settings, seed, place, index)?,
                ScanPlan::noise_for_grid(seed, place, index),
            )),
            Site::Pose(pose) => {
                let noise = rng_for(seed, &[STREAM_CLI_POSE, CLI_NOISE]);
                let compass_error_deg = settings
                    .robot()
                    .compass()
                    .draw_error_deg(&mut rng_for(seed, &[STREAM_CLI_POSE, CLI_COMPASS]));
                if settings.strategy().positions == 1 {
                    let plan = ScanPlan {
                        positions: vec![pose.position],
                        heading_rad: pose.heading_rad,
                        compass_error_deg,
                    };
                    return Ok((plan, noise));
                }
                let place = env
                    .places()
                    .iter()
                    .find(|p| p.region.contains(pose.position))
                    .context(
                        "the multi-position strategy needs the pose inside a place (or use --place)",
                    )?;
                let mut rng = rng_for(seed, &[STREAM_CLI_POSE, CLI_POSITIONS]);
                let plan = ScanPlan::starting_at(
                    env,
                    settings,
                    place,
                    pose.position,
                    pose.heading_rad,
                    &mut rng,
                )?
                .with_compass_error_deg(compass_error_deg);
                Ok((plan, noise))
            }
        }
    }

    /// The true place name of the site: the place asked for, or the place whose region holds the
    /// pose.
    pub fn truth(&self, env: &Environment, position: Point2) -> String {
        match *self {
            Site::Place { place, .. } => env.places()[place].name.clone(),
            Site::Pose(_) => env
                .places()
                .iter()
                .find(|p| p.region.contains(position))
                .map_or("(no place)".into(), |p| p.name.clone()),
        }
    }
}

/// The simulated grid of a site with the settings' strategy, and its scan plan (positions,
/// heading, compass error).
pub fn simulate_site(
    env: &Environment,
    settings: &SimulationSettings,
    seed: u64,
    site: &Site,
) -> Result<(EvidenceGrid, ScanPlan)> {
    let (plan, mut noise) = site.plan(env, settings, seed)?;
    let readings = plan.readings(env, settings, &mut noise);
    let grid = plan.grid(settings, &readings)?;
    Ok((grid, plan))
}
