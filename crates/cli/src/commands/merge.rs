//! `placelearn merge`: join the part files of a sharded study (`placelearn run --shard I/N`)
//! into the CSV an unsharded run writes, byte for byte, and draw its figures.

use crate::output_path::scale_folder;
use anyhow::Result;
use clap::Args;
use placelearn_harness::{
    experiment::{Experiment, Scale},
    ops::merge_experiment,
};
use std::path::PathBuf;

/// Options of `merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The experiment file the shards ran (TOML), e.g. experiments/fig3.toml
    pub experiment: PathBuf,
    /// Folder holding the parts (`<name>.part-I-of-N.csv` and `.toml`; with --quick, its
    /// `quick/` subfolder, where `run --quick --shard` writes them); default: the output
    #[arg(long, value_name = "DIR")]
    pub parts: Option<PathBuf>,
    /// Output folder for `<name>.csv` and the figures (with --quick, its `quick/` subfolder)
    #[arg(short, long, value_name = "DIR", default_value = "results")]
    pub output: PathBuf,
    /// The shards ran the small, fast version (`--quick`)
    #[arg(long)]
    pub quick: bool,
}

/// Runs `merge`.
pub fn run(args: &MergeArgs) -> Result<()> {
    let scale = if args.quick {
        Scale::Quick
    } else {
        Scale::Full
    };
    let exp = Experiment::load(&args.experiment, scale)?;
    let output = scale_folder(&args.output, args.quick);
    let parts = scale_folder(args.parts.as_ref().unwrap_or(&args.output), args.quick);
    let parts = &parts;
    let (results, count) = merge_experiment(&exp, parts, &output)?;
    println!(
        "{}: merged {count} part(s) of {} condition(s) from {}; wrote {}.csv and its figures in {}",
        exp.name(),
        results.conditions.len(),
        parts.display(),
        exp.name(),
        output.display()
    );
    Ok(())
}
