//! Shared fixtures of the harness's integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// The office environment file.
pub fn office() -> PathBuf {
    root().join("configs/office.toml")
}

/// A fresh scratch folder, unique to this call (tests run in parallel).
pub fn scratch(name: &str) -> PathBuf {
    static COUNTER: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!("placelearn-test-{name}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The experiment at `path` and the first dataset of its second condition (the grids most
/// matrix tests register).
pub fn second_condition_dataset(
    path: &Path,
) -> (
    placelearn_harness::experiment::Experiment,
    placelearn_harness::simulate::Dataset,
) {
    use placelearn_harness::experiment::{Experiment, Scale};
    let exp = Experiment::load(path, Scale::Full).unwrap();
    let c = &exp.conditions[1];
    let env = placelearn_harness::files::load_environment(exp.environment.path().unwrap()).unwrap();
    let dataset = placelearn_harness::simulate::build_dataset(
        &env,
        &c.settings,
        exp.file.seed,
        &placelearn_harness::progress::Silent,
    )
    .unwrap();
    (exp, dataset)
}

/// Writes a small experiment file into `dir` and returns its path. `body` is appended after the
/// header (name, title, environment, seed).
pub fn write_experiment(dir: &Path, name: &str, body: &str) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    let text = format!(
        "name = \"{name}\"\ntitle = \"test {name}\"\nenvironment = {:?}\nseed = 7\n{body}",
        office().display().to_string()
    );
    std::fs::write(&path, text).unwrap();
    path
}

/// A tiny two-condition study: 3 places × 4 grids, 10 runs of 6 train / 2 test.
pub const TINY_STUDY: &str = r#"
[settings.protocol]
places = ["lower-left-room", "upper-left-room", "left-of-table"]
datasets = 2
grids_per_place = 4
runs = 10
n_train = 6
n_test = 2

[settings.strategy]
scans_per_position = 9

[[sweep]]
key = "sonar.error"
values = [0.0, 0.3]
"#;
