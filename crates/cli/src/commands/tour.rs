//! `placelearn tour`: simulate a tour of an environment and write it as a recorded tour (the
//! readings of every stop with its odometry, the file `placelearn learn` reads), and, when asked,
//! its truth table (one row per stop: true place and pose, path length, odometry).

use crate::place_lookup::place_indices;
use crate::sim_args::SimArgs;
use anyhow::Result;
use clap::Args;
use placelearn_harness::{
    HarnessError,
    files::{load_environment, write_atomic},
    simulate::{recorded_tour_text, simulate_tour, tour_csv},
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
    /// Places to visit, comma-separated [default: every place of the environment]
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    pub places: Vec<String>,
    /// Odometry translation error per axis as a fraction of the path length, 0 to 1
    #[arg(long, default_value_t = 0.05)]
    pub drift_translation: f64,
    /// Odometry heading error per leg, degrees, 0 to 90
    #[arg(long, default_value_t = 2.0)]
    pub drift_heading_deg: f64,
    /// Output: the recorded tour (docs/recorded-tour.md): the readings columns
    /// case_id,scan_id,x_m,y_m,heading_deg,sensor,range_m,place (one case per stop, its place
    /// the true place) plus odometry_dx_m,odometry_dy_m; `placelearn learn` reads it
    #[arg(short, long, value_name = "CSV")]
    pub output: PathBuf,
    /// Also write the tour's truth table here, one row per stop: columns
    /// stop,place,x_m,y_m,heading_deg,path_m,odometry_dx_m,odometry_dy_m (true place and pose of
    /// the first scan, collision-free path length from the previous stop, odometry)
    #[arg(long, value_name = "CSV")]
    pub truth: Option<PathBuf>,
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
    let places = place_indices(&env, &a.environment, &a.places)?;
    let tour = simulate_tour(
        &env,
        &settings,
        &raw.tour,
        &places,
        a.sim.seed,
        LEARNING_TOUR,
    )?;
    write_atomic(
        &a.output,
        recorded_tour_text(&env, &settings, &tour, &raw.tour).as_bytes(),
    )?;
    if let Some(path) = &a.truth {
        write_atomic(path, tour_csv(&env, &tour, &raw.tour).as_bytes())?;
    }
    eprintln!(
        "{} stops written to {} (a recorded tour: placelearn learn {} learns on it){}",
        tour.stops.len(),
        a.output.display(),
        a.output.display(),
        a.truth.as_ref().map_or(String::new(), |t| format!(
            "; truth table in {}",
            t.display()
        ))
    );
    Ok(())
}
