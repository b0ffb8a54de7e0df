//! `placelearn recognize`: recognise the place of a grid, of recorded readings or of a simulated
//! grid with a saved library.

use crate::commands::train::recorded_grid;
use crate::sim_args::{SimArgs, StrategyArg};
use crate::site::{SiteArgs, simulate_site};
use anyhow::{Context, Result, bail};
use clap::Args;
use placelearn_grid::export::parse_pgm;
use placelearn_grid::{EvidenceGrid, Point2, log_odds_from_probability};
use placelearn_harness::files::readings_csv::read_readings;
use placelearn_harness::{
    HarnessError,
    files::load_environment,
    protocol::heading_error_deg,
    settings::{Settings, SimulationSettings},
};
use placelearn_learner::{DEFAULT_PRIOR_PLACES, Decider, PlaceLibrary, Recognition, TwoLevelMode};
use std::path::{Path, PathBuf};

/// Options of `recognize`.
#[derive(Debug, Args)]
#[command(group = clap::ArgGroup::new("input").required(true).args(["readings", "pgm", "environment"]))]
pub struct RecognizeArgs {
    /// Library file written by `placelearn train` (not with --method)
    #[arg(required_unless_present = "method", conflicts_with = "method")]
    pub library: Option<PathBuf>,
    /// Instead of a library file: learn this place-recognition method, with its default
    /// parameters, from --train-readings, then recognise each case of --readings. Kinds:
    /// evidence-grid, elden, elden-nearest, scan-context, fft-correlation
    #[arg(long, value_name = "KIND", requires_all = ["train_readings", "readings"])]
    pub method: Option<String>,
    /// With --method: the labelled recorded readings (CSV) the method learns from
    #[arg(long, value_name = "CSV", requires = "method")]
    pub train_readings: Option<PathBuf>,
    /// Recognise each case of these recorded readings (CSV; a place label, if present, is
    /// reported as the truth)
    #[arg(long, value_name = "CSV")]
    pub readings: Option<PathBuf>,
    /// Recognise this grid image written by `placelearn grid` (its .yaml beside it gives the cell
    /// size and position; without it the library's cell size and a centre at (0, 0) are assumed)
    #[arg(long, value_name = "FILE.pgm")]
    pub pgm: Option<PathBuf>,
    /// Simulate a new grid in this environment (a TOML file or a map_server .yaml) at the pose
    /// of --x/--y or --place
    #[arg(long, value_name = "FILE")]
    pub environment: Option<PathBuf>,
    #[command(flatten)]
    pub site: SiteArgs,
    /// Sensing strategy of a simulated grid [default: one, or the settings file's]
    #[arg(long, value_enum)]
    pub strategy: Option<StrategyArg>,
    #[command(flatten)]
    pub sim: SimArgs,
    /// Also search rotations of the grid up to this many degrees either way, and print the
    /// heading correction (overrides learner.rotation_window_deg) [default: 0, no rotation]
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub rotation_window_deg: Option<f64>,
    /// Spacing of the rotations searched, degrees (overrides learner.rotation_step_deg)
    /// [default: 1]
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub rotation_step_deg: Option<f64>,
    /// Recognise with the library's generalised grids too (a library trained with
    /// `--two-level`; docs/DECISIONS.md §14): as an extra case, as a prior keeping the cases of
    /// the best --prior-places places, or as attention
    #[arg(long, value_enum, value_name = "MODE")]
    pub two_level: Option<TwoLevelArg>,
    /// Places whose cases compete under --two-level prior, 1 to 10000
    #[arg(long, value_name = "N", default_value_t = DEFAULT_PRIOR_PLACES, requires = "two_level")]
    pub prior_places: usize,
}

/// A use of the generalised grids (`--two-level`).
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum TwoLevelArg {
    /// Each place's generalised grid is one more case of its place
    ExtraCase,
    /// The generalised grids rank the places; only the best places' cases compete
    Prior,
    /// Each case's cells are weighted by its place's generalised grid's certainty
    Attention,
    /// Only the generalised grids compete, one per place
    GeneralisedOnly,
}

impl From<TwoLevelArg> for TwoLevelMode {
    fn from(a: TwoLevelArg) -> Self {
        match a {
            TwoLevelArg::ExtraCase => TwoLevelMode::ExtraCase,
            TwoLevelArg::Prior => TwoLevelMode::Prior,
            TwoLevelArg::Attention => TwoLevelMode::Attention,
            TwoLevelArg::GeneralisedOnly => TwoLevelMode::GeneralisedOnly,
        }
    }
}

/// One answer of the library: the recognition, and the heading correction when rotations
/// were searched.
struct Answer {
    recognition: Recognition,
    heading_correction_deg: Option<f64>,
    /// Which level decided, in a library with two levels.
    level: Option<String>,
}

fn line(a: &Answer) -> String {
    let r = &a.recognition;
    let heading = a
        .heading_correction_deg
        .map(|h| format!("  heading correction {h:+.1}°"))
        .unwrap_or_default();
    let level = a
        .level
        .as_ref()
        .map(|l| format!("  decided by {l}"))
        .unwrap_or_default();
    format!(
        "place {}  score {:.3}  position ({:.3}, {:.3}) m{heading}  case {}{level}",
        r.place, r.score, r.estimated_position.x, r.estimated_position.y, r.case_index
    )
}

/// The warning when the true place `truth` is not one of the library's places: no answer can be
/// right, and the position error measures the distance to another place. `None` when it is.
fn truth_not_in_library(library: &PlaceLibrary, truth: &str) -> Option<String> {
    let names = library.place_names();
    if names.contains(&truth) {
        return None;
    }
    Some(format!(
        "the true place {truth} is not in the library (its {} place(s): {}): no answer can be right, and the position error is the distance to a case of another place",
        names.len(),
        names.join(", ")
    ))
}

/// The raw settings with the rotation flags applied.
fn with_rotation_flags(mut s: Settings, args: &RecognizeArgs) -> Settings {
    if let Some(w) = args.rotation_window_deg {
        s.learner.rotation_window_deg = w;
    }
    if let Some(d) = args.rotation_step_deg {
        s.learner.rotation_step_deg = d;
    }
    s
}

/// Which level decided a recognition of a library with two levels, in words.
fn level_words(library: &PlaceLibrary, decider: Decider) -> String {
    match decider {
        Decider::Case(i) => format!("case {i}"),
        Decider::Generalised(p) => {
            format!("the generalised grid of {}", library.generalised()[p].place)
        }
    }
}

/// Recognises `grid` with `library`: with its generalised grids by `two_level` (mode and
/// prior places), or over the settings' rotations when they search any, or by nearest case.
fn recognise(
    library: &PlaceLibrary,
    settings: &SimulationSettings,
    two_level: Option<(TwoLevelMode, usize)>,
    grid: &EvidenceGrid,
) -> Result<Answer, placelearn_learner::LearnerError> {
    let rotations = settings.rotations();
    if let Some((mode, prior_places)) = two_level {
        let r = library.recognize_two_level(grid, mode, prior_places)?;
        return Ok(Answer {
            level: Some(level_words(library, r.decider)),
            recognition: r.recognition,
            heading_correction_deg: None,
        });
    }
    let level = library
        .has_two_levels()
        .then(|| "a case (cases only: --two-level MODE uses the generalised grids)".to_string());
    if rotations.is_off() {
        return Ok(Answer {
            recognition: library.recognize(grid)?,
            heading_correction_deg: None,
            level,
        });
    }
    let r = library.recognize_rotated(grid, &rotations)?;
    Ok(Answer {
        level,
        heading_correction_deg: Some(r.heading_correction_deg),
        recognition: Recognition {
            place: r.place,
            score: r.score,
            case_index: r.case_index,
            registration: r.registration.registration,
            estimated_position: r.estimated_position,
        },
    })
}

/// A grid from a PGM image and its map_server YAML, for a library's geometry and clamp.
fn pgm_grid(path: &Path, library: &PlaceLibrary, clamp: f32) -> Result<EvidenceGrid> {
    let bytes = std::fs::read(path).map_err(|e| HarnessError::io(path, e))?;
    let image = parse_pgm(&bytes)
        .map_err(HarnessError::from)
        .with_context(|| path.display().to_string())?;
    let mut geometry = library.geometry().context("the library has no cases")?;
    (geometry.rows, geometry.cols) = (image.height, image.width);
    let mut origin = None;
    let yaml = path.with_extension("yaml");
    if let Ok(text) = std::fs::read_to_string(&yaml) {
        for l in text.lines() {
            if let Some(v) = l.strip_prefix("resolution:") {
                geometry.cell_m = v
                    .trim()
                    .parse()
                    .with_context(|| format!("{}: bad resolution {v:?}", yaml.display()))?;
            } else if let Some(v) = l.strip_prefix("origin:") {
                let v: Vec<f64> = v
                    .trim()
                    .trim_matches(['[', ']'])
                    .split(',')
                    .filter_map(|s| s.trim().parse().ok())
                    .collect();
                let [x, y, ..] = v[..] else {
                    bail!("{}: bad origin {l:?}: expected [x, y, yaw]", yaml.display());
                };
                origin = Some(Point2::new(x, y));
            }
        }
    }
    let centre = origin.map_or(Point2::new(0.0, 0.0), |o| {
        Point2::new(
            o.x + geometry.cols as f64 * geometry.cell_m / 2.0,
            o.y + geometry.rows as f64 * geometry.cell_m / 2.0,
        )
    });
    let cells = image
        .pixels
        .iter()
        .map(|&g| log_odds_from_probability(1.0 - f64::from(g) / 255.0) as f32)
        .collect();
    Ok(EvidenceGrid::from_log_odds(geometry, centre, clamp, cells).map_err(HarnessError::from)?)
}

/// The settings with the library's grid geometry and clamp, checked.
fn settings_for(library: &PlaceLibrary, mut s: Settings) -> Result<SimulationSettings> {
    if let Some(first) = library.cases().first() {
        let g = first.grid.geometry();
        (s.grid.rows, s.grid.cols, s.grid.cell_m) = (g.rows, g.cols, g.cell_m);
        s.grid.clamp_log_odds = first.grid.clamp_log_odds();
    }
    s.check_simulation().map_err(|error| {
        HarnessError::Settings {
            path: None,
            error: Box::new(error),
        }
        .into()
    })
}

/// The `--two-level` mode and prior places, checked: not with a rotation search (generalised
/// grids are translation-only), and `--prior-places` in range.
fn two_level_of(
    args: &RecognizeArgs,
    settings: &SimulationSettings,
) -> Result<Option<(TwoLevelMode, usize)>> {
    let Some(mode) = args.two_level else {
        return Ok(None);
    };
    let max = placelearn_harness::settings::MAX_PRIOR_PLACES;
    if !(1..=max).contains(&args.prior_places) {
        bail!(
            "invalid --prior-places {}: allowed range is 1 to {max}",
            args.prior_places
        );
    }
    if !settings.rotations().is_off() {
        bail!(
            "--two-level searches no rotation (generalised grids are translation-only): leave out --rotation-window-deg and learner.rotation_window_deg"
        );
    }
    Ok(Some((mode.into(), args.prior_places)))
}

/// Runs `recognize`.
pub fn run(args: &RecognizeArgs) -> Result<()> {
    let site_given = args.site.place.is_some() || args.site.x.is_some();
    if site_given && args.environment.is_none() {
        bail!("--x/--y and --place simulate a grid: they need --environment FILE");
    }
    // Checked here for the flags' errors, then again with the library's grid.
    let checked = args.sim.settings(args.strategy)?;
    if let (Some(kind), Some(train), Some(test)) =
        (&args.method, &args.train_readings, &args.readings)
    {
        return crate::commands::recognize_method::run(kind, train, test, &checked);
    }
    let Some(library_path) = &args.library else {
        bail!("give a library file, or --method KIND with --train-readings and --readings");
    };
    let raw = with_rotation_flags(args.sim.raw_settings(args.strategy)?, args);
    raw.check_simulation()
        .map_err(|error| HarnessError::Settings {
            path: args.sim.settings.clone(),
            error: Box::new(error),
        })?;
    let bytes = std::fs::read(library_path).map_err(|e| HarnessError::io(library_path, e))?;
    let name = library_path.display().to_string();
    let library = PlaceLibrary::from_bytes(&bytes).context(name.clone())?;
    let settings = settings_for(&library, raw)?;
    let two_level = two_level_of(args, &settings)?;
    let recognise =
        |g: &EvidenceGrid| recognise(&library, &settings, two_level, g).context(name.clone());
    if let Some(csv) = &args.readings {
        let cases = read_readings(csv, settings.robot(), settings.sonar())?;
        let (mut right, mut labelled) = (0, 0);
        let mut absent: Vec<&str> = Vec::new();
        for case in &cases {
            let r = recognise(&recorded_grid(csv, &settings, case)?)?;
            let truth = match &case.place {
                Some(p) => {
                    labelled += 1;
                    right += usize::from(*p == r.recognition.place);
                    if truth_not_in_library(&library, p).is_some() && !absent.contains(&p.as_str())
                    {
                        absent.push(p);
                    }
                    format!("  truth {p}")
                }
                None => String::new(),
            };
            println!("case_id {}  {}{truth}", case.case_id, line(&r));
        }
        if labelled > 0 {
            println!("recognised {right} of {labelled} labelled cases");
        }
        if !absent.is_empty() {
            eprintln!(
                "warning: {} labelled place(s) of {} are not in the library ({}; it holds {}): no answer can be right for their cases",
                absent.len(),
                csv.display(),
                absent.join(", "),
                library.place_names().join(", ")
            );
        }
        return Ok(());
    }
    if let Some(pgm) = &args.pgm {
        let clamp = settings.clamp_log_odds();
        println!("{}", line(&recognise(&pgm_grid(pgm, &library, clamp)?)?));
        return Ok(());
    }
    let Some(env_path) = &args.environment else {
        bail!("give --readings CSV, --pgm FILE or --environment FILE with a pose");
    };
    let env = load_environment(env_path)?;
    let site = args.site.resolve(&env, env_path, &settings)?;
    let (grid, plan) = simulate_site(&env, &settings, args.sim.seed, &site)?;
    let a = recognise(&grid)?;
    println!("{}", line(&a));
    let first = plan.positions[0];
    let truth = site.truth(&env, first);
    // The library takes its cases as world-aligned, so the true correction is −e.
    let heading = match a.heading_correction_deg {
        Some(h) if settings.has_heading() => format!(
            "  compass error {:+.1}°  heading error {:.1}°",
            plan.compass_error_deg,
            heading_error_deg(h, 0.0, plan.compass_error_deg)
        ),
        _ if plan.compass_error_deg != 0.0 => {
            format!("  compass error {:+.1}°", plan.compass_error_deg)
        }
        _ => String::new(),
    };
    println!(
        "truth {truth}  position ({:.3}, {:.3}) m  error {:.3} m{heading}",
        first.x,
        first.y,
        first.distance(a.recognition.estimated_position)
    );
    if env.places().iter().any(|p| p.name == truth)
        && let Some(w) = truth_not_in_library(&library, &truth)
    {
        eprintln!("warning: {w}");
    }
    Ok(())
}
