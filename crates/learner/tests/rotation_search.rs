//! Registration over rotation and translation: the pruned ternary search equals the exhaustive
//! search over rotations and the naive reference exactly (property tests, on room-like grids
//! rotated by random angles and on random grids), the Moravec/Blackwell path equals its naive
//! reference, and a window of no rotation is today's registration bit for bit.

mod common;

use common::pattern;
use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
use placelearn_learner::{
    Metric, MoravecBlackwellMatch, PlaceLibrary, RegistrationWindow, RotationWindow, TernaryMatch,
    log_odds_threshold, register_rotated_naive,
};
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Case {
    tau: f32,
    short: EvidenceGrid,
    stored: EvidenceGrid,
    window: RegistrationWindow,
    rotations: RotationWindow,
}

/// Rotation windows of up to 6 steps each way, steps of 0.5° to 7°, sometimes a window that is
/// not a multiple of the step, sometimes no rotation at all.
fn rotations() -> impl Strategy<Value = RotationWindow> {
    let step = prop_oneof![Just(1.0f64), Just(2.5), Just(0.5), 0.5f64..7.0];
    (step, 0u32..=6, 0.0f64..0.99).prop_map(|(step, k, extra)| {
        if k == 0 {
            RotationWindow::off()
        } else {
            RotationWindow::new(step * (f64::from(k) + extra), step)
        }
    })
}

/// Deterministic speckle: a few cells set to confident, boundary or prior values.
fn speckle(grid: &EvidenceGrid, tau: f32, seed: u64, per_mille: u64) -> EvidenceGrid {
    let t = log_odds_threshold(tau);
    let mut state = seed | 1;
    let values = grid
        .log_odds()
        .iter()
        .map(|&l| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            match state % 1000 {
                x if x >= per_mille => l,
                x => [3.5, -3.5, t, -t.next_up(), 0.0][(x % 5) as usize],
            }
        })
        .collect();
    EvidenceGrid::from_log_odds(*grid.geometry(), grid.centre(), 4.0, values).unwrap()
}

/// A room pattern seen twice: the short-term copy shifted, turned by up to ±12° about its centre
/// and speckled (or, when `same` is false, another room).
fn room_case() -> impl Strategy<Value = Case> {
    let shape = prop_oneof![(10usize..=22, 10usize..=26), (8usize..=12, 60usize..=70)];
    let tau = prop_oneof![Just(2.0f32 / 3.0), 0.3f32..0.9];
    (shape, tau, any::<u64>(), any::<bool>(), rotations()).prop_flat_map(
        |((rows, cols), tau, seed, same, rotations)| {
            let geometry = GridGeometry {
                rows,
                cols,
                cell_m: 0.15,
            };
            let (r, c) = (rows as i64, cols as i64);
            let room = (1..r / 3, 1..c / 3, r / 2..=r - 2, c / 2..=c - 2);
            let turn = -12.0f64..12.0;
            let shift = (-2i64..=2, -3i64..=3);
            let window = (0..=rows / 2, 0..=cols / 2);
            (room, turn, shift, window).prop_map(
                move |((top, left, h, w), turn, (dr, dc), (wr, wc))| {
                    let stored = speckle(&pattern(geometry, top, left, h, w), tau, seed, 20);
                    let short = if same {
                        pattern(geometry, top + dr, left + dc, h, w)
                    } else {
                        pattern(geometry, left % r, top % c, w.min(r - 1), h.min(c - 1))
                    };
                    let short = short.rotated_about_centre(turn.to_radians()).unwrap();
                    Case {
                        tau,
                        short: speckle(&short, tau, seed.wrapping_add(3), 20),
                        stored,
                        window: RegistrationWindow::new(wr, wc),
                        rotations,
                    }
                },
            )
        },
    )
}

/// Grids of random cells (many exact ties).
fn random_case() -> impl Strategy<Value = Case> {
    let shape = prop_oneof![(1usize..=9, 1usize..=12), (3usize..=6, 62usize..=68)];
    let cell = prop_oneof![
        4 => Just(0.0f32),
        2 => Just(3.0f32),
        2 => Just(-3.0f32),
        1 => -4.0f32..4.0,
    ];
    (shape, rotations()).prop_flat_map(move |((rows, cols), rotations)| {
        let geometry = GridGeometry {
            rows,
            cols,
            cell_m: 0.15,
        };
        let grid = prop::collection::vec(cell.clone(), rows * cols).prop_map(move |v| {
            EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, v).unwrap()
        });
        (grid.clone(), grid, 0..=rows + 1, 0..=cols + 1).prop_map(move |(short, stored, wr, wc)| {
            Case {
                tau: 2.0 / 3.0,
                short,
                stored,
                window: RegistrationWindow::new(wr, wc),
                rotations,
            }
        })
    })
}

fn check_ternary(c: &Case) -> Result<(), TestCaseError> {
    let metric = Metric::Ternary { tau: c.tau };
    let short = metric.prepare_rotations(&c.short, &c.rotations).unwrap();
    let stored = metric.prepare(&c.stored);
    let pruned = metric.register_rotated(&short, &stored, c.window).unwrap();
    let exhaustive = metric
        .register_rotated_exhaustive(&short, &stored, c.window)
        .unwrap();
    prop_assert_eq!(pruned, exhaustive);
    let naive = register_rotated_naive(
        &c.short,
        &c.stored,
        &TernaryMatch { tau: c.tau },
        c.window,
        &c.rotations,
    )
    .unwrap();
    prop_assert_eq!(pruned, naive);
    if c.rotations.is_off() {
        prop_assert_eq!(
            pruned.registration,
            metric
                .register(&metric.prepare(&c.short), &stored, c.window)
                .unwrap()
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn pruned_rotation_search_equals_exhaustive_and_naive_on_rooms(c in room_case()) {
        check_ternary(&c)?;
    }

    #[test]
    fn pruned_rotation_search_equals_exhaustive_and_naive_on_random_grids(c in random_case()) {
        check_ternary(&c)?;
    }

    #[test]
    fn moravec_blackwell_over_rotations_equals_naive(c in room_case()) {
        let metric = Metric::MoravecBlackwell;
        let short = metric.prepare_rotations(&c.short, &c.rotations).unwrap();
        let fast = metric.register_rotated(&short, &metric.prepare(&c.stored), c.window).unwrap();
        let naive = register_rotated_naive(
            &c.short,
            &c.stored,
            &MoravecBlackwellMatch,
            c.window,
            &c.rotations,
        )
        .unwrap();
        prop_assert_eq!(fast, naive);
    }
}

#[test]
fn no_rotation_is_todays_registration_and_recognition_bit_for_bit() {
    let g = GridGeometry {
        rows: 40,
        cols: 70,
        cell_m: 0.15,
    };
    let window = RegistrationWindow::half_grid(&g);
    let rooms: Vec<EvidenceGrid> = (0..5)
        .map(|i| {
            speckle(
                &pattern(g, 5 + i, 8 + 3 * i, 20 + i, 30),
                2.0 / 3.0,
                i as u64,
                30,
            )
        })
        .collect();
    for metric in [Metric::default(), Metric::MoravecBlackwell] {
        let mut library = PlaceLibrary::new(metric, window).unwrap();
        for (i, room) in rooms.iter().enumerate().skip(1) {
            library
                .add(
                    format!("room {}", i % 2),
                    Point2::new(i as f64, 0.0),
                    room.clone(),
                )
                .unwrap();
        }
        for off in [RotationWindow::off(), RotationWindow::new(0.0, 5.0)] {
            let short = metric.prepare_rotations(&rooms[0], &off).unwrap();
            assert_eq!(short.grids().len(), 1);
            for (stored, case) in library.cases().iter().enumerate() {
                let today = metric
                    .register_grids(&rooms[0], &case.grid, window)
                    .unwrap();
                let rotated = metric
                    .register_rotated(&short, &metric.prepare(&case.grid), window)
                    .unwrap();
                assert_eq!(rotated.registration, today, "{metric:?} case {stored}");
                assert_eq!(rotated.rotation_deg(), 0.0);
            }
            let today = library.recognize(&rooms[0]).unwrap();
            let rotated = library.recognize_rotated(&rooms[0], &off).unwrap();
            assert_eq!(
                (rotated.place.as_str(), rotated.score, rotated.case_index),
                (today.place.as_str(), today.score, today.case_index)
            );
            assert_eq!(rotated.registration.registration, today.registration);
            assert_eq!(rotated.estimated_position, today.estimated_position);
            assert_eq!(rotated.heading_correction_deg, 0.0);
        }
    }
}

#[test]
fn bad_rotation_windows_and_mismatched_grids_are_errors() {
    let g = GridGeometry {
        rows: 8,
        cols: 8,
        cell_m: 0.15,
    };
    let grid = pattern(g, 1, 1, 5, 6);
    let metric = Metric::default();
    for bad in [
        RotationWindow::new(10.0, 0.0),
        RotationWindow::new(190.0, 1.0),
        RotationWindow::new(2.0, 3.0),
    ] {
        assert!(metric.prepare_rotations(&grid, &bad).is_err(), "{bad:?}");
        let library = PlaceLibrary::new(metric, RegistrationWindow::new(2, 2)).unwrap();
        assert!(library.recognize_rotated(&grid, &bad).is_err());
    }
    let short = metric
        .prepare_rotations(&grid, &RotationWindow::new(4.0, 2.0))
        .unwrap();
    let other = GridGeometry { cols: 9, ..g };
    let stored = metric.prepare(&pattern(other, 1, 1, 5, 6));
    assert!(
        metric
            .register_rotated(&short, &stored, RegistrationWindow::new(2, 2))
            .is_err()
    );
    // Prepared for another metric.
    let mb = Metric::MoravecBlackwell.prepare(&grid);
    assert!(
        metric
            .register_rotated(&short, &mb, RegistrationWindow::new(2, 2))
            .is_err()
    );
    let empty = PlaceLibrary::new(metric, RegistrationWindow::new(2, 2)).unwrap();
    assert!(
        empty
            .recognize_rotated(&grid, &RotationWindow::new(4.0, 2.0))
            .is_err()
    );
}
