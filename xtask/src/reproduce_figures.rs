//! `cargo xtask reproduce-figures`: the paper's studies at full scale into `results/`, or the
//! quick version into `results/quick/`; `--check` reruns the quick version in a scratch folder
//! and fails if any CSV or the report differs from the committed `results/quick/`. `--budget`
//! runs each study in a child process instead (`study_process`), prints its wall time and peak
//! resident memory against `budget.toml` and fails when one is over (`budget`).

use anyhow::{Context, bail};
use placelearn_harness::progress::TerminalProgress;

use placelearn_harness::{
    experiment::{Experiment, Scale},
    ops::{load_all, report_from_csvs, reproduce, write_overview},
    study::{RunOptions, StudyOutcome, StudyResults, StudyRunner, study_csv},
};
use std::path::Path;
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
    /// Run each study in its own process, print its wall time and peak resident memory against
    /// budget.toml (full or quick scale), and fail when a study is over budget by more than the
    /// file's tolerance. Results are the same bytes as without it.
    #[arg(long)]
    budget: bool,
    /// Run nothing: rewrite REPORT.md and STUDIES.md from the study CSVs already in the output
    /// folder (results/, or results/quick/ with --quick).
    #[arg(long, conflicts_with_all = ["check", "force", "budget"])]
    report_only: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let root = crate::project::project_root();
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
        let measured = if args.budget {
            Some(measured_reproduction(&root, &scratch, Scale::Quick)?)
        } else {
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
            None
        };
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
        if let Some(measured) = measured {
            check_budget(&root, Scale::Quick, &measured)?;
        }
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
    if args.budget {
        let measured = measured_reproduction(&root, &out, scale)?;
        return check_budget(&root, scale, &measured);
    }
    let outcomes = reproduce(&experiments, &out, scale, options, &progress)?;
    eprintln!("\nstudy            time");
    for (exp, o) in &outcomes {
        eprintln!(
            "{:<16} {:>6.1} s{}",
            exp.name(),
            o.elapsed.as_secs_f64(),
            if o.resumed > 0 {
                format!(" ({} units resumed)", o.resumed)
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

/// Every study of `experiments/` in its own child process into `out`, then the overview
/// (office figures, REPORT.md, timings.csv) from the CSVs the children wrote. Returns each
/// study's wall time and peak resident set.
fn measured_reproduction(
    root: &Path,
    out: &Path,
    scale: Scale,
) -> anyhow::Result<Vec<(String, crate::budget::Measured)>> {
    let experiments: Vec<Experiment> = load_all(&root.join("experiments"), scale)?;
    let mut runner = StudyRunner::new();
    for exp in &experiments {
        runner.check_places(exp)?;
    }
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut measured = Vec::new();
    let mut outcomes = Vec::new();
    for exp in experiments {
        let m = crate::study_process::measure(&exp, scale, out)?;
        eprintln!(
            "{}: {:.2} s, peak {:.0} MiB (own process)",
            exp.name(),
            m.wall_s,
            m.peak_mib
        );
        let results = StudyResults::read(&exp, &study_csv(out, exp.name()))?;
        measured.push((exp.name().to_string(), m));
        outcomes.push((
            exp,
            StudyOutcome {
                results,
                elapsed: std::time::Duration::from_secs_f64(m.wall_s),
                resumed: 0,
            },
        ));
    }
    write_overview(&mut runner, &outcomes, scale, out)?;
    Ok(measured)
}

/// Checks `measured` against `budget.toml` at `scale`.
fn check_budget(
    root: &Path,
    scale: Scale,
    measured: &[(String, crate::budget::Measured)],
) -> anyhow::Result<()> {
    let file = crate::budget::BudgetFile::load(&root.join("budget.toml"))?;
    let name = if scale == Scale::Quick {
        "quick"
    } else {
        "full"
    };
    crate::budget::check(&file, name, measured)
}
