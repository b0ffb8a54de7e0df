//! Property test: the pruned search over cases returns exactly the exhaustive loop's nearest
//! case (highest score, ties to the lowest index), for both metrics, on random libraries with
//! repeated cases (ties across cases) and random windows.

use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
use placelearn_learner::{
    Metric, PlaceLibrary, RegistrationWindow, log_odds_threshold, nearest_case,
    nearest_case_exhaustive,
};
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Library {
    tau: f32,
    query: EvidenceGrid,
    cases: Vec<EvidenceGrid>,
    window: RegistrationWindow,
}

/// A grid of random cells: prior, confident either way, unsure, or on the class boundary.
fn grid(geometry: GridGeometry, tau: f32, prior_weight: u32) -> BoxedStrategy<EvidenceGrid> {
    let t = log_odds_threshold(tau);
    let cell = prop_oneof![
        prior_weight => Just(0.0f32),
        3 => t..4.0f32,
        3 => -4.0f32..-t,
        1 => -4.0f32..4.0,
        1 => prop::sample::select(vec![t, -t, t.next_up(), -t.next_up()]),
    ];
    prop::collection::vec(cell, geometry.cells())
        .prop_map(move |v| {
            EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, v).unwrap()
        })
        .boxed()
}

fn library() -> impl Strategy<Value = Library> {
    // Tiny grids (where bounds are often tight, so cases tie on bound and score) and larger ones.
    let shape = prop_oneof![
        2 => (1usize..=3, 1usize..=3),
        1 => (1usize..=12, prop_oneof![1usize..=12, 62usize..=68]),
    ];
    let tau = prop_oneof![Just(2.0f32 / 3.0), 0.2f32..0.9];
    (shape, tau, prop_oneof![Just(1u32), Just(5), Just(25)]).prop_flat_map(
        |((rows, cols), tau, prior)| {
            let geometry = GridGeometry {
                rows,
                cols,
                cell_m: 0.1,
            };
            let g = grid(geometry, tau, prior);
            let distinct = prop::collection::vec(g.clone(), 1..6);
            // Case list: indices into the distinct grids, with repeats, and sometimes the query.
            let picks = prop::collection::vec(0usize..8, 1..14);
            let window = (0..=rows + 2, 0..=cols + 2);
            (g, distinct, picks, window).prop_map(move |(query, distinct, picks, (wr, wc))| {
                let cases = picks
                    .iter()
                    .map(|&k| distinct.get(k).unwrap_or(&query).clone())
                    .collect();
                Library {
                    tau,
                    query,
                    cases,
                    window: RegistrationWindow::new(wr, wc),
                }
            })
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn pruned_search_equals_exhaustive(lib in library()) {
        for metric in [Metric::Ternary { tau: lib.tau }, Metric::MoravecBlackwell] {
            let query = metric.prepare(&lib.query);
            let cases: Vec<_> = lib.cases.iter().map(|g| metric.prepare(g)).collect();
            let exhaustive = nearest_case_exhaustive(metric, lib.window, &query, &cases).unwrap();
            let pruned = nearest_case(metric, lib.window, &query, &cases).unwrap();
            prop_assert_eq!(pruned, exhaustive, "{}", metric.label());
            prop_assert!(exhaustive.is_some());

            let mut library = PlaceLibrary::new(metric, lib.window).unwrap();
            for (i, g) in lib.cases.iter().enumerate() {
                library.add(format!("place {}", i % 3), Point2::new(i as f64, 0.0), g.clone()).unwrap();
            }
            prop_assert_eq!(
                library.recognize_pruned(&lib.query).unwrap(),
                library.recognize(&lib.query).unwrap()
            );
        }
    }
}

#[test]
fn no_cases_and_mismatched_preparations() {
    let geometry = GridGeometry {
        rows: 4,
        cols: 4,
        cell_m: 0.1,
    };
    let g = EvidenceGrid::new(geometry, Point2::new(0.0, 0.0)).unwrap();
    let (t, mb) = (Metric::default(), Metric::MoravecBlackwell);
    let w = RegistrationWindow::new(2, 2);
    assert_eq!(nearest_case(t, w, &t.prepare(&g), &[]).unwrap(), None);
    let err = nearest_case(t, w, &t.prepare(&g), &[mb.prepare(&g)]).unwrap_err();
    assert!(err.to_string().contains("moravec-blackwell"), "{err}");
    let other = Metric::Ternary { tau: 0.5 };
    assert!(nearest_case(t, w, &t.prepare(&g), &[other.prepare(&g)]).is_err());
    let empty = PlaceLibrary::new(t, w).unwrap();
    assert!(empty.recognize_pruned(&g).is_err());
}
