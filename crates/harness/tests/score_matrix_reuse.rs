//! The score matrix computed once equals registering afresh inside every run.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::protocol::{ScoreMatrix, run_protocol};
use std::sync::atomic::{AtomicUsize, Ordering};

#[test]
fn matrix_lookup_equals_recomputing_in_each_run() {
    let dir = common::scratch("matrix-reuse");
    let path = common::write_experiment(&dir, "tiny", common::TINY_STUDY);
    let (exp, dataset) = common::second_condition_dataset(&path);
    let c = &exp.conditions[1];
    let geometry = c.settings.geometry();
    let metric = c.settings.metric();
    let window = c.settings.window();
    let matrix = ScoreMatrix::compute(&dataset, metric, window, &Silent).unwrap();
    let from_matrix = run_protocol(
        &dataset,
        &geometry,
        c.settings.protocol(),
        7,
        &|t: usize, s: usize| matrix.get(t, s),
    );
    let calls = AtomicUsize::new(0);
    let fresh = run_protocol(
        &dataset,
        &geometry,
        c.settings.protocol(),
        7,
        &|t: usize, s: usize| {
            calls.fetch_add(1, Ordering::Relaxed);
            metric
                .register_grids(&dataset.grids[t].grid, &dataset.grids[s].grid, window)
                .unwrap()
        },
    );
    assert_eq!(from_matrix, fresh);
    // Each run registers every test grid against every stored case.
    let p = c.settings.protocol();
    assert_eq!(calls.load(Ordering::Relaxed), p.runs * p.n_test * p.n_train);
    let _ = std::fs::remove_dir_all(dir);
}
