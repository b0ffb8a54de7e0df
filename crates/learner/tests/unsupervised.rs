//! Unsupervised place learning on synthetic rooms: identical grids join one place, the
//! threshold's extremes, distinct rooms revisited are found exactly, and expectations.

use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
use placelearn_learner::{Metric, RegistrationWindow, UnsupervisedLearner, UnsupervisedParams};

const SIDE: usize = 32;
const CELL: f64 = 0.25;

fn geometry() -> GridGeometry {
    GridGeometry {
        rows: SIDE,
        cols: SIDE,
        cell_m: CELL,
    }
}

/// Room `kind` (distinct sizes and a pillar) seen by a robot standing `(dr, dc)` cells from the
/// room's reference point: occupied walls, empty inside, unknown outside.
fn room(kind: usize, dr: i32, dc: i32) -> EvidenceGrid {
    let (h, w) = [(14, 20), (22, 10), (8, 8)][kind];
    let pillar = [(3, 3), (5, 6), (2, 4)][kind];
    let (top, left) = ((SIDE as i32 - h) / 2 - dr, (SIDE as i32 - w) / 2 - dc);
    let mut cells = vec![0.0f32; SIDE * SIDE];
    for r in 0..h {
        for c in 0..w {
            let (gr, gc) = (top + r, left + c);
            if gr < 0 || gc < 0 || gr >= SIDE as i32 || gc >= SIDE as i32 {
                continue;
            }
            let wall = r == 0 || c == 0 || r == h - 1 || c == w - 1 || (r, c) == pillar;
            cells[gr as usize * SIDE + gc as usize] = if wall { 3.0 } else { -3.0 };
        }
    }
    EvidenceGrid::from_log_odds(geometry(), Point2::new(0.0, 0.0), 4.0, cells).unwrap()
}

fn learner(threshold: f64) -> UnsupervisedLearner {
    UnsupervisedLearner::new(
        Metric::default(),
        UnsupervisedParams {
            threshold,
            window: RegistrationWindow::half_grid(&geometry()),
            expectation_half_cells: 3,
        },
    )
    .unwrap()
}

/// A tour over the three rooms: (room, robot offset in cells) per stop, and the odometry.
fn tour() -> Vec<(usize, i32, i32)> {
    vec![
        (0, 0, 0),
        (1, 1, -1),
        (2, 0, 1),
        (0, -2, 2),
        (1, 2, 0),
        (2, -1, 0),
        (0, 1, -2),
        (1, -1, 1),
        (2, 1, 1),
    ]
}

/// Odometry between stops: room `k`'s reference point sits at `(10 k, 0)` m, and a robot at
/// offset `(dr, dc)` cells stands `(dc·CELL, −dr·CELL)` from it.
fn odometry(stops: &[(usize, i32, i32)], i: usize) -> (f64, f64) {
    let at =
        |(k, dr, dc): (usize, i32, i32)| (10.0 * k as f64 + dc as f64 * CELL, -(dr as f64) * CELL);
    if i == 0 {
        return (0.0, 0.0);
    }
    let (a, b) = (at(stops[i - 1]), at(stops[i]));
    (b.0 - a.0, b.1 - a.1)
}

fn run(l: &mut UnsupervisedLearner, expectations: bool) -> Vec<placelearn_learner::StopOutcome> {
    let stops = tour();
    (0..stops.len())
        .map(|i| {
            let (k, dr, dc) = stops[i];
            l.observe(&room(k, dr, dc), odometry(&stops, i), expectations)
                .unwrap()
        })
        .collect()
}

#[test]
fn identical_grids_join_one_place() {
    let mut l = learner(0.5);
    for _ in 0..3 {
        l.observe(&room(1, 0, 0), (0.0, 0.0), false).unwrap();
    }
    assert_eq!(l.places(), 1);
    assert_eq!(l.cases().len(), 3);
    assert!(l.cases().iter().all(|c| c.offset_m == (0.0, 0.0)));
}

#[test]
fn distinct_rooms_revisited_are_found_exactly() {
    let mut l = learner(0.5);
    let out = run(&mut l, false);
    let places: Vec<usize> = out.iter().map(|o| o.place).collect();
    assert_eq!(places, vec![0, 1, 2, 0, 1, 2, 0, 1, 2]);
    assert_eq!(out.iter().filter(|o| o.new_place).count(), 3);
    // The map has the route's edges: 0–1, 1–2, 2–0, each three or two times.
    let edges: Vec<(usize, usize, usize)> = l
        .map()
        .edges()
        .iter()
        .map(|e| (e.a, e.b, e.count))
        .collect();
    assert_eq!(edges, vec![(0, 1, 3), (1, 2, 3), (0, 2, 2)]);
    // Offsets follow the robot within its room: stop 3 stands at (−2, 2) cells of room 0.
    assert_eq!(l.cases()[3].offset_m, (2.0 * CELL, 2.0 * CELL));
    // Recognition without learning.
    assert_eq!(l.recognize(&room(2, 2, -2)).unwrap().map(|r| r.0), Some(2));
}

#[test]
fn the_threshold_extremes_make_every_stop_new_or_one_place() {
    let mut all_new = learner(1.01);
    run(&mut all_new, false);
    assert_eq!(all_new.places(), tour().len());
    let mut one = learner(-1.01);
    run(&mut one, false);
    assert_eq!(one.places(), 1);
}

#[test]
fn expectations_change_nothing_when_the_fallback_always_runs() {
    let (mut with, mut without) = (learner(1.01), learner(1.01));
    let a = run(&mut with, true);
    let b = run(&mut without, false);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(
            (x.place, x.new_place, x.normalised),
            (y.place, y.new_place, y.normalised)
        );
        assert!(!x.expected);
        assert!(x.registrations >= y.registrations);
    }
}

#[test]
fn expectations_find_the_same_places_with_fewer_registrations() {
    let (mut with, mut without) = (learner(0.5), learner(0.5));
    let a = run(&mut with, true);
    let b = run(&mut without, false);
    let places =
        |o: &[placelearn_learner::StopOutcome]| o.iter().map(|s| s.place).collect::<Vec<_>>();
    assert_eq!(places(&a), places(&b));
    // Once the loop is known (stops 4…), the expected successor is accepted.
    assert!(a[4..].iter().all(|s| s.expected), "{a:?}");
    let total = |o: &[placelearn_learner::StopOutcome],
                 f: fn(&placelearn_learner::StopOutcome) -> usize| {
        o.iter().map(f).sum::<usize>()
    };
    assert!(total(&a, |s| s.registrations) < total(&b, |s| s.registrations));
    assert!(total(&a, |s| s.shifts) * 3 < total(&b, |s| s.shifts));
}
