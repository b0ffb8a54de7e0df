//! Registration recovers known shifts; fast paths agree with the naive loop; tie-break; errors.

mod common;

use common::{Room, pattern};
use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
use placelearn_learner::{
    LearnerError, MbGrid, Metric, MoravecBlackwellMatch, RegistrationWindow, TernaryGrid,
    TernaryMatch, register_moravec_blackwell, register_naive, register_ternary,
};

fn geometry(rows: usize, cols: usize) -> GridGeometry {
    GridGeometry {
        rows,
        cols,
        cell_m: 0.15,
    }
}

#[test]
fn a_shifted_copy_is_registered_at_its_shift() {
    let g = geometry(40, 70);
    let window = RegistrationWindow::half_grid(&g);
    let short = pattern(g, 12, 20, 14, 22);
    for (dr, dc) in [(0, 0), (3, -5), (-7, 11), (10, 30), (-1, -34)] {
        let stored = pattern(g, 12 + dr, 20 + dc, 14, 22);
        let want = (dr as i32, dc as i32);
        let naive = register_naive(&short, &stored, &TernaryMatch::default(), window).unwrap();
        assert_eq!(
            (naive.shift_rows, naive.shift_cols),
            want,
            "naive {naive:?}"
        );
        for metric in [Metric::default(), Metric::MoravecBlackwell] {
            let r = metric.register_grids(&short, &stored, window).unwrap();
            assert_eq!((r.shift_rows, r.shift_cols), want, "{metric:?} {r:?}");
        }
        let fast = register_ternary(
            &TernaryGrid::new(&short, 2.0 / 3.0).unwrap(),
            &TernaryGrid::new(&stored, 2.0 / 3.0).unwrap(),
            window,
        )
        .unwrap();
        assert_eq!(fast, naive);
    }
}

#[test]
fn sonar_grids_of_one_room_register_to_the_robot_displacement() {
    let g = geometry(64, 64);
    let room = Room {
        x0: 0.0,
        y0: 0.0,
        x1: 6.0,
        y1: 4.2,
    };
    let (p, q) = (Point2::new(1.8, 1.5), Point2::new(3.9, 2.7));
    let stored = room.grid(g, p);
    let short = room.grid(g, q);
    let window = RegistrationWindow::half_grid(&g);
    let fast = Metric::default()
        .register_grids(&short, &stored, window)
        .unwrap();
    let naive = register_naive(&short, &stored, &TernaryMatch::default(), window).unwrap();
    assert_eq!(fast, naive);
    let (dx, dy) = fast.shift_m(&g);
    let estimate = Point2::new(p.x + dx, p.y + dy);
    assert!(
        estimate.distance(q) < 0.3,
        "estimate {estimate:?} for {q:?} ({fast:?})"
    );
    assert!(fast.score > 100.0, "{fast:?}");
    let mb = Metric::MoravecBlackwell
        .register_grids(&short, &stored, window)
        .unwrap();
    let mb_naive = register_naive(&short, &stored, &MoravecBlackwellMatch, window).unwrap();
    assert_eq!(mb, mb_naive);
    let (dx, dy) = mb.shift_m(&g);
    assert!(Point2::new(p.x + dx, p.y + dy).distance(q) < 0.45, "{mb:?}");
}

#[test]
fn equal_scores_go_to_the_smallest_shift_then_row_then_col() {
    let g = geometry(5, 5);
    let grid = |cells: &[(usize, usize)]| {
        let mut v = vec![0.0f32; 25];
        for &(r, c) in cells {
            v[r * 5 + c] = 3.0;
        }
        EvidenceGrid::from_log_odds(g, Point2::new(0.0, 0.0), 4.0, v).unwrap()
    };
    let short = grid(&[(2, 2)]);
    let window = RegistrationWindow::new(4, 4);
    type Cells = &'static [(usize, usize)];
    let cases: [(Cells, (i32, i32)); 4] = [
        // Four shifts of |d|² = 1 score 1: the smallest d_row wins.
        (&[(2, 3), (2, 1), (1, 2), (3, 2)], (-1, 0)),
        // Two shifts of d_row 0: the smallest d_col wins.
        (&[(2, 3), (2, 1)], (0, -1)),
        // A farther shift scores the same as a nearer one: the nearer wins.
        (&[(0, 0), (3, 3)], (1, 1)),
        // Nothing matches: every shift scores 0, so (0, 0) wins.
        (&[], (0, 0)),
    ];
    for (stored_cells, want) in cases {
        let stored = grid(stored_cells);
        let naive = register_naive(&short, &stored, &TernaryMatch::default(), window).unwrap();
        assert_eq!(
            (naive.shift_rows, naive.shift_cols),
            want,
            "{stored_cells:?}"
        );
        for metric in [Metric::default(), Metric::MoravecBlackwell] {
            let r = metric.register_grids(&short, &stored, window).unwrap();
            assert_eq!(
                (r.shift_rows, r.shift_cols),
                want,
                "{metric:?} {stored_cells:?}"
            );
        }
    }
}

#[test]
fn partial_overlap_is_not_punished() {
    // A shift that overlaps only the matching half beats (0, 0), whose overlap disagrees.
    let g = geometry(4, 8);
    let mut a = vec![0.0f32; 32];
    let mut b = vec![0.0f32; 32];
    for r in 0..4 {
        for c in 0..4 {
            a[r * 8 + c + 4] = 3.0; // short: right half occupied
            b[r * 8 + c] = 3.0; // stored: left half occupied
            b[r * 8 + c + 4] = -3.0; // and right half empty
        }
    }
    let mk = |v| EvidenceGrid::from_log_odds(g, Point2::new(0.0, 0.0), 4.0, v).unwrap();
    let (short, stored) = (mk(a), mk(b));
    let r = Metric::default()
        .register_grids(&short, &stored, RegistrationWindow::new(3, 7))
        .unwrap();
    assert_eq!(
        (r.score, r.shift_rows, r.shift_cols, r.overlap_cells),
        (16.0, 0, -4, 16)
    );
}

#[test]
fn different_geometries_are_an_error() {
    let a = pattern(geometry(10, 12), 2, 2, 5, 6);
    let w = RegistrationWindow::new(2, 2);
    for other in [
        geometry(11, 12),
        geometry(10, 13),
        GridGeometry {
            rows: 10,
            cols: 12,
            cell_m: 0.1,
        },
    ] {
        let b = pattern(other, 2, 2, 5, 6);
        let e = register_naive(&a, &b, &TernaryMatch::default(), w).unwrap_err();
        assert!(matches!(e, LearnerError::GeometryMismatch(_)), "{e}");
        let ta = TernaryGrid::new(&a, 0.5).unwrap();
        let tb = TernaryGrid::new(&b, 0.5).unwrap();
        assert!(matches!(
            register_ternary(&ta, &tb, w),
            Err(LearnerError::GeometryMismatch(_))
        ));
        let e = register_moravec_blackwell(&MbGrid::new(&a), &MbGrid::new(&b), w).unwrap_err();
        assert!(e.to_string().contains("10×12"), "{e}");
    }
}
