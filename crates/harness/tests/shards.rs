//! A study split into shards and merged gives the unsharded CSV byte for byte, whatever the
//! number of shards; a missing part, a part of the other scale and a damaged part are refused
//! with errors that name the file.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::{
    experiment::{Experiment, Scale},
    ops::merge_experiment,
    study::{RunOptions, Shard, StudyRunner, part_files, study_units},
};
use std::path::Path;

const STUDY: &str = r#"
[settings.protocol]
datasets = 3
grids_per_place = 3
runs = 6
n_train = 12
n_test = 3

[settings.strategy]
scans_per_position = 5

[[sweep]]
key = "sonar.error"
values = [0.0, 0.3]

[quick]
"protocol.datasets" = 2
"#;

fn unsharded(exp: &Experiment, out: &Path) -> Vec<u8> {
    StudyRunner::new()
        .run_study(exp, out, RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    std::fs::read(out.join("split.csv")).unwrap()
}

fn shard(exp: &Experiment, out: &Path, s: &str) {
    // A fresh runner per shard, as on separate machines.
    StudyRunner::new()
        .run_shard(
            exp,
            s.parse::<Shard>().unwrap(),
            out,
            RunOptions::default(),
            &Silent,
        )
        .unwrap()
        .unwrap();
}

#[test]
fn merged_shards_equal_the_unsharded_csv_and_bad_parts_are_refused() {
    let dir = common::scratch("shards");
    let path = common::write_experiment(&dir, "split", STUDY);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    assert_eq!(study_units(&exp).len(), 6, "2 conditions × 3 datasets");
    let whole = unsharded(&exp, &dir.join("whole"));
    for count in [1, 3, 4] {
        let parts = dir.join(format!("parts-{count}"));
        for index in 1..=count {
            shard(&exp, &parts, &format!("{index}/{count}"));
        }
        let merged = dir.join(format!("merged-{count}"));
        let (_, n) = merge_experiment(&exp, &parts, &merged).unwrap();
        assert_eq!(n, count);
        let csv = std::fs::read(merged.join("split.csv")).unwrap();
        assert!(
            csv == whole,
            "{count} shards: merged CSV differs from the unsharded one"
        );
    }

    // A missing shard is named.
    let parts = dir.join("parts-3");
    let (csv2, manifest2) = part_files(&parts, "split", "2/3".parse().unwrap());
    let saved = std::fs::read(&manifest2).unwrap();
    std::fs::remove_file(&manifest2).unwrap();
    let e = merge_experiment(&exp, &parts, &dir.join("m"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("shard 2/3 is missing"), "{e}");
    std::fs::write(&manifest2, &saved).unwrap();

    // A damaged part CSV is refused.
    let good = std::fs::read_to_string(&csv2).unwrap();
    std::fs::write(&csv2, good.replacen(",0.", ",1.", 1)).unwrap();
    let e = merge_experiment(&exp, &parts, &dir.join("m"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("split.part-2-of-3.csv") && e.contains("changed"),
        "{e}"
    );
    std::fs::write(&csv2, good).unwrap();

    // Parts of the quick scale do not merge into the full study.
    let quick = Experiment::load(&path, Scale::Quick).unwrap();
    let e = merge_experiment(&quick, &parts, &dir.join("m"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("fingerprint"), "{e}");

    // Two splits in one folder are refused rather than mixed.
    shard(&exp, &parts, "1/2");
    let e = merge_experiment(&exp, &parts, &dir.join("m"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("different splits"), "{e}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn an_interrupted_shard_resumes_to_the_same_part() {
    let dir = common::scratch("shard-resume");
    let path = common::write_experiment(&dir, "split", STUDY);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let (whole, cut) = (dir.join("whole"), dir.join("cut"));
    shard(&exp, &whole, "1/2");
    let s: Shard = "1/2".parse().unwrap();
    let stopped = StudyRunner::new()
        .run_shard(
            &exp,
            s,
            &cut,
            RunOptions {
                force: false,
                stop_after: Some(1),
            },
            &Silent,
        )
        .unwrap();
    assert!(stopped.is_none(), "stopped after one unit");
    let o = StudyRunner::new()
        .run_shard(&exp, s, &cut, RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    assert_eq!((o.units, o.resumed), (3, 1));
    let (a, b) = (
        part_files(&whole, "split", s).0,
        part_files(&cut, "split", s).0,
    );
    assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(
        !cut.join(".partial").exists(),
        "the partial folder is removed"
    );
    let _ = std::fs::remove_dir_all(dir);
}
