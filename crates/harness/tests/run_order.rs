//! A reproduction runs a study whose grids can be cut from another study's after that study, and
//! otherwise in file order.

use placelearn_harness::experiment::Scale;
use placelearn_harness::ops::load_all;
use placelearn_harness::study::run_order;
use std::path::Path;

#[test]
fn the_competing_cases_control_runs_after_the_study_it_is_cut_from() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let experiments = load_all(&root.join("experiments"), Scale::Quick).unwrap();
    let names: Vec<&str> = experiments.iter().map(|e| e.name()).collect();
    let order: Vec<&str> = run_order(&experiments).iter().map(|&i| names[i]).collect();
    let at = |name: &str| order.iter().position(|n| *n == name).unwrap();
    // Its k = 32 grids are the first 32 places of scaling-fixed-extent's k = 64 (the same
    // worlds, places, grids and seeds), so it waits for them; in file order it comes first.
    let file = |name: &str| names.iter().position(|n| *n == name).unwrap();
    assert!(file("scaling-competitors") < file("scaling-fixed-extent"));
    assert_eq!(at("scaling-competitors"), at("scaling-fixed-extent") + 1);
    // Every other study keeps file order.
    let others: Vec<&str> = order
        .iter()
        .copied()
        .filter(|n| *n != "scaling-competitors")
        .collect();
    let in_file: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| *n != "scaling-competitors")
        .collect();
    assert_eq!(others, in_file);
}
