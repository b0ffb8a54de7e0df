//! `placelearn train`: build a place library from simulated labelled grids or recorded readings.

use crate::common::{SimArgs, StrategyArg, with_env_places};
use anyhow::{Context, Result, bail};
use clap::Args;
use placelearn_grid::{EvidenceGrid, Point2, build_grid};
use placelearn_harness::HarnessError;
use placelearn_harness::atomic_file::write_atomic;
use placelearn_harness::dataset::simulate_grid;
use placelearn_harness::environment_file::load_environment;
use placelearn_harness::readings_csv::{RecordedCase, read_readings};
use placelearn_harness::settings::Settings;
use placelearn_learner::PlaceLibrary;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Options of `train`.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// Environment file (TOML) to simulate training grids in (not with --readings)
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
    #[command(flatten)]
    pub sim: SimArgs,
}

/// The evidence grid of a recorded case, with the settings' grid and sensor model.
pub fn recorded_grid(path: &Path, s: &Settings, case: &RecordedCase) -> Result<EvidenceGrid> {
    build_grid(
        s.grid.geometry(),
        s.grid.clamp_log_odds,
        &s.sensor_model,
        case.first_position,
        &case.readings,
    )
    .map_err(HarnessError::from)
    .with_context(|| format!("{}:{}: case_id {}", path.display(), case.line, case.case_id))
}

/// Runs `train`.
pub fn run(args: &TrainArgs) -> Result<()> {
    let settings = args.sim.settings(args.strategy)?;
    let geometry = settings.grid.geometry();
    let mut library = PlaceLibrary::new(
        settings.learner.metric(),
        settings.learner.window(&geometry),
    )?;
    let cases: Vec<(String, Point2, EvidenceGrid)> =
        match (&args.readings, &args.environment) {
            (Some(csv), _) => {
                let recorded = read_readings(csv, &settings.robot, &settings.sonar)?;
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
                    Ok((place, case.first_position, recorded_grid(csv, &settings, case)?))
                })
                .collect::<Result<_>>()?
            }
            (None, Some(env_path)) => {
                if !(1..=10_000).contains(&args.cases_per_place) {
                    bail!(
                        "invalid --cases-per-place {}: allowed range is 1 to 10000",
                        args.cases_per_place
                    );
                }
                let env = load_environment(env_path)?;
                let s = with_env_places(&env, &settings);
                let places: Vec<usize> = if args.places.is_empty() {
                    (0..env.places().len()).collect()
                } else {
                    let mut idx = Vec::new();
                    for name in &args.places {
                        env.place(name)?;
                        idx.push(
                            s.protocol
                                .places
                                .iter()
                                .position(|p| p == name)
                                .unwrap_or(0),
                        );
                    }
                    idx
                };
                if places.is_empty() {
                    bail!(
                        "{}: the environment has no places to train on",
                        env_path.display()
                    );
                }
                let jobs: Vec<(usize, usize)> = places
                    .iter()
                    .flat_map(|&p| (0..args.cases_per_place).map(move |i| (p, i)))
                    .collect();
                jobs.par_iter()
                    .map(|&(p, i)| {
                        let g = simulate_grid(&env, &s, args.sim.seed, p, i)?;
                        Ok((s.protocol.places[p].clone(), g.position, g.grid))
                    })
                    .collect::<Result<_>>()?
            }
            (None, None) => bail!("give an environment file to simulate in, or --readings CSV"),
        };
    for (place, position, grid) in cases {
        library.add(place, position, grid)?;
    }
    write_atomic(&args.output, &library.to_bytes())?;
    println!(
        "stored {} cases of {} places ({}) in {}",
        library.len(),
        library.place_names().len(),
        library.place_names().join(", "),
        args.output.display()
    );
    Ok(())
}
