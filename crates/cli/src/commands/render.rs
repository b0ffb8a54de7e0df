//! `placelearn render`: draw an environment with its places, robot poses and sonar cones, as
//! written or, with `--change-seed`, in the world of one encounter under the settings'
//! `[change]` (docs/DECISIONS.md §13).

use crate::place_lookup::place_index;
use crate::sim_args::SimArgs;
use anyhow::{Result, bail};
use clap::Args;
use placelearn_grid::Point2;
use placelearn_harness::figures::render_environment;
use placelearn_harness::simulate::encounter_world;
use placelearn_harness::{files::load_environment, seeds::rng_for};
use placelearn_sim::sample_position;
use rand::RngExt;
use std::path::PathBuf;

/// Stream tag of the poses drawn by `render --place`.
const STREAM_RENDER: u64 = 0x5245_4e44;

/// Options of `render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Environment: a TOML file (configs/office.toml, one written by `placelearn generate` or
    /// `placelearn places`, or one naming a map), or a bare ROS map_server map
    /// (configs/maps/willow-full-0.10.yaml; its places are found automatically: room-1, …)
    pub environment: PathBuf,
    /// Output image; PNG or SVG by its extension (.png, .svg)
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// Draw the robot at this pose: X,Y in metres and HEADING in degrees counter-clockwise from
    /// east (repeatable), e.g. --pose 2.5,2,90
    #[arg(long, value_name = "X,Y,HEADING", value_parser = parse_pose, allow_hyphen_values = true)]
    pub pose: Vec<(Point2, f64)>,
    /// Draw --samples random robot poses in this place (repeatable), drawn from --seed
    #[arg(long, value_name = "NAME")]
    pub place: Vec<String>,
    /// Random poses drawn per --place, 1 to 1000
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub samples: usize,
    /// Draw the sonar cones of one ring scan from each pose (halfcone and maximum range from
    /// the settings' `[sonar]`, ring from `[robot]`)
    #[arg(long)]
    pub cones: bool,
    /// Draw the world the simulator uses for grid --encounter of every place in the dataset
    /// seeded N (every place of the environment, --grids-per-place each), its moveable objects
    /// rearranged by the `[change]` table of --settings (no table: no change, the environment
    /// as written)
    #[arg(long, value_name = "N")]
    pub change_seed: Option<u64>,
    /// With --change-seed: the encounter (grid index of a place) whose day is drawn
    #[arg(long, default_value_t = 0, value_name = "I", requires = "change_seed")]
    pub encounter: usize,
    /// With --change-seed: grids per place of the dataset, 1 to 10000 (the robot's discs at
    /// their scan positions on the day are kept clear of moved objects)
    #[arg(long, default_value_t = 6, value_name = "P", requires = "change_seed")]
    pub grids_per_place: usize,
    #[command(flatten)]
    pub sim: SimArgs,
}

/// Largest `--grids-per-place`, as an experiment file's `protocol.grids_per_place`.
const MAX_GRIDS_PER_PLACE: usize = 10_000;

/// Parses `X,Y,HEADING_DEG` into a position and a heading in radians.
fn parse_pose(s: &str) -> std::result::Result<(Point2, f64), String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| format!("expected X,Y,HEADING_DEG (three numbers), found {s:?}"))?;
    match v[..] {
        [x, y, h] if v.iter().all(|a| a.is_finite()) => Ok((Point2::new(x, y), h.to_radians())),
        _ => Err(format!(
            "expected X,Y,HEADING_DEG (three finite numbers), found {s:?}"
        )),
    }
}

/// Runs `render`.
pub fn run(args: &RenderArgs) -> Result<()> {
    let settings = args.sim.settings_with_change(None)?;
    let written = load_environment(&args.environment)?;
    if !settings.change().is_none() && args.change_seed.is_none() {
        bail!(
            "the settings' [change] table needs --change-seed N: the world of which dataset's day to draw"
        );
    }
    if !(1..=MAX_GRIDS_PER_PLACE).contains(&args.grids_per_place) {
        bail!(
            "invalid --grids-per-place {}: allowed range is 1 to {MAX_GRIDS_PER_PLACE}",
            args.grids_per_place
        );
    }
    let changed;
    let env = match args.change_seed {
        Some(seed) => {
            let places: Vec<usize> = (0..written.places().len()).collect();
            changed = encounter_world(
                &written,
                &settings,
                seed,
                &places,
                args.grids_per_place,
                args.encounter,
            )?;
            changed.as_ref().unwrap_or(&written)
        }
        None => &written,
    };
    if !(1..=1000).contains(&args.samples) {
        bail!(
            "invalid --samples {}: allowed range is 1 to 1000",
            args.samples
        );
    }
    let mut poses = args.pose.clone();
    for (k, name) in args.place.iter().enumerate() {
        let place = &written.places()[place_index(&written, &args.environment, name)?];
        let mut rng = rng_for(args.sim.seed, &[STREAM_RENDER, k as u64]);
        for _ in 0..args.samples {
            // Drawn in the environment as written, as the simulator draws its scan positions.
            let p = sample_position(&written, settings.robot(), place, &mut rng)?;
            poses.push((p, rng.random_range(0.0..std::f64::consts::TAU)));
        }
    }
    let cones = args.cones.then(|| {
        (
            settings.sonar().halfcone_deg.to_radians(),
            settings.sonar().max_range_m,
            settings.robot().sonar_count,
        )
    });
    render_environment(env, &poses, cones, &args.output)?;
    let world = match args.change_seed {
        Some(seed) => format!(
            ", the world of encounter {} of dataset seed {seed}",
            args.encounter
        ),
        None => String::new(),
    };
    println!(
        "wrote {} ({} places, {} robot poses{world})",
        args.output.display(),
        env.places().len(),
        poses.len()
    );
    Ok(())
}
