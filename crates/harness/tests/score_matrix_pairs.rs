//! The score matrix, which searches each unordered pair once for both directions, holds exactly
//! the registration of every ordered pair, for both metrics.

mod common;

use placelearn_harness::build_dataset;
use placelearn_harness::load_environment;
use placelearn_harness::progress::Silent;
use placelearn_harness::{Experiment, Scale, ScoreMatrix};
use placelearn_learner::Metric;

#[test]
fn every_cell_is_the_registration_of_its_ordered_pair() {
    let dir = common::scratch("matrix-pairs");
    let path = common::write_experiment(&dir, "tiny", common::TINY_STUDY);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let c = &exp.conditions[1];
    let env = load_environment(exp.environment.path().unwrap()).unwrap();
    let dataset = build_dataset(&env, &c.settings, exp.file.seed, &Silent).unwrap();
    let window = c.settings.window();
    for metric in [Metric::default(), Metric::MoravecBlackwell] {
        let matrix = ScoreMatrix::compute(&dataset, metric, window, &Silent).unwrap();
        let prepared: Vec<_> = dataset
            .grids
            .iter()
            .map(|g| metric.prepare(&g.grid))
            .collect();
        assert_eq!(matrix.len(), prepared.len());
        for (i, a) in prepared.iter().enumerate() {
            for (j, b) in prepared.iter().enumerate() {
                if i != j {
                    let want = metric.register(a, b, window).unwrap();
                    assert_eq!(*matrix.get(i, j), want, "{} ({i}, {j})", metric.label());
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}
