//! Log-odds correlation by FFT (nominating shifts, the direct sum deciding) equals the
//! obviously-right exhaustive loop, `register_naive` with the log-odds product, exactly: score,
//! shift and overlap, on random grids, sizes and windows (ties included: many cells are unknown
//! or share a value).

use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
use placelearn_learner::baselines::{LogOddsCorrelator, LogOddsProduct, correlation_at};
use placelearn_learner::{RegistrationWindow, register_naive};
use proptest::prelude::*;

/// A cell: unknown, one of a few repeated values (ties), or anywhere.
fn cell() -> BoxedStrategy<f32> {
    prop_oneof![
        4 => Just(0.0f32),
        2 => prop::sample::select(vec![-1.0f32, 1.0, 2.5]),
        3 => -4.0f32..4.0,
    ]
    .boxed()
}

fn grids_and_window() -> impl Strategy<Value = (EvidenceGrid, EvidenceGrid, RegistrationWindow)> {
    (1usize..=14, 1usize..=14).prop_flat_map(|(rows, cols)| {
        let geometry = GridGeometry {
            rows,
            cols,
            cell_m: 0.15,
        };
        let grid = prop::collection::vec(cell(), rows * cols).prop_map(move |v| {
            EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, v).unwrap()
        });
        let window = (0..=rows + 2, 0..=cols + 2).prop_map(|(r, c)| RegistrationWindow::new(r, c));
        (grid.clone(), grid, window)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn fft_registration_equals_the_naive_loop((short, stored, window) in grids_and_window()) {
        let correlator = LogOddsCorrelator::new(*short.geometry(), window).unwrap();
        let (s, l) = (correlator.spectrum(&short).unwrap(), correlator.spectrum(&stored).unwrap());
        let fast = correlator.register(&s, &l).unwrap();
        let naive = register_naive(&short, &stored, &LogOddsProduct, window).unwrap();
        prop_assert_eq!(fast, naive);
        // Every FFT score lies within the stated tolerance of the direct sum.
        let tol = correlator.tolerance(&s, &l);
        for (dr, dc, score) in correlator.fft_scores(&s, &l).unwrap() {
            let direct = correlation_at(&short, &stored, dr, dc);
            prop_assert!((score - direct).abs() <= tol, "({}, {}): {} vs {}", dr, dc, score, direct);
        }
    }
}
