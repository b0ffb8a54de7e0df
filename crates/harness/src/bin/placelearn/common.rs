//! Options and helpers shared by the subcommands: settings, poses, simulated scans and grids.

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, ValueEnum};
use placelearn_grid::{EvidenceGrid, Point2, Pose, SensingStrategy, SonarReading, build_grid};
use placelearn_harness::HarnessError;
use placelearn_harness::dataset::simulate_grid;
use placelearn_harness::seeds::{STREAM_NOISE, STREAM_POSITIONS, rng_for};
use placelearn_harness::settings::{ProtocolSettings, Settings};
use placelearn_harness::toml_file::load_toml;
use placelearn_sim::{Environment, sample_nearby_position, sample_position};
use rand::RngExt;
use std::path::PathBuf;

/// Stream tag of the random choices made for a pose given on the command line.
const STREAM_CLI_POSE: u64 = 0x434c_4900;

/// Simulation settings: a settings file and the most used settings as flags.
#[derive(Debug, Clone, Args)]
pub struct SimArgs {
    /// Settings file: TOML with the [robot] [sonar] [strategy] [grid] [sensor_model] [learner]
    /// tables of an experiment file's `settings` (every key optional) [default: the paper's
    /// settings: Nomad 200, 16 sonars, halfcone 12.5°, error 0.15, 64 × 64 cells of 0.15 m]
    #[arg(long, value_name = "FILE")]
    pub settings: Option<PathBuf>,
    /// Relative sonar range error, 0 ≤ ERROR < 1 (overrides sonar.error) [default: 0.15]
    #[arg(long, value_name = "ERROR", allow_negative_numbers = true)]
    pub error: Option<f64>,
    /// Seed of every random choice: positions, headings and sonar noise
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// The sensing strategy as a flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StrategyArg {
    /// 45 ring scans 1° apart from one position
    One,
    /// 45 ring scans at each of two positions at most 1 m apart, in the same place
    Two,
}

impl SimArgs {
    /// The settings file (or the defaults) with the flags applied, checked.
    pub fn settings(&self, strategy: Option<StrategyArg>) -> Result<Settings> {
        let mut s: Settings = match &self.settings {
            Some(path) => load_toml(path)?,
            None => Settings::default(),
        };
        if let Some(e) = self.error {
            s.sonar.error = e;
        }
        match strategy {
            Some(StrategyArg::One) => {
                s.strategy.positions = SensingStrategy::one_position().positions
            }
            Some(StrategyArg::Two) => {
                s.strategy.positions = SensingStrategy::two_position().positions
            }
            None => {}
        }
        check_settings(&s).map_err(|m| match &self.settings {
            Some(path) => HarnessError::config(path, m).into(),
            None => anyhow!(m),
        })?;
        Ok(s)
    }
}

/// Checks every setting except the protocol (which only experiment files use).
pub fn check_settings(s: &Settings) -> std::result::Result<(), String> {
    let mut probe = s.clone();
    probe.protocol = ProtocolSettings {
        places: vec!["-".into()],
        grids_per_place: 2,
        runs: 1,
        n_train: 1,
        n_test: 1,
        subset_size: None,
    };
    probe.validate(&["-"])
}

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
    /// Stand at a random collision-free position and heading in this place instead (drawn from
    /// --seed and --index, as the experiments draw grid INDEX of the place)
    #[arg(long, value_name = "NAME")]
    pub place: Option<String>,
    /// Which random pose of --place (different indices give different poses)
    #[arg(long, default_value_t = 0, requires = "place")]
    pub index: u64,
}

/// A resolved site.
#[derive(Debug, Clone)]
pub enum Site {
    /// Pose given on the command line.
    Pose(Pose),
    /// Random pose `index` of place number `place` of the environment.
    Place { place: usize, index: u64 },
}

impl SiteArgs {
    /// The site, checked against the environment and the robot's body.
    pub fn resolve(&self, env: &Environment, settings: &Settings) -> Result<Site> {
        if let Some(name) = &self.place {
            env.place(name)?;
            let place = env
                .places()
                .iter()
                .position(|p| &p.name == name)
                .unwrap_or(0);
            return Ok(Site::Place {
                place,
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
        let p = Point2::new(x, y);
        if !(lo.x..=hi.x).contains(&x) || !(lo.y..=hi.y).contains(&y) {
            bail!(
                "pose ({x}, {y}) m is outside the environment: allowed x {} to {}, y {} to {} metres",
                lo.x,
                hi.x,
                lo.y,
                hi.y
            );
        }
        if !env.disc_is_free(p, settings.robot.radius_m) {
            bail!(
                "pose ({x}, {y}) m: the robot's body (radius {} m) overlaps a wall or obstacle",
                settings.robot.radius_m
            );
        }
        Ok(Site::Pose(Pose::new(x, y, heading.to_radians())))
    }
}

/// `settings` with the protocol's places set to every place of `env`, so that place numbers are
/// the environment's.
pub fn with_env_places(env: &Environment, settings: &Settings) -> Settings {
    let mut s = settings.clone();
    s.protocol.places = env.places().iter().map(|p| p.name.clone()).collect();
    s
}

/// The first pose of a site and the generator of its sonar noise.
pub fn first_pose(
    env: &Environment,
    s: &Settings,
    seed: u64,
    site: &Site,
) -> Result<(Pose, rand_chacha::ChaCha8Rng)> {
    Ok(match *site {
        Site::Pose(pose) => (pose, rng_for(seed, &[STREAM_CLI_POSE, STREAM_NOISE])),
        Site::Place { place, index } => {
            // The same draws as the first position of the experiments' grid `index`.
            let mut rng = rng_for(seed, &[STREAM_POSITIONS, place as u64, index]);
            let p = sample_position(env, &s.robot, &env.places()[place], &mut rng)?;
            let heading = rng.random_range(0.0..std::f64::consts::TAU);
            (
                Pose {
                    position: p,
                    heading_rad: heading,
                },
                rng_for(seed, &[STREAM_NOISE, place as u64, index]),
            )
        }
    })
}

/// `scans` ring scans at `pose`, the turret turned by the strategy's step between scans.
pub fn ring_scans(
    env: &Environment,
    s: &Settings,
    pose: Pose,
    scans: usize,
    rng: &mut rand_chacha::ChaCha8Rng,
) -> Vec<Vec<SonarReading>> {
    let step = s.strategy.turret_step_deg.to_radians();
    (0..scans)
        .map(|i| {
            let p = Pose {
                heading_rad: pose.heading_rad + i as f64 * step,
                ..pose
            };
            s.sonar.scan_ring(env, &s.robot, p, rng)
        })
        .collect()
}

/// A simulated grid at a site with the settings' strategy, and the positions scanned from.
pub fn simulate_site(
    env: &Environment,
    settings: &Settings,
    seed: u64,
    site: &Site,
) -> Result<(EvidenceGrid, Vec<Point2>)> {
    let s = with_env_places(env, settings);
    if let Site::Place { place, index } = *site {
        let g = simulate_grid(env, &s, seed, place, index as usize)?;
        return Ok((g.grid, g.scan_positions));
    }
    let (pose, mut noise) = first_pose(env, &s, seed, site)?;
    let mut positions = vec![pose.position];
    if s.strategy.positions > 1 {
        let place = env
            .places()
            .iter()
            .find(|p| p.region.contains(pose.position))
            .context(
                "the multi-position strategy needs the pose inside a place (or use --place)",
            )?;
        let mut rng = rng_for(seed, &[STREAM_CLI_POSE, STREAM_POSITIONS]);
        for _ in 1..s.strategy.positions {
            let r = s.strategy.nearby_radius_m;
            positions.push(sample_nearby_position(
                env,
                &s.robot,
                place,
                pose.position,
                r,
                &mut rng,
            )?);
        }
    }
    let mut readings = Vec::new();
    for p in &positions {
        let at = Pose {
            position: *p,
            ..pose
        };
        readings
            .extend(ring_scans(env, &s, at, s.strategy.scans_per_position, &mut noise).concat());
    }
    let grid = build_grid(
        s.grid.geometry(),
        s.grid.clamp_log_odds,
        &s.sensor_model,
        pose.position,
        &readings,
    )
    .map_err(HarnessError::from)?;
    Ok((grid, positions))
}
