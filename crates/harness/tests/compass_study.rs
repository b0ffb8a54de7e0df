//! Compass error and rotation search through the study runner: a perfect compass with the
//! rotation search off writes exactly the committed quick CSV of Figure 3, whatever the
//! compass's error model or the unused step; a known compass error is recovered as a heading
//! correction when the rotation window is on.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::{
    experiment::{Experiment, Scale},
    protocol::{CurveRow, Measure, dataset_values},
    study::{RunOptions, StudyRunner},
};
use std::path::Path;

/// The CSV bytes of experiment `path` at quick scale.
fn quick_csv(path: &Path) -> String {
    let exp = Experiment::load(path, Scale::Quick).unwrap();
    let out = common::scratch("compass-study-out");
    StudyRunner::new()
        .run_study(&exp, &out, RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    let csv = std::fs::read_to_string(out.join(format!("{}.csv", exp.name()))).unwrap();
    let _ = std::fs::remove_dir_all(out);
    csv
}

/// `experiments/fig3.toml` with `extra` settings tables appended, written into `dir`.
fn fig3_with(dir: &Path, extra: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(common::root().join("experiments/fig3.toml"))
        .unwrap()
        .replace(
            "\"../configs/office.toml\"",
            &format!("{:?}", common::office().display().to_string()),
        );
    // The [settings.*] tables must come before the arrays of tables ([[figures]]).
    let (head, tail) = text.split_once("[[figures]]").unwrap();
    let path = dir.join("fig3.toml");
    std::fs::write(&path, format!("{head}{extra}\n[[figures]]{tail}")).unwrap();
    path
}

#[test]
fn a_perfect_compass_without_rotation_search_keeps_the_committed_csv() {
    let committed = std::fs::read_to_string(common::root().join("results/quick/fig3.csv")).unwrap();
    let dir = common::scratch("compass-zero");
    let plain = quick_csv(&fig3_with(&dir, ""));
    assert_eq!(plain, committed, "fig3 --quick differs from results/quick");
    // Every new key written out at its "off" value, with an error model and a step that would
    // matter if the compass erred or rotations were searched.
    let explicit = quick_csv(&fig3_with(
        &dir,
        "[settings.robot]\ncompass_error_deg = 0.0\ncompass_error_model = \"gaussian\"\n\
         [settings.learner]\nrotation_window_deg = 0.0\nrotation_step_deg = 2.5\n",
    ));
    assert_eq!(explicit, committed);
    assert!(!explicit.contains("heading_error_deg"));
    // The comparison can fail: a compass that errs changes the rows.
    let erring = quick_csv(&fig3_with(
        &dir,
        "[settings.robot]\ncompass_error_deg = 5.0\n",
    ));
    assert_ne!(erring, committed);
    assert!(erring.contains("heading_error_deg"));
    let _ = std::fs::remove_dir_all(dir);
}

/// The pooled mean of `measure` after the last stored case of the condition whose rotation
/// window is `window`.
fn last_value(rows: &[(f64, Vec<CurveRow>)], window: f64, measure: Measure, n_train: usize) -> f64 {
    let (_, rows) = rows.iter().find(|(w, _)| *w == window).unwrap();
    let values = dataset_values(rows, measure, n_train);
    values.iter().map(|(_, v)| v).sum::<f64>() / values.len() as f64
}

#[test]
fn a_known_compass_error_is_recovered_by_the_rotation_search() {
    let dir = common::scratch("compass-recovered");
    let body = r#"
[settings.robot]
compass_error_deg = 10.0

[settings.protocol]
places = ["lower-left-room", "upper-left-room", "right-of-table"]
datasets = 2
grids_per_place = 5
runs = 20
n_train = 12
n_test = 3

[[sweep]]
key = "learner.rotation_window_deg"
values = [0.0, 12.0]
with = { "learner.rotation_step_deg" = [1.0, 1.0] }
"#;
    let path = common::write_experiment(&dir, "recovered", body);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let outcome = StudyRunner::new()
        .run_study(&exp, &dir, RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    let rows: Vec<(f64, Vec<CurveRow>)> = outcome
        .results
        .conditions
        .iter()
        .map(|(c, rows)| (c.settings.learner().rotation_window_deg, rows.clone()))
        .collect();
    let n = 12;
    let off = last_value(&rows, 0.0, Measure::HeadingErrorDeg, n);
    let on = last_value(&rows, 12.0, Measure::HeadingErrorDeg, n);
    eprintln!("heading error after {n} cases: {off:.2}° without search, {on:.2}° with ±12°");
    // Without a search the heading error is the compass discrepancy |e_case − e_test| of the
    // winning pairs: for two independent U(−10°, 10°) errors its mean is 20/3 ≈ 6.7° (a little
    // less among winners, which favour cases whose error is close to the test grid's).
    assert!((3.0..9.0).contains(&off), "no search: {off}");
    // With the search what is left is the error of matching grids taken from other positions
    // of the place (and the 1° step): about half of it.
    assert!(
        on < 0.6 * off && on < 3.0,
        "search ±12°: {on} (against {off} without)"
    );
    let _ = std::fs::remove_dir_all(dir);
}
