//! `placelearn render`: draw an environment with its places, robot poses and sonar cones.

use crate::place_lookup::place_index;
use crate::sim_args::SimArgs;
use anyhow::{Result, bail};
use clap::Args;
use placelearn_grid::Point2;
use placelearn_harness::figures::render_environment;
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
    #[command(flatten)]
    pub sim: SimArgs,
}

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
    let settings = args.sim.settings(None)?;
    let env = load_environment(&args.environment)?;
    if !(1..=1000).contains(&args.samples) {
        bail!(
            "invalid --samples {}: allowed range is 1 to 1000",
            args.samples
        );
    }
    let mut poses = args.pose.clone();
    for (k, name) in args.place.iter().enumerate() {
        let place = &env.places()[place_index(&env, &args.environment, name)?];
        let mut rng = rng_for(args.sim.seed, &[STREAM_RENDER, k as u64]);
        for _ in 0..args.samples {
            let p = sample_position(&env, settings.robot(), place, &mut rng)?;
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
    render_environment(&env, &poses, cones, &args.output)?;
    println!(
        "wrote {} ({} places, {} robot poses)",
        args.output.display(),
        env.places().len(),
        poses.len()
    );
    Ok(())
}
