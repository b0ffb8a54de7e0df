//! The crate layering (ARCHITECTURE.md, "Invariants"), read from the manifests:
//! `cli → harness → learner → grid`, `harness → sim → grid`; `sim` and `learner` never depend on
//! each other; `grid` and `learner` know no parry2d geometry; only `harness` (and the binaries)
//! use toml, csv, plotters or the image and YAML decoders (png, yaml-rust2); only the binaries
//! (`cli`, `xtask`) use anyhow and clap.

use std::path::Path;

fn dependencies(crate_dir: &str) -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let text = std::fs::read_to_string(root.join(crate_dir).join("Cargo.toml")).unwrap();
    let manifest: toml::Table = text.parse().unwrap();
    manifest
        .get("dependencies")
        .and_then(|d| d.as_table())
        .map(|t| t.keys().cloned().collect())
        .unwrap_or_default()
}

fn assert_none(crate_dir: &str, forbidden: &[&str]) {
    let deps = dependencies(crate_dir);
    for f in forbidden {
        assert!(
            !deps.iter().any(|d| d == f),
            "{crate_dir} must not depend on {f}; it has {deps:?}"
        );
    }
}

const IO_CRATES: [&str; 5] = ["toml", "csv", "plotters", "png", "yaml-rust2"];

#[test]
fn grid_is_the_bottom_layer() {
    assert_none(
        "crates/grid",
        &[
            "placelearn-sim",
            "placelearn-learner",
            "placelearn-harness",
            "parry2d",
        ],
    );
    assert_none("crates/grid", &IO_CRATES);
}

#[test]
fn sim_and_learner_do_not_know_each_other() {
    assert_none("crates/sim", &["placelearn-learner", "placelearn-harness"]);
    assert_none(
        "crates/learner",
        &["placelearn-sim", "placelearn-harness", "parry2d"],
    );
}

#[test]
fn only_harness_and_xtask_touch_files_formats() {
    for c in ["crates/grid", "crates/sim", "crates/learner"] {
        assert_none(c, &IO_CRATES);
    }
    let harness = dependencies("crates/harness");
    for needed in ["placelearn-sim", "placelearn-learner", "placelearn-grid"] {
        assert!(
            harness.iter().any(|d| d == needed),
            "harness should depend on {needed}"
        );
    }
}

const LIBRARIES: [&str; 4] = [
    "crates/grid",
    "crates/sim",
    "crates/learner",
    "crates/harness",
];

#[test]
fn only_binaries_use_anyhow_and_clap() {
    for c in LIBRARIES {
        assert_none(c, &["anyhow", "clap"]);
    }
    for binary in ["crates/cli", "xtask"] {
        let deps = dependencies(binary);
        assert!(deps.iter().any(|d| d == "clap"), "{binary}: {deps:?}");
    }
    assert!(
        dependencies("crates/cli")
            .iter()
            .any(|d| d == "placelearn-harness"),
        "the CLI is built on the harness"
    );
    assert_none("crates/harness", &["placelearn-cli"]);
}

#[test]
fn the_check_can_fail() {
    // The reader sees real dependencies: the simulator does use parry2d.
    assert!(dependencies("crates/sim").iter().any(|d| d == "parry2d"));
}
