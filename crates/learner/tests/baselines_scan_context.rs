//! Scan Context-style descriptors: a grid turned by whole sectors (quarter turns of the grid)
//! has distance exactly zero at the right shift; the ring-key prefilter with k = every case
//! returns the exhaustive nearest neighbour; the method tells clearly different rooms apart.

mod common;

use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
use placelearn_learner::PlaceRecognizer;
use placelearn_learner::baselines::{PolarLayout, ScanContextLibrary, ScanContextParams};

/// The grid turned a quarter counter-clockwise about its centre (square grids only): the cell
/// at offset (x, y) from the centre moves to (−y, x).
fn quarter_turn(grid: &EvidenceGrid) -> EvidenceGrid {
    let n = grid.rows();
    assert_eq!(n, grid.cols());
    let mut v = vec![0.0f32; n * n];
    for r in 0..n {
        for c in 0..n {
            v[(n - 1 - c) * n + r] = grid.log_odds_at(r, c);
        }
    }
    EvidenceGrid::from_log_odds(*grid.geometry(), grid.centre(), grid.clamp_log_odds(), v).unwrap()
}

#[test]
fn a_grid_turned_by_quarter_turns_has_distance_zero_at_the_turn_in_sectors() {
    let geometry = GridGeometry::default();
    // A robot off-centre in a room: nothing is symmetric.
    let room = common::Room {
        x0: 0.0,
        y0: 0.0,
        x1: 5.0,
        y1: 3.5,
    };
    let grid = room.grid(geometry, Point2::new(1.3, 2.1));
    for sectors in [60usize, 8, 72] {
        let params = ScanContextParams {
            sectors,
            ..Default::default()
        };
        let layout = PolarLayout::new(&params, geometry).unwrap();
        let stored = layout.describe(&grid).unwrap();
        let mut turned = grid.clone();
        for quarters in 1..4 {
            turned = quarter_turn(&turned);
            let query = layout.describe(&turned).unwrap();
            let turn = quarters * sectors / 4;
            // Exactly the stored columns, shifted.
            assert_eq!(
                query,
                stored.rotated(turn),
                "{sectors} sectors, {quarters}/4"
            );
            assert_eq!(query.distance_at_shift(&stored, turn), 0.0);
            assert_eq!(query.distance(&stored).unwrap(), (0.0, turn));
            // And no other shift is that close.
            let off = query.distance_at_shift(&stored, (turn + 1) % sectors);
            assert!(
                off > 0.0,
                "{sectors} sectors: shift {} gives {off}",
                turn + 1
            );
            // The ring key does not depend on the turn.
            for (a, b) in query.ring_key().iter().zip(stored.ring_key()) {
                assert!((a - b).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn the_prefilter_with_every_case_returns_the_exhaustive_nearest_neighbour() {
    let geometry = GridGeometry::default();
    let data = common::sensed_dataset(geometry, 6, 5, 0.15, 3);
    let (train, test): (Vec<_>, Vec<_>) = data.iter().enumerate().partition(|(i, _)| i % 3 != 0);
    let library = |candidates| {
        let mut lib = ScanContextLibrary::new(ScanContextParams {
            candidates,
            ..Default::default()
        })
        .unwrap();
        for (_, (place, case)) in &train {
            lib.store(&format!("room-{place}"), case).unwrap();
        }
        lib
    };
    let n = train.len();
    let all = library(None);
    let exactly_all = library(Some(n));
    let more_than_all = library(Some(10 * n));
    let one = library(Some(1));
    let mut differs_with_one = 0;
    for (_, (_, case)) in &test {
        let query = all.describe(case.grid()).unwrap();
        // The exhaustive answer, computed here: highest similarity, ties to the lower index.
        let distances: Vec<f64> = all
            .descriptors()
            .map(|stored| query.distance(stored).unwrap().0)
            .collect();
        let exhaustive = (0..n)
            .min_by(|&a, &b| {
                (1.0 - distances[b])
                    .total_cmp(&(1.0 - distances[a]))
                    .then(a.cmp(&b))
            })
            .unwrap();
        for lib in [&all, &exactly_all, &more_than_all] {
            let found = lib.best_match(&query).unwrap();
            assert_eq!(found.case_index, exhaustive);
            assert_eq!(found.distance, distances[exhaustive]);
            let guess = lib.recognize(case).unwrap();
            assert_eq!(guess.case_index, Some(exhaustive));
            assert_eq!(guess.score, 1.0 - distances[exhaustive]);
        }
        // With one candidate the answer is the nearest ring key, whatever its full distance.
        let nearest_key = (0..n)
            .min_by(|&a, &b| {
                let ka = query.ring_key_distance_sq(all.descriptors().nth(a).unwrap());
                let kb = query.ring_key_distance_sq(all.descriptors().nth(b).unwrap());
                ka.total_cmp(&kb).then(a.cmp(&b))
            })
            .unwrap();
        let found = one.best_match(&query).unwrap();
        assert_eq!(found.case_index, nearest_key);
        differs_with_one += usize::from(nearest_key != exhaustive);
    }
    // The check above is not vacuous: the prefilter alone often picks another case.
    assert!(
        differs_with_one > 0,
        "k = 1 always agreed with the exhaustive search"
    );
}

#[test]
fn scan_context_tells_clearly_different_rooms_apart() {
    let geometry = GridGeometry::default();
    let data = common::distinct_rooms(geometry, 8, 0.3, 0.15, 21);
    let mut lib = ScanContextLibrary::new(ScanContextParams::default()).unwrap();
    for (place, case) in data.iter().step_by(2) {
        lib.store(&format!("room-{place}"), case).unwrap();
    }
    for (place, case) in data.iter().skip(1).step_by(2) {
        let guess = lib.recognize(case).unwrap();
        assert_eq!(guess.place, format!("room-{place}"));
        assert!((0.0..=1.0).contains(&guess.score), "{}", guess.score);
        let stored = &data[2 * guess.case_index.unwrap()].1;
        assert_eq!(guess.estimated_position, Some(stored.position()));
    }
}
