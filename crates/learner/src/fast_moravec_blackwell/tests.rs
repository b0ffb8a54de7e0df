//! Unit tests of the Moravec/Blackwell fast path: bounds, kernels and agreement with the naive loop.
use super::*;
use crate::cell_match::CellMatch;
use crate::moravec_blackwell::MoravecBlackwellMatch;
use crate::registration::register_naive;
use placelearn_grid::Point2;

#[test]
fn window_extremes_match_their_definition() {
    let geometry = GridGeometry {
        rows: 7,
        cols: 9,
        cell_m: 0.2,
    };
    let v = (0..63)
        .map(|i| [0.0, 1.5, -2.0, 3.0, -0.5][(i * 7) % 5])
        .collect();
    let grid = EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, v).unwrap();
    let m = MbGrid::new(&grid);
    let cert = |y: i64, x: i64| {
        if y < 0 || x < 0 || y >= 7 || x >= 9 {
            0.0
        } else {
            m.cert[(y * 9 + x) as usize]
        }
    };
    for level in 0..=TOP_LEVEL {
        let k = 1i64 << level;
        for y in -(PAD as i64)..7 {
            // Windows starting right of the grid too: they hold no cell, so they are 0.
            for x in -(PAD as i64)..9 + CHUNK as i64 {
                let vals: Vec<f64> = (0..k)
                    .flat_map(|i| (0..k).map(move |j| (i, j)))
                    .map(|(i, j)| cert(y + i, x + j))
                    .collect();
                let at = (y + PAD as i64) as usize * plane_pitch(9) + (x + PAD as i64) as usize;
                let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
                let (highs, lows) = m.window(level);
                let (max, min) = (f64::from(highs[at]), f64::from(lows[at]));
                if level == 0 {
                    assert_eq!((max, min), (hi as f32 as f64, lo as f32 as f64));
                } else {
                    assert!(max >= hi && max - hi < 1e-6);
                    assert!(min <= lo && lo - min < 1e-6);
                }
            }
        }
    }
}

#[test]
fn set_bounds_bound_every_shift_of_the_set_and_are_exact_for_one_shift() {
    let geometry = GridGeometry {
        rows: 21,
        cols: 26,
        cell_m: 0.2,
    };
    let room = |top: usize, left: usize, seed: usize| {
        let v = (0..geometry.cells())
            .map(|i| {
                let (r, c) = (i / 26, i % 26);
                let inside = (top..top + 10).contains(&r) && (left..left + 12).contains(&c);
                let wall = inside && (r == top || r == top + 9 || c == left || c == left + 11);
                match ((i * 7919 + seed * 104_729) % 13, inside, wall) {
                    (0, _, _) => 3.0,
                    (1, _, _) => -0.7,
                    (_, _, true) => 2.0 + (i % 3) as f32 * 0.5,
                    (_, true, false) => -1.5 - (i % 4) as f32 * 0.5,
                    _ => 0.0,
                }
            })
            .collect();
        EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, v).unwrap()
    };
    let (ga, gb) = (room(2, 3, 1), room(8, 10, 2));
    let (a, b) = (MbGrid::new(&ga), MbGrid::new(&gb));
    let window = RegistrationWindow::new(20, 25);
    let search = Search {
        a: &a,
        b: &b,
        rows: (-20, 20),
        cols: (-25, 25),
        lines: Some((
            LineMax::new(line_bounds(20, &a.row_h, &b.row_h)),
            LineMax::new(line_bounds(25, &a.col_h, &b.col_h)),
        )),
        margin: 1e-9,
        bound_margin: bound_margin(&geometry),
        avx2: false,
    };
    let no_pruning = Need {
        score: f64::NEG_INFINITY,
        strict: false,
    };
    let score = |dr: i32, dc: i32| {
        let (r0, r1) = overlap(dr, 21);
        let (c0, c1) = overlap(dc, 26);
        let mut total = 0.0;
        for r in r0..r1 {
            for c in c0..c1 {
                let (rb, cb) = ((r as i32 + dr) as usize, (c as i32 + dc) as usize);
                total +=
                    MoravecBlackwellMatch.cell_score(ga.log_odds_at(r, c), gb.log_odds_at(rb, cb));
            }
        }
        total
    };
    for level in 0..=TOP_LEVEL {
        let side = 1i32 << level;
        for r0 in (-20..21).step_by(3) {
            for c0 in (-25..26).step_by(4) {
                let bound = search.bound(r0, c0, level, no_pruning).unwrap();
                let mut best = f64::NEG_INFINITY;
                for dr in r0..(r0 + side).min(21) {
                    for dc in c0..(c0 + side).min(26) {
                        best = best.max(score(dr, dc));
                    }
                }
                if level == 0 {
                    assert_eq!(bound, best, "({r0}, {c0})");
                } else {
                    assert!(
                        bound >= best,
                        "level {level} ({r0}, {c0}): {bound} < {best}"
                    );
                }
            }
        }
    }
    let fast = register_moravec_blackwell(&a, &b, window).unwrap();
    assert_eq!(
        fast,
        register_naive(&ga, &gb, &MoravecBlackwellMatch, window).unwrap()
    );
}

#[test]
fn agrees_with_naive_exactly() {
    let geometry = GridGeometry {
        rows: 19,
        cols: 23,
        cell_m: 0.2,
    };
    let make = |seed: usize| {
        let v = (0..geometry.cells())
            .map(|i| {
                let x = (i * 7919 + seed * 104_729) % 23;
                if x < 9 { 0.0 } else { (x as f32 - 16.0) * 0.5 }
            })
            .collect();
        EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, v).unwrap()
    };
    let (ga, gb) = (make(1), make(2));
    for w in [
        RegistrationWindow::new(3, 4),
        RegistrationWindow::new(9, 11),
        RegistrationWindow::new(40, 40),
    ] {
        let fast = register_moravec_blackwell(&MbGrid::new(&ga), &MbGrid::new(&gb), w).unwrap();
        let naive = register_naive(&ga, &gb, &MoravecBlackwellMatch, w).unwrap();
        assert_eq!(fast, naive);
    }
}

/// Grids of one saturation (their largest |log-odds| is the same) take the spectral search;
/// grids of two do not (the components are split at the saturation). Both equal the naive loop,
/// one way and both ways.
#[test]
fn the_spectral_search_serves_grids_of_one_saturation_and_equals_naive() {
    let geometry = GridGeometry {
        rows: 21,
        cols: 18,
        cell_m: 0.2,
    };
    let make = |seed: usize, top: f32| {
        let v = (0..geometry.cells())
            .map(|i| {
                let x = (i * 7919 + seed * 104_729) % 29;
                match x {
                    0..=9 => 0.0,
                    10..=15 => top,
                    16..=19 => -top,
                    _ => (x as f32 - 24.0) * 0.37,
                }
            })
            .collect();
        EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, v).unwrap()
    };
    for (top_b, spectral) in [(4.0, true), (3.5, false)] {
        let (ga, gb) = (make(1, 4.0), make(2, top_b));
        for w in [
            RegistrationWindow::new(4, 7),
            RegistrationWindow::new(20, 17),
        ] {
            let (a, b) = (MbGrid::new(&ga), MbGrid::new(&gb));
            let bound = PairBound::checked(&a, &b, w).unwrap();
            assert_eq!(matches!(bound, PairBound::Spectral(_)), spectral, "{w:?}");
            let naive_ab = register_naive(&ga, &gb, &MoravecBlackwellMatch, w).unwrap();
            let naive_ba = register_naive(&gb, &ga, &MoravecBlackwellMatch, w).unwrap();
            assert_eq!(register_moravec_blackwell(&a, &b, w).unwrap(), naive_ab);
            assert_eq!(
                register_moravec_blackwell_pair(&a, &b, w).unwrap(),
                (naive_ab, naive_ba)
            );
        }
    }
}

/// Spectra are made for the first window a grid is registered with; another window's padding
/// falls back to the per-cell search, with the same result.
#[test]
fn another_window_falls_back_to_the_per_cell_search() {
    let geometry = GridGeometry {
        rows: 16,
        cols: 16,
        cell_m: 0.2,
    };
    let v = (0..geometry.cells())
        .map(|i| [0.0, 4.0, -4.0, 1.5, 4.0, 0.0, -0.7][(i * 13) % 7])
        .collect();
    let ga = EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, v).unwrap();
    let gb = ga.clone();
    let (a, b) = (MbGrid::new(&ga), MbGrid::new(&gb));
    let (small, large) = (
        RegistrationWindow::new(3, 3),
        RegistrationWindow::new(15, 15),
    );
    let spectral = |w| {
        matches!(
            PairBound::checked(&a, &b, w).unwrap(),
            PairBound::Spectral(_)
        )
    };
    assert!(spectral(small));
    assert!(!spectral(large));
    for w in [small, large] {
        let naive = register_naive(&ga, &gb, &MoravecBlackwellMatch, w).unwrap();
        assert_eq!(register_moravec_blackwell(&a, &b, w).unwrap(), naive);
    }
}
