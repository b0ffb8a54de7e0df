//! `placelearn run`: run one experiment file with a progress bar, writing its CSV and figures,
//! then print its summary per condition and its contrasts.

use crate::output_path::scale_folder;
use anyhow::Result;
use clap::Args;
use placelearn_harness::progress::TerminalProgress;
use placelearn_harness::{
    experiment::{Experiment, Scale},
    ops::run_experiment,
    report::run_summary,
    settings::setting_warnings,
    study::{RunOptions, Shard, StudyRunner},
};
use std::path::PathBuf;

/// Options of `run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Experiment file (TOML), e.g. experiments/fig3.toml
    pub experiment: PathBuf,
    /// Output folder for `<name>.csv` and the figures (with --quick, its `quick/` subfolder, so a
    /// quick run never overwrites a full-scale result)
    #[arg(short, long, value_name = "DIR", default_value = "results")]
    pub output: PathBuf,
    /// Run the small, fast version (the file's `[quick]` overrides)
    #[arg(long)]
    pub quick: bool,
    /// Recompute every condition, ignoring those an interrupted run already finished
    #[arg(long)]
    pub force: bool,
    /// Compute only shard I of N (e.g. 2/3) into `<name>.part-I-of-N.csv` and its manifest;
    /// `placelearn merge` joins the N parts into the CSV an unsharded run writes
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
}

/// Prints, before any work, each warning of the conditions' settings once (a sweep's conditions
/// often share one), naming the conditions it concerns when not all do.
fn warn_of_settings(exp: &Experiment) {
    let mut warnings: Vec<(String, Vec<String>)> = Vec::new();
    for c in &exp.conditions {
        for w in setting_warnings(c.settings.simulation()) {
            match warnings.iter_mut().find(|(text, _)| *text == w) {
                Some((_, labels)) => labels.push(c.label()),
                None => warnings.push((w, vec![c.label()])),
            }
        }
    }
    for (text, labels) in warnings {
        if labels.len() == exp.conditions.len() {
            eprintln!("warning: {text}; the run goes on");
        } else {
            eprintln!("warning ({}): {text}; the run goes on", labels.join("; "));
        }
    }
}

/// Runs `run`.
pub fn run(args: &RunArgs) -> Result<()> {
    let scale = if args.quick {
        Scale::Quick
    } else {
        Scale::Full
    };
    let exp = Experiment::load(&args.experiment, scale)?;
    warn_of_settings(&exp);
    let mut runner = StudyRunner::new();
    let options = RunOptions {
        force: args.force,
        stop_after: None,
    };
    let progress = TerminalProgress::default();
    let output = scale_folder(&args.output, args.quick);
    if let Some(shard) = args.shard {
        if let Some(o) = runner.run_shard(&exp, shard, &output, options, &progress)? {
            println!(
                "{} shard {shard}: {} unit(s) in {:.1} s ({} resumed); wrote {} and {}",
                exp.name(),
                o.units,
                o.elapsed.as_secs_f64(),
                o.resumed,
                o.files.0.display(),
                o.files.1.display()
            );
        }
        return Ok(());
    }
    if let Some(o) = run_experiment(&mut runner, &exp, &output, options, &progress)? {
        let mut files = vec![format!("{}.csv", exp.name())];
        files.extend(
            exp.file
                .figures
                .iter()
                .map(|f| format!("{0}.png, {0}.svg", f.file)),
        );
        println!(
            "{}: {} condition(s) in {:.1} s ({} unit(s) resumed); wrote {} in {}",
            exp.name(),
            o.results.conditions.len(),
            o.elapsed.as_secs_f64(),
            o.resumed,
            files.join(", "),
            output.display()
        );
        print!("{}", run_summary(&exp, &o.results));
    }
    Ok(())
}
