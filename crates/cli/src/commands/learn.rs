//! `placelearn learn`: unsupervised place learning on a simulated tour of an environment —
//! writes the topological map as node-link JSON (and the tour as CSV), prints the evaluation
//! against the hidden true places and a second tour.

use crate::sim_args::SimArgs;
use anyhow::Result;
use clap::Args;
use placelearn_harness::{
    HarnessError, LEARNING_TOUR, TEST_TOUR, adjusted_rand_index, learn_tour, load_environment,
    map_json, purity, second_tour_accuracy, simulate_tour, tour_csv, write_atomic,
};
use std::path::PathBuf;

/// Options of `learn`.
#[derive(Debug, Args)]
pub struct LearnArgs {
    /// Environment to tour: a TOML file or a bare ROS map_server map (.yaml)
    pub environment: PathBuf,
    /// Stops of each tour, 1 to 100000
    #[arg(long, default_value_t = 24)]
    pub stops: usize,
    /// A stop whose best match has a normalised score below this starts a new place, −2 to 2
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub threshold: f64,
    /// Odometry translation error per axis as a fraction of the path length, 0 to 1
    #[arg(long, default_value_t = 0.05)]
    pub drift_translation: f64,
    /// Odometry heading error per leg, degrees, 0 to 90
    #[arg(long, default_value_t = 2.0)]
    pub drift_heading_deg: f64,
    /// Use the map's expectations (expected successors first, narrowed window)
    #[arg(long)]
    pub expectations: bool,
    /// Write the learned map here as networkx node-link JSON
    #[arg(long, value_name = "FILE")]
    pub map: Option<PathBuf>,
    /// Write the learning tour here as CSV (stop, true place and pose, path length, odometry)
    #[arg(long, value_name = "FILE")]
    pub tour: Option<PathBuf>,
    #[command(flatten)]
    pub sim: SimArgs,
}

/// Runs `learn`.
pub fn run(a: &LearnArgs) -> Result<()> {
    let env = load_environment(&a.environment)?;
    let mut raw = a.sim.raw_settings(None)?;
    raw.protocol.places = env.places().iter().map(|p| p.name.clone()).collect();
    raw.tour.stops = a.stops;
    raw.tour.drift_translation = a.drift_translation;
    raw.tour.drift_heading_deg = a.drift_heading_deg;
    raw.unsupervised.threshold = a.threshold;
    let settings = raw.check_in(&env).map_err(|error| HarnessError::Settings {
        path: a.sim.settings.clone(),
        error: Box::new(error),
    })?;
    let places: Vec<usize> = (0..env.places().len()).collect();
    let tour = |index| simulate_tour(&env, &settings, settings.tour(), &places, a.sim.seed, index);
    let (learning, test) = (tour(LEARNING_TOUR)?, tour(TEST_TOUR)?);
    let (learner, outcomes) = learn_tour(&settings, &learning, a.expectations)?;
    let learned: Vec<usize> = outcomes.iter().map(|o| o.place).collect();
    let truth = learning.true_places();
    let mut true_places = truth.clone();
    true_places.sort_unstable();
    true_places.dedup();
    let registrations: usize = outcomes.iter().map(|o| o.registrations).sum();
    if let Some(path) = &a.map {
        write_atomic(path, map_json(learner.map()).as_bytes())?;
    }
    if let Some(path) = &a.tour {
        write_atomic(path, tour_csv(&env, &learning, settings.tour()).as_bytes())?;
    }
    println!(
        "places found: {} (true places visited: {})",
        learner.places(),
        true_places.len()
    );
    println!("purity: {:.3}", purity(&learned, &truth));
    println!(
        "adjusted Rand index: {:.3}",
        adjusted_rand_index(&learned, &truth)
    );
    println!(
        "second-tour accuracy: {:.3}",
        second_tour_accuracy(&learner, &learned, &truth, &test)?
    );
    println!(
        "registrations per stop: {:.2}{}",
        registrations as f64 / outcomes.len() as f64,
        if a.expectations {
            " (with expectations)"
        } else {
            ""
        }
    );
    Ok(())
}
