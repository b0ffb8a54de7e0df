//! `placelearn learn`: unsupervised place learning on a simulated tour of an environment or on a
//! recorded tour (readings CSV with odometry columns) — writes the topological map as node-link
//! JSON, the learned library, the tour as CSV and the map over the floor plan when asked, and
//! prints the evaluation against the true places when they are known.

use crate::commands::train::recorded_grid;
use crate::place_lookup::place_indices;
use crate::sim_args::SimArgs;
use anyhow::{Result, bail};
use clap::Args;
use placelearn_grid::{EvidenceGrid, Point2};
use placelearn_harness::figures::render_learned_map;
use placelearn_harness::{
    HarnessError,
    figures::map_layout,
    files::{load_environment, map_json, read_recorded_tour, write_atomic},
    protocol::{adjusted_rand_index, purity},
    simulate::{recorded_tour_text, simulate_tour},
    study::{LEARNING_TOUR, TEST_TOUR, learn_stops, learn_tour, second_tour_accuracy},
};
use placelearn_learner::{PlaceLibrary, StopOutcome, UnsupervisedLearner, dead_reckoned_places};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Options of `learn`.
#[derive(Debug, Args)]
pub struct LearnArgs {
    /// What to learn from: an environment to tour (a TOML file or a bare ROS map_server map,
    /// .yaml), or a recorded tour (.csv): the recorded-readings columns
    /// case_id,scan_id,x_m,y_m,heading_deg,sensor,range_m,place plus odometry_dx_m,odometry_dy_m
    /// on every row, one case per stop in tour order (docs/recorded-tour.md); its place column,
    /// when every stop has one, is the truth the learning is evaluated against
    pub input: PathBuf,
    /// Stops of each simulated tour, 1 to 100000
    #[arg(long, default_value_t = 24)]
    pub stops: usize,
    /// Places the simulated tours visit, comma-separated [default: every place of the
    /// environment]
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    pub places: Vec<String>,
    /// A stop whose best match has a normalised score below this starts a new place, −2 to 2
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub threshold: f64,
    /// Simulated odometry translation error per axis as a fraction of the path length, 0 to 1
    #[arg(long, default_value_t = 0.05)]
    pub drift_translation: f64,
    /// Simulated odometry heading error per leg, degrees, 0 to 90
    #[arg(long, default_value_t = 2.0)]
    pub drift_heading_deg: f64,
    /// Use the map's expectations (expected successors first, narrowed window)
    #[arg(long)]
    pub expectations: bool,
    /// Write the learned library here (the format `train` writes; places named place-0,
    /// place-1, … in the order found, each case at its stop's first scan position)
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Write the learned map here as networkx node-link JSON; each node's x_m, y_m is the
    /// place's position as the learner estimates it (its stops dead-reckoned from the first
    /// stop by the odometry alone, averaged)
    #[arg(long, value_name = "FILE")]
    pub map: Option<PathBuf>,
    /// Write the simulated learning tour here as a recorded tour (the file `placelearn tour -o`
    /// writes and `placelearn learn` reads; docs/recorded-tour.md)
    #[arg(long, value_name = "FILE")]
    pub tour: Option<PathBuf>,
    /// Draw the learned map over the floor plan here (PNG or SVG by extension; simulated tours):
    /// each learned place at the mean true position of its stops, each edge with its count
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub sim: SimArgs,
}

/// A learned tour: the learner, each stop's outcome, its grid and first scan position, the
/// odometry that reached it, and the learning's wall time.
struct Learned<'a> {
    learner: UnsupervisedLearner,
    outcomes: Vec<StopOutcome>,
    stops: Vec<(&'a EvidenceGrid, Point2)>,
    odometry: Vec<(f64, f64)>,
    time: Duration,
}

impl Learned<'_> {
    fn places(&self) -> Vec<usize> {
        self.outcomes.iter().map(|o| o.place).collect()
    }

    /// Each learned place's position as the learner estimates it: its stops dead-reckoned from
    /// the first stop's position by the odometry alone.
    fn positions(&self) -> Vec<Option<(f64, f64)>> {
        let start = self.stops.first().map_or((0.0, 0.0), |s| (s.1.x, s.1.y));
        dead_reckoned_places(start, &self.places(), &self.odometry)
    }
}

/// Runs `learn`.
pub fn run(a: &LearnArgs) -> Result<()> {
    if a.input.extension().is_some_and(|e| e == "csv") {
        learn_recorded(a)
    } else {
        learn_simulated(a)
    }
}

/// Learns on a simulated tour of the environment `a.input`, evaluated on a second tour.
fn learn_simulated(a: &LearnArgs) -> Result<()> {
    let env = load_environment(&a.input)?;
    let mut raw = a.sim.raw_settings(None)?;
    // The protocol table (labelled datasets) is unused here; its places are every place so
    // that it checks. The tours visit `places`.
    let places = place_indices(&env, &a.input, &a.places)?;
    raw.protocol.places = env.places().iter().map(|p| p.name.clone()).collect();
    raw.tour.stops = a.stops;
    raw.tour.drift_translation = a.drift_translation;
    raw.tour.drift_heading_deg = a.drift_heading_deg;
    raw.unsupervised.threshold = a.threshold;
    let settings = raw.check_in(&env).map_err(|error| HarnessError::Settings {
        path: a.sim.settings.clone(),
        error: Box::new(error),
    })?;
    let tour = |index| simulate_tour(&env, &settings, settings.tour(), &places, a.sim.seed, index);
    let (learning, test) = (tour(LEARNING_TOUR)?, tour(TEST_TOUR)?);
    let start = Instant::now();
    let (learner, outcomes) = learn_tour(&settings, &learning, a.expectations)?;
    let learned = Learned {
        learner,
        outcomes,
        stops: learning
            .stops
            .iter()
            .map(|s| (&s.grid, s.position()))
            .collect(),
        odometry: learning.odometry(settings.tour()),
        time: start.elapsed(),
    };
    write_outputs(a, &settings, &learned)?;
    if let Some(path) = &a.plot {
        let stops: Vec<_> = learned
            .places()
            .into_iter()
            .zip(&learning.stops)
            .map(|(place, stop)| (place, stop.position()))
            .collect();
        let title = format!(
            "Map learned on a tour of {} stops (threshold {}{})",
            stops.len(),
            a.threshold,
            if a.expectations {
                ", with expectations"
            } else {
                ""
            }
        );
        render_learned_map(
            &env,
            &map_layout(learned.learner.map(), &stops),
            &title,
            path,
        )?;
    }
    if let Some(path) = &a.tour {
        let text = recorded_tour_text(&env, &settings, &learning, settings.tour());
        write_atomic(path, text.as_bytes())?;
    }
    let truth = learning.true_places();
    print_evaluation(&learned, Some(&truth));
    println!(
        "second-tour accuracy: {:.3}",
        second_tour_accuracy(&learned.learner, &learned.places(), &truth, &test)?
    );
    print_cost(a, &learned);
    Ok(())
}

/// Learns on the recorded tour `a.input`; evaluated when every stop has a place label.
fn learn_recorded(a: &LearnArgs) -> Result<()> {
    for (given, flag) in [(&a.plot, "--plot"), (&a.tour, "--tour")] {
        if given.is_some() {
            bail!(
                "{flag} needs a simulated tour (an environment file), not the recorded tour {}",
                a.input.display()
            );
        }
    }
    if !a.places.is_empty() {
        bail!(
            "--places chooses the places of a simulated tour (an environment file); the recorded tour {} visits the places it recorded",
            a.input.display()
        );
    }
    let mut raw = a.sim.raw_settings(None)?;
    raw.unsupervised.threshold = a.threshold;
    let settings = a.sim.settings(None)?;
    raw.unsupervised
        .check()
        .map_err(|error| HarnessError::Settings {
            path: a.sim.settings.clone(),
            error: Box::new(error),
        })?;
    let recorded = read_recorded_tour(&a.input, settings.robot(), settings.sonar())?;
    let grids = recorded
        .iter()
        .map(|stop| recorded_grid(&a.input, &settings, &stop.case))
        .collect::<Result<Vec<_>>>()?;
    let start = Instant::now();
    let odometry = recorded.iter().map(|s| s.odometry_m);
    let (learner, outcomes) = learn_stops(
        &settings,
        &raw.unsupervised,
        grids.iter().zip(odometry),
        a.expectations,
    )?;
    let learned = Learned {
        learner,
        outcomes,
        stops: grids
            .iter()
            .zip(&recorded)
            .map(|(g, s)| (g, s.case.first_position))
            .collect(),
        odometry: recorded.iter().map(|s| s.odometry_m).collect(),
        time: start.elapsed(),
    };
    write_outputs(a, &settings, &learned)?;
    // The truth, when every stop has a label: each distinct label a true place.
    let mut names: Vec<&str> = Vec::new();
    let truth: Option<Vec<usize>> = recorded
        .iter()
        .map(|s| {
            let name = s.case.place.as_deref()?;
            Some(names.iter().position(|&n| n == name).unwrap_or_else(|| {
                names.push(name);
                names.len() - 1
            }))
        })
        .collect();
    if truth.is_none() {
        println!(
            "not evaluated: not every stop of {} has a place label",
            a.input.display()
        );
    }
    print_evaluation(&learned, truth.as_deref());
    print_cost(a, &learned);
    Ok(())
}

/// Writes the map JSON and the learned library when asked.
fn write_outputs(
    a: &LearnArgs,
    settings: &placelearn_harness::settings::SimulationSettings,
    learned: &Learned,
) -> Result<()> {
    if let Some(path) = &a.map {
        let text = map_json(learned.learner.map(), &learned.positions());
        write_atomic(path, text.as_bytes())?;
    }
    if let Some(path) = &a.output {
        let mut library = PlaceLibrary::new(settings.metric(), settings.window())?;
        for (o, &(grid, position)) in learned.outcomes.iter().zip(&learned.stops) {
            library.add(format!("place-{}", o.place), position, grid.clone())?;
        }
        write_atomic(path, &library.to_bytes())?;
    }
    Ok(())
}

/// Prints the places found and, with the true places, purity and the adjusted Rand index.
fn print_evaluation(learned: &Learned, truth: Option<&[usize]>) {
    let Some(truth) = truth else {
        println!("places found: {}", learned.learner.places());
        return;
    };
    let mut true_places = truth.to_vec();
    true_places.sort_unstable();
    true_places.dedup();
    println!(
        "places found: {} (true places visited: {})",
        learned.learner.places(),
        true_places.len()
    );
    println!("purity: {:.3}", purity(&learned.places(), truth));
    println!(
        "adjusted Rand index: {:.3}",
        adjusted_rand_index(&learned.places(), truth)
    );
}

/// Prints registrations and wall time per stop.
fn print_cost(a: &LearnArgs, learned: &Learned) {
    let stops = learned.outcomes.len().max(1) as f64;
    let registrations: usize = learned.outcomes.iter().map(|o| o.registrations).sum();
    println!(
        "registrations per stop: {:.2}{}",
        registrations as f64 / stops,
        if a.expectations {
            " (with expectations)"
        } else {
            ""
        }
    );
    println!(
        "wall time per stop: {:.2} ms (learning only: the grids were made before)",
        learned.time.as_secs_f64() * 1e3 / stops
    );
}
