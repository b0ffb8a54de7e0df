//! `placelearn tour`: simulate a tour of an environment and write it as CSV (one row per stop:
//! true place and pose, path length from the previous stop, odometry under the drift).

use crate::sim_args::SimArgs;
use anyhow::Result;
use clap::Args;
use placelearn_harness::{
    HarnessError,
    files::{load_environment, write_atomic},
    simulate::{simulate_tour, tour_csv},
    study::LEARNING_TOUR,
};
use std::path::PathBuf;

/// Options of `tour`.
#[derive(Debug, Args)]
pub struct TourArgs {
    /// Environment to tour: a TOML file or a bare ROS map_server map (.yaml)
    pub environment: PathBuf,
    /// Stops, 1 to 100000
    #[arg(long, default_value_t = 24)]
    pub stops: usize,
    /// Odometry translation error per axis as a fraction of the path length, 0 to 1
    #[arg(long, default_value_t = 0.05)]
    pub drift_translation: f64,
    /// Odometry heading error per leg, degrees, 0 to 90
    #[arg(long, default_value_t = 2.0)]
    pub drift_heading_deg: f64,
    /// Output CSV (columns stop,place,x_m,y_m,heading_deg,path_m,odometry_dx_m,odometry_dy_m)
    #[arg(short, long, value_name = "CSV")]
    pub output: PathBuf,
    #[command(flatten)]
    pub sim: SimArgs,
}

/// Runs `tour`.
pub fn run(a: &TourArgs) -> Result<()> {
    let env = load_environment(&a.environment)?;
    let mut raw = a.sim.raw_settings(None)?;
    raw.tour.stops = a.stops;
    raw.tour.drift_translation = a.drift_translation;
    raw.tour.drift_heading_deg = a.drift_heading_deg;
    raw.tour.check().map_err(|error| HarnessError::Settings {
        path: None,
        error: Box::new(error),
    })?;
    let settings = a.sim.settings(None)?;
    let places: Vec<usize> = (0..env.places().len()).collect();
    let tour = simulate_tour(
        &env,
        &settings,
        &raw.tour,
        &places,
        a.sim.seed,
        LEARNING_TOUR,
    )?;
    write_atomic(&a.output, tour_csv(&env, &tour, &raw.tour).as_bytes())?;
    eprintln!(
        "{} stops written to {}",
        tour.stops.len(),
        a.output.display()
    );
    Ok(())
}
