//! The score matrix, which searches each unordered pair once for both directions, holds exactly
//! the registration of every ordered pair, for both metrics.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::protocol::ScoreMatrix;
use placelearn_learner::Metric;

#[test]
fn every_cell_is_the_registration_of_its_ordered_pair() {
    let dir = common::scratch("matrix-pairs");
    let path = common::write_experiment(&dir, "tiny", common::TINY_STUDY);
    let (exp, dataset) = common::second_condition_dataset(&path);
    let c = &exp.conditions[1];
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
                    assert_eq!(matrix.get(i, j), want, "{} ({i}, {j})", metric.label());
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// Under compass error with a rotation window, every cell is the naive reference registration
/// over rotations of its ordered pair (score, shift, overlap and rotation), its heading
/// correction is that rotation, a prefix keeps both, and a window of no rotation is the
/// translation-only matrix.
#[test]
fn rotated_cells_are_the_naive_registration_over_rotations() {
    use placelearn_learner::{RegistrationWindow, RotationWindow, register_rotated_naive};
    let dir = common::scratch("matrix-rotated");
    let body = common::TINY_STUDY.replace(
        "[settings.strategy]",
        "[settings.robot]\ncompass_error_deg = 4.0\n\n[settings.strategy]",
    );
    let path = common::write_experiment(&dir, "tiny", &body);
    let (exp, dataset) = common::second_condition_dataset(&path);
    let _c = &exp.conditions[1];
    assert!(dataset.grids.iter().any(|g| g.compass_error_deg != 0.0));
    // A small window and three rotations each way keep the naive loop fast.
    let (window, rotations) = (RegistrationWindow::new(6, 6), RotationWindow::new(3.0, 1.0));
    let metric = Metric::default();
    let matrix =
        ScoreMatrix::compute_rotated(&dataset, metric, window, rotations, &Silent).unwrap();
    let n = dataset.grids.len();
    let mut turned = 0;
    // The naive loop is slow: the first three test grids against every stored grid.
    for i in 0..3 {
        for j in (0..n).filter(|&j| j != i) {
            let (a, b) = (&dataset.grids[i].grid, &dataset.grids[j].grid);
            let want = register_rotated_naive(a, b, &metric, window, &rotations).unwrap();
            assert_eq!(matrix.get(i, j), want.registration, "({i}, {j})");
            assert_eq!(matrix.heading_correction_deg(i, j), want.rotation_deg());
            turned += usize::from(want.rotation_deg() != 0.0);
        }
    }
    assert!(turned > 0, "no pair registered at a rotation");
    let prefix = matrix.prefix(n - 4);
    assert_eq!(
        prefix.heading_correction_deg(1, 0),
        matrix.heading_correction_deg(1, 0)
    );
    assert_eq!(prefix.get(2, 3), matrix.get(2, 3));
    let off =
        ScoreMatrix::compute_rotated(&dataset, metric, window, RotationWindow::off(), &Silent)
            .unwrap();
    let plain = ScoreMatrix::compute(&dataset, metric, window, &Silent).unwrap();
    for i in 0..n {
        for j in (0..n).filter(|&j| j != i) {
            assert_eq!(off.get(i, j), plain.get(i, j));
            assert_eq!(off.heading_correction_deg(i, j), 0.0);
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}
