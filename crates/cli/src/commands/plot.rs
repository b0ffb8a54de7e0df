//! `placelearn plot`: draw the learning curves of a results CSV, any measure it has.

use anyhow::{Result, bail};
use clap::Args;
use placelearn_harness::figures::plot_csv;
use placelearn_harness::protocol::{Measure, StudyTable};
use std::path::PathBuf;

/// Options of `plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Results CSV written by `placelearn run`
    /// (`study,<sweep keys>,dataset,n_train,measure,n,mean,ci95,seed`; `n` is the number of
    /// values each mean pools)
    pub csv: PathBuf,
    /// Output image; PNG or SVG by its extension
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// Measure on the y axis, any name of the CSV's measure column (accuracy,
    /// position_error_m, accuracy_area, heading_error_deg, ari, purity, places_found, …); one
    /// line per condition, with 95% confidence intervals
    #[arg(long, default_value = "accuracy")]
    pub measure: String,
}

/// Runs `plot`.
pub fn run(args: &PlotArgs) -> Result<()> {
    let table = StudyTable::read(&args.csv)?;
    let mut present: Vec<Measure> = Vec::new();
    for row in table.conditions.iter().flat_map(|c| &c.rows) {
        if !present.contains(&row.measure) {
            present.push(row.measure);
        }
    }
    let names = || {
        present
            .iter()
            .map(|m| m.name())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some(measure) = Measure::from_name(&args.measure) else {
        bail!(
            "invalid --measure {:?}: {} has the measures {}",
            args.measure,
            args.csv.display(),
            names()
        );
    };
    if !present.contains(&measure) {
        bail!(
            "{} has no rows of measure {:?}; it has {}",
            args.csv.display(),
            args.measure,
            names()
        );
    }
    plot_csv(&args.csv, &args.output, measure)?;
    println!("wrote {}", args.output.display());
    Ok(())
}
