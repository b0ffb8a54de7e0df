//! The learning-curve protocol and the place library recognise by the same rule: on a real
//! simulated dataset, the protocol's answer after the last stored case equals what a
//! `PlaceLibrary` holding the same cases in the same order says, place, case, score and
//! position estimate.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::protocol::{ScoreMatrix, partition, recognition_trace};
use placelearn_learner::{PlaceLibrary, estimated_position};

#[test]
fn protocol_and_library_give_the_same_answers() {
    let dir = common::scratch("one-rule");
    let path = common::write_experiment(&dir, "tiny", common::TINY_STUDY);
    let (exp, dataset) = common::second_condition_dataset(&path);
    let c = &exp.conditions[1];
    let (metric, window, geometry) = (
        c.settings.metric(),
        c.settings.window(),
        c.settings.geometry(),
    );
    let matrix = ScoreMatrix::compute(&dataset, metric, window, &Silent).unwrap();
    let pool: Vec<usize> = (0..dataset.grids.len()).collect();
    let mut compared = 0;
    for run in 0..c.settings.protocol().runs {
        let (test, train) = partition(&pool, c.settings.protocol(), exp.file.seed, 0, run);
        let mut library = PlaceLibrary::new(metric, window).unwrap();
        for &j in &train {
            let g = &dataset.grids[j];
            library
                .add(dataset.places[g.place].clone(), g.position, g.grid.clone())
                .unwrap();
        }
        for &t in &test {
            let offers: Vec<_> = train.iter().map(|&j| (j, matrix.get(t, j))).collect();
            let trace = recognition_trace(&offers);
            let (winner, reg) = *trace.last().unwrap();
            let found = library.recognize(&dataset.grids[t].grid).unwrap();
            assert_eq!(train[found.case_index], winner, "run {run}, test {t}");
            assert_eq!(found.registration, reg);
            assert_eq!(found.place, dataset.places[dataset.grids[winner].place]);
            let estimate = estimated_position(dataset.grids[winner].position, &reg, &geometry);
            assert_eq!(found.estimated_position, estimate);
            compared += 1;
        }
    }
    assert_eq!(compared, 10 * 2);
    let _ = std::fs::remove_dir_all(dir);
}
