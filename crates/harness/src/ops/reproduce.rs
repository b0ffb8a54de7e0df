//! Reproducing every study of a folder of experiment files: run, then draw figures and write
//! the report. Shared by `cargo xtask reproduce-figures` and `placelearn run`.

use crate::error::{HarnessError, Result};
use crate::experiment::file::{Experiment, Scale};
use crate::progress::Progress;
use crate::study::results::StudyOutcome;
use crate::study::runner::{RunOptions, StudyRunner};
use crate::study::wanted::Wanted;
use std::path::{Path, PathBuf};

/// The experiment files of a folder, sorted by name.
pub fn experiment_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| HarnessError::io(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    Ok(files)
}

/// Loads and checks every experiment of `dir` before any work starts.
pub fn load_all(dir: &Path, scale: Scale) -> Result<Vec<Experiment>> {
    experiment_files(dir)?
        .iter()
        .map(|f| Experiment::load(f, scale))
        .collect()
}

/// Runs one experiment into `out_dir`: CSV, then its figures.
pub fn run_experiment(
    runner: &mut StudyRunner,
    exp: &Experiment,
    out_dir: &Path,
    options: RunOptions,
    progress: &dyn Progress,
) -> Result<Option<StudyOutcome>> {
    let outcome = runner.run_study(exp, out_dir, options, progress)?;
    if let Some(o) = &outcome {
        crate::figures::draw_study_figures(exp, &o.results, out_dir)?;
        crate::figures::draw_learned_maps(runner, exp, out_dir)?;
        crate::figures::draw_confusions(runner, exp, out_dir)?;
    }
    Ok(outcome)
}

/// Merges the part files a sharded run of `exp` left in `parts_dir` into `out_dir`: the CSV an
/// unsharded run writes (byte for byte), then its figures. Returns the results and the number of
/// parts merged.
pub fn merge_experiment(
    exp: &Experiment,
    parts_dir: &Path,
    out_dir: &Path,
) -> Result<(crate::study::results::StudyResults, usize)> {
    let count = crate::study::shards::part_count(exp, parts_dir)?;
    let results = crate::study::shards::merge_parts(exp, parts_dir, count)?;
    crate::files::atomic::write_atomic(
        &crate::study::runner::study_csv(out_dir, exp.name()),
        results.to_csv().as_bytes(),
    )?;
    crate::figures::draw_study_figures(exp, &results, out_dir)?;
    let mut runner = StudyRunner::new();
    crate::figures::draw_learned_maps(&mut runner, exp, out_dir)?;
    crate::figures::draw_confusions(&mut runner, exp, out_dir)?;
    Ok((results, count))
}

/// Runs every experiment of `dir` into `out_dir`, then draws the office and example grids and
/// writes `REPORT.md`. Returns the outcomes in file order (the studies run in `run_order`).
pub fn reproduce(
    dir: &Path,
    out_dir: &Path,
    scale: Scale,
    options: RunOptions,
    progress: &dyn Progress,
) -> Result<Vec<(Experiment, StudyOutcome)>> {
    let experiments = load_all(dir, scale)?;
    // Every study's places are checked before any work, each by a runner of its own so that
    // the environments of all studies are never held at once (each study loads its own again).
    for exp in &experiments {
        StudyRunner::new().check_places(exp)?;
    }
    let mut runner = StudyRunner::new();
    // A study whose grids can be cut from another's runs after it (`run_order`); the outcomes
    // go back to file order.
    let order = crate::study::run_order(&experiments);
    // What the studies after each one ask for, so the runner keeps only what they share.
    let mut later = vec![Wanted::default()];
    for &i in order.iter().skip(1).rev() {
        let mut w = Wanted::of_experiment(&experiments[i]);
        w.extend(later.last().expect("one entry"));
        later.push(w);
    }
    later.reverse();
    let mut slots: Vec<Option<Experiment>> = experiments.into_iter().map(Some).collect();
    let mut outcomes = Vec::new();
    for (&i, later) in order.iter().zip(later) {
        let exp = slots[i].take().expect("each study runs once");
        runner.expect_later(later);
        let Some(o) = run_experiment(&mut runner, &exp, out_dir, options, progress)? else {
            outcomes.sort_by_key(|(i, _)| *i);
            return Ok(outcomes.into_iter().map(|(_, o)| o).collect());
        };
        progress.note(&format!(
            "{}: done in {:.1} s",
            exp.name(),
            o.elapsed.as_secs_f64()
        ));
        outcomes.push((i, (exp, o)));
    }
    outcomes.sort_by_key(|(i, _)| *i);
    let outcomes: Vec<_> = outcomes.into_iter().map(|(_, o)| o).collect();
    write_overview(&mut runner, &outcomes, scale, out_dir)?;
    Ok(outcomes)
}

/// What a reproduction writes once every study has run: the office and example grids, then
/// `REPORT.md` and `timings.csv`.
pub fn write_overview(
    runner: &mut StudyRunner,
    outcomes: &[(Experiment, StudyOutcome)],
    scale: Scale,
    out_dir: &Path,
) -> Result<()> {
    crate::figures::draw_office_and_grids(runner, outcomes, out_dir)?;
    crate::report::markdown::write_report(outcomes, scale, out_dir)?;
    crate::report::markdown::write_timings(outcomes, out_dir)
}

/// Writes `REPORT.md` and `STUDIES.md` into `out_dir` from the study CSVs already in `csv_dir`,
/// without running anything: the report a run of the same files and code writes, since the
/// report reads only the results ([`StudyResults::read`] refuses a CSV of another version of a
/// study's file).
///
/// [`StudyResults::read`]: crate::study::StudyResults::read
pub fn report_from_csvs(dir: &Path, csv_dir: &Path, scale: Scale, out_dir: &Path) -> Result<()> {
    let outcomes = load_all(dir, scale)?
        .into_iter()
        .map(|exp| {
            let path = crate::study::runner::study_csv(csv_dir, exp.name());
            let results = crate::study::results::StudyResults::read(&exp, &path)?;
            let outcome = StudyOutcome {
                results,
                elapsed: std::time::Duration::ZERO,
                resumed: 0,
            };
            Ok((exp, outcome))
        })
        .collect::<Result<Vec<_>>>()?;
    crate::report::markdown::write_report(&outcomes, scale, out_dir)
}
