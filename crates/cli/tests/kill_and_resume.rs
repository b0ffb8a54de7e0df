//! A `placelearn run` killed midway (SIGKILL, no chance to clean up) leaves only complete
//! per-unit results (one dataset of one condition each); rerunning the same command resumes and
//! ends with the same CSV as an uninterrupted run.

mod common;

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

const STUDY: &str = r#"
[settings.protocol]
places = ["lower-left-room", "upper-left-room", "right-of-table"]
datasets = 2
grids_per_place = 6
runs = 5
n_train = 4
n_test = 1

[[sweep]]
key = "sonar.error"
values = [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45]
"#;

fn placelearn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_placelearn"))
}

fn finished_units(out: &Path) -> Vec<std::path::PathBuf> {
    std::fs::read_dir(out.join(".partial/killed"))
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "csv"))
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn killed_run_resumes_to_the_uninterrupted_csv() {
    let scratch = common::TempDir::new("kill");
    let dir = scratch.0.clone();
    let exp = common::write_experiment(&dir, "killed", STUDY);

    let reference_out = dir.join("reference");
    let status = placelearn()
        .arg("run")
        .arg(&exp)
        .arg("-o")
        .arg(&reference_out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let reference = std::fs::read_to_string(reference_out.join("killed.csv")).unwrap();

    let out = dir.join("interrupted");
    let mut child = placelearn()
        .arg("run")
        .arg(&exp)
        .arg("-o")
        .arg(&out)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while finished_units(&out).len() < 2 && start.elapsed() < Duration::from_secs(60) {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let killed_midway = child.try_wait().unwrap().is_none();
    child.kill().ok();
    child.wait().unwrap();
    if killed_midway {
        assert!(
            !out.join("killed.csv").exists(),
            "no final CSV from a killed run"
        );
        let done = finished_units(&out);
        // 10 conditions × 2 datasets.
        assert!(
            !done.is_empty() && done.len() < 20,
            "{} units finished",
            done.len()
        );
        for f in &done {
            // Each finished unit is whole: the rows of one dataset of one condition, every one
            // of them in the uninterrupted CSV.
            let text = std::fs::read_to_string(f).unwrap();
            assert!(text.lines().count() > 10, "{}: {text}", f.display());
            let datasets: std::collections::HashSet<&str> = text
                .lines()
                .skip(1)
                .map(|l| l.split(',').nth(2).unwrap())
                .collect();
            assert_eq!(datasets.len(), 1, "one dataset per unit: {text}");
            for line in text.lines().skip(1) {
                assert!(reference.contains(line), "{line} not in the reference");
            }
        }
    } else {
        eprintln!("the run finished before it could be killed; only the rerun is checked");
    }

    let rerun = placelearn()
        .arg("run")
        .arg(&exp)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        rerun.status.success(),
        "{}",
        String::from_utf8_lossy(&rerun.stderr)
    );
    if killed_midway {
        assert!(
            String::from_utf8_lossy(&rerun.stderr).contains("resumed"),
            "{}",
            String::from_utf8_lossy(&rerun.stderr)
        );
    }
    assert_eq!(
        std::fs::read_to_string(out.join("killed.csv")).unwrap(),
        reference
    );
    assert!(
        finished_units(&out).is_empty(),
        "partial results are cleaned up"
    );
}
