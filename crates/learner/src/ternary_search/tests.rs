//! Unit tests of the ternary fast path: bounds, kernels and agreement with the naive loop.
use super::*;
use crate::registration::{overlap, register_naive};
use crate::ternary::TernaryMatch;
use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};

/// Every kernel variant the CPU can run.
fn tiers() -> Vec<Tier> {
    let mut out = vec![Tier::Portable];
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("popcnt") {
            out.push(Tier::Popcnt);
        }
        if Tier::detect().has_avx2() {
            out.push(Tier::Avx2);
        }
        if Tier::detect() == Tier::Avx512 {
            out.push(Tier::Avx512);
        }
    }
    out
}

/// A room-like grid: an empty rectangle walled by occupied cells, with pseudo-random
/// speckle, everything else at the prior.
fn room(rows: usize, cols: usize, top: usize, left: usize, seed: u64) -> EvidenceGrid {
    let geometry = GridGeometry {
        rows,
        cols,
        cell_m: 0.1,
    };
    let mut state = seed;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 33) as u32
    };
    let (h, w) = (rows / 2, cols / 2);
    let values = (0..rows * cols)
        .map(|i| {
            let (r, c) = (i / cols, i % cols);
            let inside = r >= top && r < top + h && c >= left && c < left + w;
            let wall = inside && (r == top || r == top + h - 1 || c == left || c == left + w - 1);
            match (next() % 10, inside, wall) {
                (0, _, _) => 3.0,
                (1, _, _) => -1.0,
                (_, _, true) => 3.0,
                (_, true, false) => -3.0,
                _ => 0.0,
            }
        })
        .collect();
    EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, values).unwrap()
}

#[test]
fn set_bounds_bound_every_shift_of_the_set_and_are_exact_for_one_shift() {
    let tau = 2.0 / 3.0;
    let no_pruning = Need {
        score: f64::NEG_INFINITY,
        strict: false,
    };
    for (rows, cols, seed) in [(30, 30, 4), (20, 70, 5)] {
        let a = room(rows, cols, 2, 3, seed);
        let b = room(rows, cols, 6, 1, seed + 1);
        let (ta, tb) = (
            TernaryGrid::new(&a, tau).unwrap(),
            TernaryGrid::new(&b, tau).unwrap(),
        );
        let window = RegistrationWindow::new(rows - 1, cols - 1);
        let score = |dr: i32, dc: i32| {
            let (r0, r1) = overlap(dr, rows);
            let (c0, c1) = overlap(dc, cols);
            let mut total = 0i64;
            for r in r0..r1 {
                for c in c0..c1 {
                    let rb = (r as i32 + dr) as usize;
                    let cb = (c as i32 + dc) as usize;
                    total += i64::from(ta.class_at(r, c) * tb.class_at(rb, cb));
                }
            }
            total as f64
        };
        for tier in tiers() {
            let search = Search::new(&ta, &tb, window, tier);
            for level in 0..=LEVELS {
                let side = 1i32 << level;
                for r0 in (-(rows as i32) + 1..rows as i32).step_by(3) {
                    for c0 in (-(cols as i32) + 1..cols as i32).step_by(5) {
                        let bound = search.bound(r0, c0, level, no_pruning).unwrap();
                        let mut best = f64::NEG_INFINITY;
                        for dr in r0..(r0 + side).min(rows as i32) {
                            for dc in c0..(c0 + side).min(cols as i32) {
                                best = best.max(score(dr, dc));
                            }
                        }
                        if level == 0 {
                            assert_eq!(bound, best, "{tier:?} ({r0}, {c0})");
                        } else {
                            assert!(
                                bound >= best,
                                "{tier:?} level {level} ({r0}, {c0}): {bound} < {best}"
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn batched_kernels_equal_the_single_pair_kernels() {
    let tau = 2.0 / 3.0;
    let no_pruning = Need {
        score: f64::NEG_INFINITY,
        strict: false,
    };
    for (rows, cols, seed) in [(30, 30, 7), (20, 70, 8), (12, 140, 9)] {
        let stored = TernaryGrid::new(&room(rows, cols, 6, 1, seed), tau).unwrap();
        let empty = EvidenceGrid::new(*room(rows, cols, 0, 0, 0).geometry(), Point2::new(0.0, 0.0))
            .unwrap();
        let shorts: Vec<TernaryGrid> = [
            room(rows, cols, 2, 3, seed + 1),
            empty,
            room(rows, cols, rows / 3, cols / 3, seed + 2),
            room(rows, cols, 1, 0, seed + 3),
        ]
        .iter()
        .map(|g| TernaryGrid::new(g, tau).unwrap())
        .collect();
        let window = RegistrationWindow::new(rows - 1, cols - 1);
        let mut batch = Batch::new(shorts.iter().collect(), &stored, window).unwrap();
        for tier in tiers() {
            batch.tier = tier;
            for picked in [vec![0, 1, 2, 3], vec![2], vec![3, 0], vec![1], vec![]] {
                for level in 0..=LEVELS {
                    for r0 in (-(rows as i32) + 1..rows as i32).step_by(3) {
                        for c0 in (-(cols as i32) + 1..cols as i32).step_by(5) {
                            let sums = batch.run(&picked, r0, c0, level);
                            let got: Vec<i64> = picked.iter().map(|&k| sums.get(k)).collect();
                            let want: Vec<i64> = picked
                                .iter()
                                .map(|&k| {
                                    let search = Search::new(&shorts[k], &stored, window, tier);
                                    search.bound(r0, c0, level, no_pruning).unwrap() as i64
                                })
                                .collect();
                            assert_eq!(got, want, "{tier:?} level {level} ({r0}, {c0})");
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn every_kernel_variant_equals_naive_on_room_grids() {
    let tau = 2.0 / 3.0;
    for (rows, cols, seed) in [(40, 40, 1), (33, 70, 2), (24, 130, 3)] {
        let a = room(rows, cols, 3, 5, seed);
        let b = room(rows, cols, 9, 2, seed + 10);
        let c = room(rows, cols, 1, 1, seed + 20);
        for (x, y) in [(&a, &b), (&b, &a), (&a, &c), (&c, &c)] {
            for window in [
                RegistrationWindow::half_grid(x.geometry()),
                RegistrationWindow::new(7, 100),
            ] {
                let naive = register_naive(x, y, &TernaryMatch { tau }, window).unwrap();
                let (tx, ty) = (
                    TernaryGrid::new(x, tau).unwrap(),
                    TernaryGrid::new(y, tau).unwrap(),
                );
                let backward = register_naive(y, x, &TernaryMatch { tau }, window).unwrap();
                for tier in tiers() {
                    assert_eq!(
                        register_with_tier(&tx, &ty, window, tier),
                        naive,
                        "{tier:?}"
                    );
                    assert_eq!(
                        pair_with_tier(&tx, &ty, window, tier),
                        (naive, backward),
                        "{tier:?} pair"
                    );
                }
            }
        }
    }
}

/// Above a floor the search gives the naive registration exactly when its score beats the
/// floor, and nothing when it does not: floors just below, at and above the best score.
#[test]
fn the_search_above_a_floor_is_the_naive_registration_or_nothing() {
    let tau = 2.0 / 3.0;
    let mut checked = (0, 0);
    for (rows, cols, seed) in [(40, 40, 4), (33, 70, 5)] {
        let grids: Vec<_> = (0..3)
            .map(|k| room(rows, cols, 1 + 3 * k, 2 + k, seed + 10 * k as u64))
            .collect();
        for x in &grids {
            for y in &grids {
                let window = RegistrationWindow::half_grid(x.geometry());
                let naive = register_naive(x, y, &TernaryMatch { tau }, window).unwrap();
                let (tx, ty) = (
                    TernaryGrid::new(x, tau).unwrap(),
                    TernaryGrid::new(y, tau).unwrap(),
                );
                for floor in [
                    f64::NEG_INFINITY,
                    naive.score - 1.0,
                    naive.score,
                    naive.score + 1.0,
                ] {
                    let above = register_ternary_above(&tx, &ty, window, floor).unwrap();
                    let want = (naive.score > floor).then_some(naive);
                    assert_eq!(above, want, "floor {floor}");
                    match want {
                        Some(_) => checked.0 += 1,
                        None => checked.1 += 1,
                    }
                }
            }
        }
    }
    assert!(checked.0 > 0 && checked.1 > 0, "{checked:?}");
}
