//! `placelearn plot`: draw the learning curves of a results CSV.

use anyhow::Result;
use clap::{Args, ValueEnum};
use placelearn_harness::figures::plot_csv;
use placelearn_harness::protocol::Measure;
use std::path::PathBuf;

/// The measure to plot, as a flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MeasureArg {
    /// Fraction of test grids recognised as their true place
    #[value(name = "accuracy")]
    Accuracy,
    /// Distance between the true and the estimated position, metres
    #[value(name = "position_error_m")]
    PositionErrorM,
}

/// Options of `plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Results CSV written by `placelearn run` (`study,<sweep keys>,n_train,measure,runs,mean,ci95,seed`)
    pub csv: PathBuf,
    /// Output image; PNG or SVG by its extension
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// Measure on the y axis; one line per condition, with 95% confidence intervals
    #[arg(long, value_enum, default_value_t = MeasureArg::Accuracy)]
    pub measure: MeasureArg,
}

/// Runs `plot`.
pub fn run(args: &PlotArgs) -> Result<()> {
    let measure = match args.measure {
        MeasureArg::Accuracy => Measure::Accuracy,
        MeasureArg::PositionErrorM => Measure::PositionErrorM,
    };
    plot_csv(&args.csv, &args.output, measure)?;
    println!("wrote {}", args.output.display());
    Ok(())
}
