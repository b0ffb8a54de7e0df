//! `cargo xtask reproduce-figures`: the paper's studies at full scale into `results/`, or the
//! quick version into `results/quick/`; `--check` reruns the quick version in a scratch folder
//! and fails if any CSV or the report differs from the committed `results/quick/`.

use anyhow::{Context, bail};
use placelearn_harness::progress::TerminalProgress;

use placelearn_harness::{
    experiment::Scale,
    ops::{report_from_csvs, reproduce},
    study::RunOptions,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of `reproduce-figures`.
#[derive(clap::Args)]
pub struct Args {
    /// Run the reduced version (fewer runs, smaller pools) into results/quick/.
    #[arg(long)]
    quick: bool,
    /// Rerun the quick version and compare its CSVs, REPORT.md and STUDIES.md with the committed results/quick/.
    #[arg(long, conflicts_with = "quick")]
    check: bool,
    /// Recompute conditions that an interrupted earlier run already finished.
    #[arg(long)]
    force: bool,
    /// Run nothing: rewrite REPORT.md and STUDIES.md from the study CSVs already in the output
    /// folder (results/, or results/quick/ with --quick).
    #[arg(long, conflicts_with_all = ["check", "force"])]
    report_only: bool,
}

/// The workspace root (the parent of the xtask crate).
pub fn project_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let root = project_root();
    let experiments = root.join("experiments");
    let progress = TerminalProgress::default();
    let options = RunOptions {
        force: args.force,
        stop_after: None,
    };
    let start = Instant::now();
    if args.check {
        let scratch = std::env::temp_dir().join(format!("placelearn-check-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&scratch);
        reproduce(
            &experiments,
            &scratch,
            Scale::Quick,
            RunOptions {
                force: true,
                stop_after: None,
            },
            &progress,
        )?;
        let committed = root.join("results").join("quick");
        let mut differ = Vec::new();
        for entry in std::fs::read_dir(&scratch)? {
            let path = entry?.path();
            // Every CSV and the report: both are pure functions of code and seeds (wall
            // times, which are not, live in timings.csv).
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
            let compared = path.extension().is_some_and(|e| e == "csv")
                || matches!(name.as_deref(), Some("REPORT.md" | "STUDIES.md"));
            if compared && name.as_deref() != Some("timings.csv") {
                let name = path.file_name().expect("file name");
                let fresh = std::fs::read(&path)?;
                let old = std::fs::read(committed.join(name)).with_context(|| {
                    format!("results/quick/{} is missing", name.to_string_lossy())
                })?;
                if fresh != old {
                    differ.push(name.to_string_lossy().into_owned());
                }
            }
        }
        let _ = std::fs::remove_dir_all(&scratch);
        if !differ.is_empty() {
            bail!(
                "quick results differ from results/quick/: {} (rerun `cargo xtask reproduce-figures --quick` if the change is intended)",
                differ.join(", ")
            );
        }
        eprintln!(
            "results/quick/ is up to date ({:.1} s)",
            start.elapsed().as_secs_f64()
        );
        return Ok(());
    }
    let (scale, out) = if args.quick {
        (Scale::Quick, root.join("results").join("quick"))
    } else {
        (Scale::Full, root.join("results"))
    };
    if args.report_only {
        report_from_csvs(&experiments, &out, scale, &out)?;
        eprintln!("wrote {} from its CSVs", out.join("REPORT.md").display());
        return Ok(());
    }
    let outcomes = reproduce(&experiments, &out, scale, options, &progress)?;
    eprintln!("\nstudy            time");
    for (exp, o) in &outcomes {
        eprintln!(
            "{:<16} {:>6.1} s{}",
            exp.name(),
            o.elapsed.as_secs_f64(),
            if o.resumed > 0 {
                format!(" ({} conditions resumed)", o.resumed)
            } else {
                String::new()
            }
        );
    }
    eprintln!(
        "total            {:>6.1} s  → {}",
        start.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(())
}
