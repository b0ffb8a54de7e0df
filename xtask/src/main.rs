//! Project chores, run as `cargo xtask <command>`. `main` only dispatches; one module per command.

mod bench;
mod bench_baselines;
mod bench_building;
mod bench_library;
mod bench_pairs;
mod bench_scaling;
mod bench_settings;
mod bench_tour;
mod bench_two_level;
mod budget;
mod export_grids;
mod project;
mod reproduce_figures;
mod study_process;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "cargo xtask", about = "placelearn project chores")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run every study in experiments/ and write results/ (CSV, PNG+SVG figures, REPORT.md).
    ReproduceFigures(reproduce_figures::Args),
    /// Print speed figures: ring scans, grid fusion, registration (naive vs fast), score matrix.
    Bench(bench::Args),
    /// One study in this process (what `reproduce-figures --budget` runs in each child).
    #[command(hide = true)]
    RunStudy(study_process::Args),
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().command {
        Command::ReproduceFigures(args) => reproduce_figures::run(args),
        Command::Bench(args) => bench::run(args, &project::project_root()),
        Command::RunStudy(args) => study_process::run(args),
    }
}
