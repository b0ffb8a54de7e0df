//! `placelearn`: the command-line tool of the reproduction of Langley & Pfleger (1995) — draw an
//! environment, simulate scans and grids, train and use a place library, run and plot studies,
//! find the rooms of a real map, generate buildings.
//! `main` only parses and dispatches; each subcommand is a module of `commands`.

mod commands;
mod error_line;
mod output_path;
mod place_lookup;
mod sim_args;
mod site;

use clap::{Parser, Subcommand};
use commands::{
    generate, grid, learn, merge, places, plot, recognize, render, run, scan, tour, train,
};
use error_line::{clap_line, error_line};
use std::process::ExitCode;

/// Case-based acquisition of place knowledge: a simulated Nomad 200 with a 16-sonar ring builds
/// evidence grids; a case library recognises places by registering grids.
#[derive(Debug, Parser)]
#[command(name = "placelearn", version, arg_required_else_help = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Draw an environment with its places, and optionally robot poses and sonar cones, to PNG
    /// or SVG
    Render(render::RenderArgs),
    /// Simulate ring scans at a pose; print them, or write them as recorded-readings CSV
    Scan(scan::ScanArgs),
    /// Build an evidence grid at a pose with a sensing strategy; write PGM + YAML and PNG
    Grid(grid::GridArgs),
    /// Build a place library from simulated labelled grids or from recorded readings
    Train(train::TrainArgs),
    /// Load a library and recognise a grid, recorded readings or a simulated grid: print place,
    /// score and position estimate
    ///
    /// The grid geometry and clamp are the library's; the sensor model, robot and sonar come from
    /// --settings.
    Recognize(recognize::RecognizeArgs),
    /// Simulate a tour of an environment (stops with true pose and place, path lengths,
    /// odometry with drift) and write it as CSV
    Tour(tour::TourArgs),
    /// Learn places without labels on a simulated tour: write the topological map as node-link
    /// JSON, print places found, purity, ARI and accuracy on a second tour
    Learn(learn::LearnArgs),
    /// Run one experiment file with a progress bar, writing its CSV and figures
    Run(run::RunArgs),
    /// Join the parts of a study run in shards (`run --shard I/N`) into its CSV and figures
    Merge(merge::MergeArgs),
    /// Plot a results CSV
    Plot(plot::PlotArgs),
    /// Find the rooms of a ROS map_server map automatically (doors are the narrow gaps); write
    /// them as an environment TOML that names the map, and a PNG overlay
    Places(places::PlacesArgs),
    /// Generate an office floor with a given number of rooms, deterministic for a seed; write it
    /// as an environment TOML, optionally drawn
    Generate(generate::GenerateArgs),
}

/// Lets the process end quietly when the reader of its output goes away (`placelearn scan … |
/// head`), as Unix tools do: Rust ignores SIGPIPE, so without this a closed pipe makes the next
/// `println!` panic with "failed printing to stdout: Broken pipe".
fn end_quietly_on_a_closed_pipe() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any other thread exists; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    end_quietly_on_a_closed_pipe();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            let _ = e.print(); // --help, --version
            return ExitCode::SUCCESS;
        }
        Err(e) if e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = e.print();
            return ExitCode::from(2);
        }
        Err(e) => {
            eprintln!("error: {}", clap_line(&e));
            return ExitCode::from(2);
        }
    };
    let result = match &cli.command {
        Command::Render(a) => render::run(a),
        Command::Scan(a) => scan::run(a),
        Command::Grid(a) => grid::run(a),
        Command::Train(a) => train::run(a),
        Command::Recognize(a) => recognize::run(a),
        Command::Tour(a) => tour::run(a),
        Command::Learn(a) => learn::run(a),
        Command::Run(a) => run::run(a),
        Command::Merge(a) => merge::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Places(a) => places::run(a),
        Command::Generate(a) => generate::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", error_line(&e));
            ExitCode::FAILURE
        }
    }
}
