//! F by FFT correlation equals the naive ternary score at every shift of the window, and its
//! best registration equals `register_naive` and `register_ternary` (score, shift, overlap);
//! the FFT recogniser answers exactly as the evidence-grid library with F.

mod common;

use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
use placelearn_learner::baselines::{FftCorrelationLibrary, TernaryCorrelator};
use placelearn_learner::{
    CellMatch, Metric, PlaceLibrary, PlaceRecognizer, RegistrationWindow, TernaryGrid,
    TernaryMatch, log_odds_threshold, register_naive, register_ternary,
};
use proptest::prelude::*;

/// The obviously-right score at one shift: Σ F over the overlapping cells.
fn naive_score(short: &EvidenceGrid, stored: &EvidenceGrid, tau: f32, dr: i32, dc: i32) -> f64 {
    let f = TernaryMatch { tau };
    let mut score = 0.0;
    for r in 0..short.rows() as i32 {
        for c in 0..short.cols() as i32 {
            let (rs, cs) = (r + dr, c + dc);
            if rs >= 0 && cs >= 0 && rs < short.rows() as i32 && cs < short.cols() as i32 {
                score += f.cell_score(
                    short.log_odds_at(r as usize, c as usize),
                    stored.log_odds_at(rs as usize, cs as usize),
                );
            }
        }
    }
    score
}

/// A cell: at the prior, confident either way, anywhere, or on (or one ulp off) the threshold.
fn cell(t: f32) -> BoxedStrategy<f32> {
    prop_oneof![
        3 => Just(0.0f32),
        3 => t..4.0f32,
        3 => -4.0f32..-t,
        2 => -4.0f32..4.0,
        1 => prop::sample::select(vec![t, -t, t.next_up(), t.next_down(), -t.next_up(), -t.next_down()]),
    ]
    .boxed()
}

fn grids_and_window() -> impl Strategy<Value = (f32, EvidenceGrid, EvidenceGrid, RegistrationWindow)>
{
    let tau = prop_oneof![Just(2.0f32 / 3.0), 0.05f32..0.95];
    (tau, 1usize..=13, 1usize..=13).prop_flat_map(|(tau, rows, cols)| {
        let geometry = GridGeometry {
            rows,
            cols,
            cell_m: 0.15,
        };
        let t = log_odds_threshold(tau);
        let grid = prop::collection::vec(cell(t), rows * cols).prop_map(move |v| {
            EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, v).unwrap()
        });
        let window = (0..=rows + 2, 0..=cols + 2).prop_map(|(r, c)| RegistrationWindow::new(r, c));
        (Just(tau), grid.clone(), grid, window)
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn fft_scores_equal_the_naive_score_at_every_shift(
        (tau, short, stored, window) in grids_and_window()
    ) {
        let correlator = TernaryCorrelator::new(*short.geometry(), tau, window).unwrap();
        let surface = correlator
            .scores(&correlator.spectrum(&short).unwrap(), &correlator.spectrum(&stored).unwrap())
            .unwrap();
        let geometry = short.geometry();
        prop_assert_eq!(surface.row_shifts(), window.row_shifts(geometry));
        prop_assert_eq!(surface.col_shifts(), window.col_shifts(geometry));
        for dr in window.row_shifts(geometry) {
            for dc in window.col_shifts(geometry) {
                let fft = surface.at(dr, dc).unwrap() as f64;
                prop_assert_eq!(fft, naive_score(&short, &stored, tau, dr, dc), "shift ({}, {})", dr, dc);
            }
        }
        let best = surface.best();
        prop_assert_eq!(best, register_naive(&short, &stored, &TernaryMatch { tau }, window).unwrap());
        let fast = register_ternary(
            &TernaryGrid::new(&short, tau).unwrap(),
            &TernaryGrid::new(&stored, tau).unwrap(),
            window,
        )
        .unwrap();
        prop_assert_eq!(best, fast);
    }
}

#[test]
fn fft_registration_equals_the_fast_path_on_sonar_room_grids() {
    let geometry = GridGeometry::default();
    let window = RegistrationWindow::half_grid(&geometry);
    let metric = Metric::default();
    let tau = 2.0 / 3.0;
    let set = common::dataset(geometry, 3, 3, 0.15, 7);
    let correlator = TernaryCorrelator::new(geometry, tau, window).unwrap();
    let spectra: Vec<_> = set
        .iter()
        .map(|(_, _, g)| correlator.spectrum(g).unwrap())
        .collect();
    let mut nonzero = 0;
    for (i, (_, _, a)) in set.iter().enumerate() {
        for (j, (_, _, b)) in set.iter().enumerate() {
            let fft = correlator.register(&spectra[i], &spectra[j]).unwrap();
            assert_eq!(
                fft,
                metric.register_grids(a, b, window).unwrap(),
                "pair {i}, {j}"
            );
            nonzero += usize::from(fft.shift_rows != 0 || fft.shift_cols != 0);
        }
    }
    // The pairs are not trivial: most best shifts are not (0, 0).
    assert!(nonzero > 40, "{nonzero} of 81 pairs shifted");
    // One pair against the naive loop too (the full window is slow naively).
    let (a, b) = (&set[0].2, &set[1].2);
    assert_eq!(
        correlator.register_grids(a, b).unwrap(),
        register_naive(a, b, &TernaryMatch { tau }, window).unwrap()
    );
}

#[test]
fn the_fft_library_answers_as_the_evidence_grid_library() {
    let geometry = GridGeometry::default();
    let window = RegistrationWindow::new(20, 20);
    let data = common::sensed_dataset(geometry, 4, 4, 0.3, 11);
    let mut fft = FftCorrelationLibrary::new(2.0 / 3.0, window).unwrap();
    let mut library = PlaceLibrary::new(Metric::default(), window).unwrap();
    for (place, case) in data.iter().step_by(2) {
        let name = format!("room-{place}");
        fft.store(&name, case).unwrap();
        PlaceRecognizer::store(&mut library, &name, case).unwrap();
    }
    assert_eq!(fft.stored_cases(), 8);
    for (_, case) in data.iter().skip(1).step_by(2) {
        let a = fft.recognize(case).unwrap();
        let b = PlaceRecognizer::recognize(&library, case).unwrap();
        assert_eq!(a, b);
        assert!(a.estimated_position.is_some());
    }
    // Another geometry is refused, not mis-scored.
    let small = GridGeometry {
        rows: 32,
        ..geometry
    };
    let other = placelearn_learner::SensedCase::new(
        EvidenceGrid::new(small, Point2::new(0.0, 0.0)).unwrap(),
        vec![],
    )
    .unwrap();
    assert!(fft.recognize(&other).is_err());
    assert!(fft.store("x", &other).is_err());
}
