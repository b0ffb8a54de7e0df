//! The runner forgets cached datasets and matrices that no condition still to run wants
//! (`Wanted`), and the simulation cache's noise-free ranges and first-position evidence of every
//! environment no wanted dataset is still to be simulated in: what it forgets is recomputed
//! exactly, so a study's CSV is the same whether its grids and matrices were computed afresh,
//! kept from an earlier study, or forgotten in between.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::{
    experiment::{Experiment, Scale},
    study::{HeldCounts, RunOptions, StudyRunner, Wanted},
};
use std::path::Path;

fn csv(runner: &mut StudyRunner, exp: &Experiment, out: &Path) -> String {
    let options = RunOptions {
        force: true,
        stop_after: None,
    };
    runner
        .run_study(exp, out, options, &Silent)
        .unwrap()
        .unwrap()
        .results
        .to_csv()
}

/// Experiment `body` written into `dir` as `<name>.toml` and loaded at full scale.
fn load(dir: &Path, name: &str, body: &str) -> Experiment {
    Experiment::load(&common::write_experiment(dir, name, body), Scale::Full).unwrap()
}

/// A sweep over places (a smaller set is a prefix of the larger: its matrix is sliced) and
/// positions (two-position grids start from the one-position grids' evidence).
const PREFIX_STUDY: &str = r#"
[settings.protocol]
places = ["lower-left-room", "upper-left-room", "left-of-table"]
place_count = 3
datasets = 2
grids_per_place = 4
runs = 10
train_per_place = 2
n_test = 2

[settings.strategy]
scans_per_position = 9

[[sweep]]
key = "strategy.positions"
values = [1, 2]

[[sweep]]
key = "protocol.place_count"
values = [3, 2]
"#;

#[test]
fn forgotten_and_kept_caches_give_the_same_csv() {
    let dir = common::scratch("forgotten-caches");
    let (tiny, prefix) = (
        load(&dir, "tiny", common::TINY_STUDY),
        load(&dir, "prefix", PREFIX_STUDY),
    );
    let fresh = |exp: &Experiment| csv(&mut StudyRunner::new(), exp, &dir.join("fresh"));
    let (tiny_fresh, prefix_fresh) = (fresh(&tiny), fresh(&prefix));

    // One runner: tiny kept for a later rerun of itself, then prefix (which forgets tiny's
    // caches, as nothing later wants them), then tiny again from nothing.
    let mut runner = StudyRunner::new();
    runner.expect_later(Wanted::of_experiment(&tiny));
    assert_eq!(csv(&mut runner, &tiny, &dir.join("a")), tiny_fresh);
    assert_eq!(csv(&mut runner, &tiny, &dir.join("b")), tiny_fresh);
    runner.expect_later(Wanted::default());
    assert_eq!(csv(&mut runner, &prefix, &dir.join("c")), prefix_fresh);
    assert_eq!(csv(&mut runner, &tiny, &dir.join("d")), tiny_fresh);
    let _ = std::fs::remove_dir_all(dir);
}

/// A finished study leaves behind only what the studies after it want: nothing at all when no
/// later study is expected (no dataset, matrix, noise-free range or first-position evidence),
/// and the ranges of its environment while a later study there is still to be simulated, until
/// that study has run.
#[test]
fn a_finished_study_holds_only_what_later_studies_want() {
    let dir = common::scratch("forgotten-between-studies");
    let (tiny, prefix) = (
        load(&dir, "tiny", common::TINY_STUDY),
        load(&dir, "prefix", PREFIX_STUDY),
    );
    let fresh = |exp: &Experiment| csv(&mut StudyRunner::new(), exp, &dir.join("fresh"));
    let (tiny_fresh, prefix_fresh) = (fresh(&tiny), fresh(&prefix));

    let mut runner = StudyRunner::new();
    runner.expect_later(Wanted::default());
    assert_eq!(csv(&mut runner, &prefix, &dir.join("a")), prefix_fresh);
    assert_eq!(runner.held_counts(), HeldCounts::default());

    // The tiny study, in the same office, is still to be simulated: the ranges stay (its grids
    // are scanned from the same positions), the datasets and the evidence go (no grid of it
    // starts from another's first position).
    runner.expect_later(Wanted::of_experiment(&tiny));
    assert_eq!(csv(&mut runner, &prefix, &dir.join("b")), prefix_fresh);
    let held = runner.held_counts();
    assert!(held.ranges > 0, "{held:?}");
    assert_eq!(
        (held.datasets, held.matrices, held.first_evidence),
        (0, 0, 0)
    );
    runner.expect_later(Wanted::default());
    assert_eq!(csv(&mut runner, &tiny, &dir.join("c")), tiny_fresh);
    assert_eq!(runner.held_counts(), HeldCounts::default());
    let _ = std::fs::remove_dir_all(dir);
}

/// A study runs dataset by dataset, and what one dataset's conditions shared (its grids and the
/// matrix the smaller set of places is sliced from) is forgotten before the next dataset: stopped
/// just before its second dataset, the runner holds no dataset and no matrix. (Condition by
/// condition, the same two units done would be the first condition's two datasets, both still
/// held for the second condition's slices.)
#[test]
fn a_datasets_working_set_goes_before_the_next_dataset() {
    let dir = common::scratch("forgotten-between-datasets");
    let positions = "[[sweep]]\nkey = \"strategy.positions\"\nvalues = [1, 2]\n";
    assert!(PREFIX_STUDY.contains(positions));
    let places_only = PREFIX_STUDY.replace(positions, "");
    let exp = load(&dir, "places", &places_only);
    let conditions = exp.conditions.len();
    assert_eq!(conditions, 2, "places 3, 2");
    let mut runner = StudyRunner::new();
    runner.expect_later(Wanted::default());
    let options = RunOptions {
        force: true,
        stop_after: Some(conditions),
    };
    let out = dir.join("stopped");
    let stopped = runner.run_study(&exp, &out, options, &Silent).unwrap();
    assert!(stopped.is_none(), "stopped before the second dataset");
    let held = runner.held_counts();
    assert_eq!((held.datasets, held.matrices), (0, 0), "{held:?}");
    // The second dataset is still to be simulated in the same office: its ranges stay.
    assert!(held.ranges > 0, "{held:?}");
    // The run resumes from the first dataset's saved units to the whole study's CSV.
    let resumed = StudyRunner::new()
        .run_study(&exp, &out, RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    assert_eq!(resumed.resumed, conditions);
    let fresh = csv(&mut StudyRunner::new(), &exp, &dir.join("fresh"));
    assert_eq!(resumed.results.to_csv(), fresh);
    let _ = std::fs::remove_dir_all(dir);
}
