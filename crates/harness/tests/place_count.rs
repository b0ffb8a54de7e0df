//! Datasets of a number of places drawn from the environment: a larger count keeps the places of
//! a smaller one, and the rows of the smaller count computed from the larger count's grids and
//! score matrix (the runner's reuse) equal a fresh computation.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::{
    experiment::{Experiment, Scale},
    study::{RunOptions, StudyRunner},
};

const STUDY: &str = r#"
[settings.protocol]
places = []
datasets = 2
grids_per_place = 3
runs = 6
train_per_place = 2
n_test = 2

[settings.strategy]
scans_per_position = 5

[[sweep]]
key = "protocol.place_count"
values = VALUES
"#;

fn rows_of(values: &str, count: &str) -> Vec<String> {
    let dir = common::scratch(&format!("place-count-{}", values.len()));
    let body = STUDY.replace("VALUES", values);
    let path = common::write_experiment(&dir, "count", &body);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let out = dir.join("out");
    StudyRunner::new()
        .run_study(&exp, &out, RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    let csv = std::fs::read_to_string(out.join("count.csv")).unwrap();
    let _ = std::fs::remove_dir_all(dir);
    csv.lines()
        .filter(|l| l.starts_with(&format!("count,{count},")))
        .map(String::from)
        .collect()
}

#[test]
fn a_smaller_count_from_a_larger_ones_grids_equals_a_fresh_run() {
    let reused = rows_of("[5, 2]", "2");
    let fresh = rows_of("[2]", "2");
    assert!(!fresh.is_empty());
    assert_eq!(reused, fresh);
    // 2 places × 2 training cases each: the protocol's n_train is 4.
    assert!(
        fresh.iter().any(|l| l.contains(",all,4,accuracy_area,")),
        "{fresh:?}"
    );
}
