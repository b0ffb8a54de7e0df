//! `placelearn scan`: simulate ring scans at a pose and print or record them as readings CSV.

use crate::sim_args::SimArgs;
use crate::site::{Site, SiteArgs};
use anyhow::{Result, bail};
use clap::Args;
use placelearn_harness::files::readings_csv::{
    ReadingRow, read_rows, readings_csv, write_readings,
};
use placelearn_harness::{HarnessError, files::load_environment};
use std::path::PathBuf;

/// Options of `scan`.
#[derive(Debug, Args)]
pub struct ScanArgs {
    /// Environment: a TOML file (configs/office.toml, one written by `placelearn generate` or
    /// `placelearn places`, or one naming a map), or a bare ROS map_server map
    /// (configs/maps/willow-full-0.10.yaml; its places are found automatically: room-1, …)
    pub environment: PathBuf,
    #[command(flatten)]
    pub site: SiteArgs,
    /// Ring scans to take, 1 to 3600, the turret turned by strategy.turret_step_deg (1°) between
    /// them (45 is the paper's one-position grid)
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub scans: usize,
    /// Write the readings to this CSV file (recorded-readings format) instead of printing them
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Add the readings to the end of the existing --csv file (new scan ids follow its largest)
    #[arg(long, requires = "csv")]
    pub append: bool,
    /// Case id of the readings (all readings of one case build one grid) [default: 0, or one
    /// more than the largest case id of the file with --append]
    #[arg(long, value_name = "ID")]
    pub case_id: Option<u64>,
    /// Place label written with the readings (for training) [default: the --place name, none
    /// for a pose given by --x/--y]
    #[arg(long, value_name = "NAME")]
    pub label: Option<String>,
    #[command(flatten)]
    pub sim: SimArgs,
}

/// Runs `scan`.
pub fn run(args: &ScanArgs) -> Result<()> {
    if !(1..=3600).contains(&args.scans) {
        bail!("invalid --scans {}: allowed range is 1 to 3600", args.scans);
    }
    // The scans of one position: the first position and heading of the site's plan.
    let mut raw = args.sim.raw_settings(None)?;
    raw.strategy.positions = 1;
    raw.strategy.scans_per_position = args.scans;
    let settings = raw
        .check_simulation()
        .map_err(|error| HarnessError::Settings {
            path: args.sim.settings.clone(),
            error: Box::new(error),
        })?;
    let env = load_environment(&args.environment)?;
    let site = args.site.resolve(&env, &args.environment, &settings)?;
    let mut rows = match (&args.csv, args.append) {
        (Some(path), true) if path.exists() => read_rows(path, settings.robot(), settings.sonar())?,
        _ => Vec::new(),
    };
    let case_id = args
        .case_id
        .unwrap_or_else(|| rows.iter().map(|r| r.case_id + 1).max().unwrap_or(0));
    let first_scan = rows.iter().map(|r| r.scan_id + 1).max().unwrap_or(0);
    let label = match (&args.label, &site) {
        (Some(l), _) => Some(l.clone()),
        (None, Site::Place { place, .. }) => Some(env.places()[*place].name.clone()),
        (None, Site::Pose(_)) => None,
    };
    if label.as_deref().is_some_and(|l| l.trim().is_empty()) {
        bail!("invalid --label: a place label must not be empty");
    }
    let (plan, mut noise) = site.plan(&env, &settings, args.sim.seed)?;
    let readings = plan.readings(&env, &settings, &mut noise);
    let sonars = settings.robot().sonar_count;
    for (i, (pose, scan)) in plan
        .poses(&settings)
        .into_iter()
        .zip(readings.chunks(sonars))
        .enumerate()
    {
        rows.extend(scan.iter().enumerate().map(|(sensor, r)| ReadingRow {
            case_id,
            scan_id: first_scan + i as u64,
            pose,
            sensor,
            range_m: r.range_m,
            place: label.clone(),
        }));
    }
    match &args.csv {
        Some(path) => {
            write_readings(path, &rows)?;
            let first = plan.positions[0];
            println!(
                "wrote {} readings ({} scans of case {case_id}) at ({:.3}, {:.3}) m, heading {:.1}° to {}",
                args.scans * sonars,
                args.scans,
                first.x,
                first.y,
                plan.heading_rad.to_degrees(),
                path.display()
            );
        }
        None => print!("{}", readings_csv(&rows)),
    }
    Ok(())
}
