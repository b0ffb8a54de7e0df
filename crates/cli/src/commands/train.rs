//! `placelearn train`: build a place library from simulated labelled grids or recorded readings.

use crate::place_lookup::place_indices;
use crate::sim_args::{SimArgs, StrategyArg};
use anyhow::{Context, Result, bail};
use clap::Args;
use placelearn_grid::{EvidenceGrid, Point2};
use placelearn_harness::files::readings_csv::{RecordedCase, read_readings};
use placelearn_harness::{
    HarnessError,
    files::{load_environment, write_atomic},
    settings::SimulationSettings,
    simulate::simulate_grid,
};
use placelearn_learner::PlaceLibrary;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Options of `train`.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// Environment to simulate training grids in (not with --readings): a TOML file or a bare
    /// ROS map_server map (.yaml; its places are found automatically: room-1, …)
    #[arg(required_unless_present = "readings", conflicts_with = "readings")]
    pub environment: Option<PathBuf>,
    /// Train from recorded readings instead: a CSV file in the recorded-readings format
    /// (columns case_id,scan_id,x_m,y_m,heading_deg,sensor,range_m,place); every case needs a place
    #[arg(long, value_name = "CSV")]
    pub readings: Option<PathBuf>,
    /// Output library file
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// Places to simulate, comma-separated [default: every place of the environment]
    #[arg(
        long,
        value_name = "NAMES",
        value_delimiter = ',',
        conflicts_with = "readings"
    )]
    pub places: Vec<String>,
    /// Simulated grids (cases) per place, 1 to 10000 (grid i of a place is the experiments'
    /// grid i for the same seed and settings)
    #[arg(
        long,
        default_value_t = 6,
        value_name = "N",
        conflicts_with = "readings"
    )]
    pub cases_per_place: usize,
    /// Sensing strategy [default: one, or the settings file's strategy.positions]
    #[arg(long, value_enum)]
    pub strategy: Option<StrategyArg>,
    /// Also store each place's generalised grid (its cases registered into its first case's
    /// frame, log-odds averaged; docs/DECISIONS.md §14), for `recognize --two-level MODE`
    #[arg(long)]
    pub two_level: bool,
    #[command(flatten)]
    pub sim: SimArgs,
}

/// The evidence grid of a recorded case, with the settings' grid and sensor model.
pub fn recorded_grid(
    path: &Path,
    s: &SimulationSettings,
    case: &RecordedCase,
) -> Result<EvidenceGrid> {
    s.build_grid(case.first_position, &case.readings)
        .map_err(HarnessError::from)
        .with_context(|| format!("{}:{}: case_id {}", path.display(), case.line, case.case_id))
}

/// Simulated training cases: `per_place` grids of each named place (every place when `names` is
/// empty), grid `i` of a place being the experiments' grid `i` for the same seed and settings.
fn simulated_cases(
    env_path: &Path,
    names: &[String],
    per_place: usize,
    settings: &SimulationSettings,
    seed: u64,
) -> Result<Vec<(String, Point2, EvidenceGrid)>> {
    if !(1..=10_000).contains(&per_place) {
        bail!("invalid --cases-per-place {per_place}: allowed range is 1 to 10000");
    }
    let env = load_environment(env_path)?;
    let places = place_indices(&env, env_path, names)?;
    if places.is_empty() {
        bail!(
            "{}: the environment has no places to train on",
            env_path.display()
        );
    }
    let jobs: Vec<(usize, usize)> = places
        .iter()
        .flat_map(|&p| (0..per_place).map(move |i| (p, i)))
        .collect();
    jobs.par_iter()
        .map(|&(p, i)| {
            let (plan, grid) = simulate_grid(&env, settings, seed, p, i)?;
            Ok((env.places()[p].name.clone(), plan.positions[0], grid))
        })
        .collect()
}

/// Training cases from recorded readings; every case needs a place label.
fn recorded_cases(
    csv: &Path,
    settings: &SimulationSettings,
) -> Result<Vec<(String, Point2, EvidenceGrid)>> {
    let recorded = read_readings(csv, settings.robot(), settings.sonar())?;
    recorded
        .par_iter()
        .map(|case| {
            let Some(place) = case.place.clone() else {
                bail!(
                    "{}:{}: case_id {} has no place label; training needs the place column",
                    csv.display(),
                    case.line,
                    case.case_id
                );
            };
            Ok((
                place,
                case.first_position,
                recorded_grid(csv, settings, case)?,
            ))
        })
        .collect()
}

/// Runs `train`.
pub fn run(args: &TrainArgs) -> Result<()> {
    let settings = args.sim.settings(args.strategy)?;
    let mut library = PlaceLibrary::new(settings.metric(), settings.window())?;
    let cases = match (&args.readings, &args.environment) {
        (Some(csv), _) => recorded_cases(csv, &settings)?,
        (None, Some(env_path)) => simulated_cases(
            env_path,
            &args.places,
            args.cases_per_place,
            &settings,
            args.sim.seed,
        )?,
        (None, None) => bail!("give an environment file to simulate in, or --readings CSV"),
    };
    for (place, position, grid) in cases {
        library.add(place, position, grid)?;
    }
    if args.two_level {
        library.build_generalised()?;
    }
    write_atomic(&args.output, &library.to_bytes())?;
    println!(
        "stored {} cases of {} places ({}){} in {}",
        library.len(),
        library.place_names().len(),
        library.place_names().join(", "),
        if library.has_two_levels() {
            " and a generalised grid per place"
        } else {
            ""
        },
        args.output.display()
    );
    Ok(())
}
