//! REPORT.md is a page a reader takes in at a glance (`report::shape`): checked on the quick
//! report the code writes from the committed quick CSVs, and on a report of a small study run
//! here.

mod common;

use placelearn_harness::experiment::{Experiment, Scale};
use placelearn_harness::ops::load_all;
use placelearn_harness::progress::Silent;
use placelearn_harness::report::{report_text, shape::shape_problems};
use placelearn_harness::study::{RunOptions, StudyOutcome, StudyResults, StudyRunner};

#[test]
fn the_quick_report_from_the_committed_csvs_keeps_its_shape() {
    let root = common::root();
    let outcomes: Vec<_> = load_all(&root.join("experiments"), Scale::Quick)
        .unwrap()
        .into_iter()
        .map(|exp| {
            let csv = placelearn_harness::study::study_csv(&root.join("results/quick"), exp.name());
            let results = StudyResults::read(&exp, &csv).unwrap();
            let o = StudyOutcome {
                results,
                elapsed: std::time::Duration::ZERO,
                resumed: 0,
            };
            (exp, o)
        })
        .collect();
    let report = report_text(&outcomes, Scale::Quick);
    assert_eq!(shape_problems(&report), Vec::<String>::new(), "{report}");
    // The committed quick report is this text (`reproduce-figures --check` holds the CSVs).
    let committed = std::fs::read_to_string(root.join("results/quick/REPORT.md")).unwrap();
    assert_eq!(
        report, committed,
        "rerun `cargo xtask reproduce-figures --quick --report-only`"
    );
}

#[test]
fn a_report_of_a_small_synthetic_study_keeps_its_shape() {
    let dir = common::scratch("report-shape");
    let body = r#"
claims = ["1", "2", "3"]

[settings.protocol]
datasets = 2
grids_per_place = 3
runs = 5
n_train = 12
n_test = 3

[settings.strategy]
scans_per_position = 5

[[figures]]
file = "curve"
title = "a curve"
"#;
    let path = common::write_experiment(&dir, "small", body);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let o = StudyRunner::new()
        .run_study(&exp, &dir.join("out"), RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    let report = report_text(&[(exp, o)], Scale::Full);
    assert_eq!(shape_problems(&report), Vec::<String>::new(), "{report}");
    assert!(report.contains("| **2** "), "{report}");
    let _ = std::fs::remove_dir_all(dir);
}
