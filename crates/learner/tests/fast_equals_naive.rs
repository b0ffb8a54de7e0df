//! Property tests: the fast paths return exactly what the naive loop returns, over random grids
//! of many shapes (tiny, wider than 64 columns, not multiples of 64) and random windows
//! (including windows larger than the grid).

use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
use placelearn_learner::{
    MbLogBase, Metric, MetricKind, MoravecBlackwellMatch, RegistrationWindow, TernaryGrid,
    TernaryMatch, log_odds_threshold, register_moravec_blackwell_base_naive, register_naive,
    register_ternary,
};
use proptest::prelude::*;
use proptest::strategy::Union;

/// One cell: often at the prior, often confident, sometimes exactly on (or one ulp either side
/// of) the classification boundary.
fn cell(threshold: f32, prior_weight: u32, clamp: f32) -> BoxedStrategy<f32> {
    let t = threshold;
    Union::new_weighted(vec![
        (prior_weight, Just(0.0f32).boxed()),
        (3, (t..clamp).boxed()),
        (3, (-clamp..-t).boxed()),
        (2, (-clamp..clamp).boxed()),
        (1, prop::sample::select(vec![clamp, -clamp]).boxed()),
        (
            1,
            prop::sample::select(vec![
                t,
                -t,
                t.next_up(),
                t.next_down(),
                -t.next_up(),
                -t.next_down(),
            ])
            .boxed(),
        ),
    ])
    .boxed()
}

#[derive(Debug, Clone)]
struct Case {
    tau: f32,
    short: EvidenceGrid,
    stored: EvidenceGrid,
    window: RegistrationWindow,
}

fn case() -> impl Strategy<Value = Case> {
    let tau = prop_oneof![Just(2.0f32 / 3.0), Just(0.5f32), 0.05f32..0.95];
    let rows = 1usize..=14;
    let cols = prop_oneof![1usize..=12, 60usize..=70, 124usize..=131];
    let prior = prop_oneof![Just(1u32), Just(6), Just(30)];
    // Clamps of the studies (±4, ±9) and beyond, where Moravec/Blackwell certainties near ±1
    // stress its bounds.
    let clamp = prop_oneof![Just(4.0f32), Just(9.0f32), Just(20.0f32)];
    (tau, rows, cols, prior, clamp).prop_flat_map(|(tau, rows, cols, prior, clamp)| {
        let t = log_odds_threshold(tau);
        let geometry = GridGeometry {
            rows,
            cols,
            cell_m: 0.15,
        };
        let grid = prop::collection::vec(cell(t, prior, clamp), rows * cols).prop_map(move |v| {
            EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), clamp, v).unwrap()
        });
        let window = (0..=rows + 3, 0..=cols + 3).prop_map(|(r, c)| RegistrationWindow::new(r, c));
        (grid.clone(), grid, window).prop_map(move |(short, stored, window)| Case {
            tau,
            short,
            stored,
            window,
        })
    })
}

/// A room-like grid: walls (+3) around an empty (−3) rectangle, speckled with random cells
/// (some on the class boundary), everything else at the prior.
fn room(
    geometry: GridGeometry,
    (top, left, h, w): (usize, usize, usize, usize),
    tau: f32,
    seed: u64,
) -> EvidenceGrid {
    let t = log_odds_threshold(tau);
    let mut state = seed | 1;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let values = (0..geometry.cells())
        .map(|i| {
            let (r, c) = (i / geometry.cols, i % geometry.cols);
            let inside = r >= top && r < top + h && c >= left && c < left + w;
            let wall = inside && (r == top || r + 1 == top + h || c == left || c + 1 == left + w);
            match (next() % 20, inside, wall) {
                (0, _, _) => 3.5,
                (1, _, _) => -3.5,
                (2, _, _) => t,
                (3, _, _) => -t.next_up(),
                (4, _, _) => 0.0,
                (_, _, true) => 2.5,
                (_, true, false) => -2.5,
                _ => 0.0,
            }
        })
        .collect();
    EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, values).unwrap()
}

/// Two room grids of one shape: the same room seen from two places (or two different rooms).
fn room_case() -> impl Strategy<Value = Case> {
    let rows = 12usize..=30;
    let cols = prop_oneof![12usize..=36, 62usize..=70, 127usize..=130];
    let tau = prop_oneof![Just(2.0f32 / 3.0), 0.3f32..0.9];
    (rows, cols, tau, any::<u64>(), any::<bool>()).prop_flat_map(|(rows, cols, tau, seed, same)| {
        let geometry = GridGeometry {
            rows,
            cols,
            cell_m: 0.15,
        };
        let rect = move || {
            (
                0..rows / 2,
                0..cols / 2,
                rows / 3..=rows / 2,
                cols / 3..=cols / 2,
            )
        };
        (rect(), rect(), 0..=rows / 2 + 2, 0..=cols / 2 + 2).prop_map(move |(ra, rb, wr, wc)| {
            let rb = if same { (rb.0, rb.1, ra.2, ra.3) } else { rb };
            Case {
                tau,
                short: room(geometry, ra, tau, seed),
                stored: room(geometry, rb, tau, seed.wrapping_add(7)),
                window: RegistrationWindow::new(wr, wc),
            }
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn fast_paths_equal_naive_on_room_grids(c in room_case()) {
        let naive = register_naive(&c.short, &c.stored, &TernaryMatch { tau: c.tau }, c.window)
            .unwrap();
        let metric = Metric::Ternary { tau: c.tau };
        prop_assert_eq!(metric.register_grids(&c.short, &c.stored, c.window).unwrap(), naive);
        let naive = register_naive(&c.short, &c.stored, &MoravecBlackwellMatch, c.window).unwrap();
        let fast = Metric::MoravecBlackwell.register_grids(&c.short, &c.stored, c.window).unwrap();
        prop_assert_eq!(fast, naive);
    }

    #[test]
    fn pair_searches_equal_naive_both_ways_on_room_grids(c in room_case()) {
        check_pair(&c)?;
    }
}

/// One search for both directions returns exactly the naive registrations of `(short, stored)`
/// and of `(stored, short)`, for each metric.
fn check_pair(c: &Case) -> Result<(), TestCaseError> {
    for metric in [Metric::Ternary { tau: c.tau }, Metric::MoravecBlackwell] {
        let cell_match = metric.cell_match();
        let forward = register_naive(&c.short, &c.stored, cell_match.as_ref(), c.window).unwrap();
        let backward = register_naive(&c.stored, &c.short, cell_match.as_ref(), c.window).unwrap();
        let (a, b) = (metric.prepare(&c.short), metric.prepare(&c.stored));
        let (x, y) = metric.register_pair(&a, &b, c.window).unwrap();
        prop_assert_eq!(x, forward, "{} forward", metric.label());
        prop_assert_eq!(y, backward, "{} backward", metric.label());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(160))]

    #[test]
    fn fast_ternary_equals_naive(c in case()) {
        let naive = register_naive(&c.short, &c.stored, &TernaryMatch { tau: c.tau }, c.window)
            .unwrap();
        let fast = register_ternary(
            &TernaryGrid::new(&c.short, c.tau).unwrap(),
            &TernaryGrid::new(&c.stored, c.tau).unwrap(),
            c.window,
        )
        .unwrap();
        prop_assert_eq!(fast, naive);
        let metric = Metric::Ternary { tau: c.tau };
        let via_metric = metric
            .register(&metric.prepare(&c.short), &metric.prepare(&c.stored), c.window)
            .unwrap();
        prop_assert_eq!(via_metric, naive);
    }

    #[test]
    fn fast_moravec_blackwell_equals_naive(c in case()) {
        let naive = register_naive(&c.short, &c.stored, &MoravecBlackwellMatch, c.window).unwrap();
        let fast = Metric::MoravecBlackwell.register_grids(&c.short, &c.stored, c.window).unwrap();
        let tolerance = 1e-9 * naive.score.abs().max(1.0);
        prop_assert!((fast.score - naive.score).abs() <= tolerance, "{:?} vs {:?}", fast, naive);
        // Same summation order: the results are in fact identical.
        prop_assert_eq!(fast, naive);
    }

    #[test]
    fn pair_searches_equal_naive_both_ways(c in case()) {
        check_pair(&c)?;
    }

    #[test]
    fn a_grid_registers_with_itself_at_zero_shift(c in case()) {
        let metric = Metric::Ternary { tau: c.tau };
        let p = metric.prepare(&c.short);
        let r = metric.register(&p, &p, c.window).unwrap();
        let known = match &p {
            placelearn_learner::PreparedGrid::Ternary(t) => t.known_cells(),
            _ => unreachable!(),
        };
        // Self-match scores every confident cell, and no other shift can (the extreme
        // confident cell in the shift's direction has no confident partner).
        prop_assert_eq!(r.score, known as f64);
        prop_assert_eq!((r.shift_rows, r.shift_cols), (0, 0));
    }
}

/// In base e and 10 the pair search returns exactly the reference registrations both ways, and
/// the reference score agrees with the sum of the literal per-cell terms to rounding.
fn check_log_base(c: &Case, base: MbLogBase) -> Result<(), TestCaseError> {
    let forward =
        register_moravec_blackwell_base_naive(&c.short, &c.stored, c.window, base).unwrap();
    let backward =
        register_moravec_blackwell_base_naive(&c.stored, &c.short, c.window, base).unwrap();
    let metric = Metric::with_log_base(MetricKind::MoravecBlackwell, 0.5, base);
    let (x, y) = metric
        .register_pair(
            &metric.prepare(&c.short),
            &metric.prepare(&c.stored),
            c.window,
        )
        .unwrap();
    prop_assert_eq!(x, forward, "{:?} forward", base);
    prop_assert_eq!(y, backward, "{:?} backward", base);
    let single = metric
        .register_grids(&c.short, &c.stored, c.window)
        .unwrap();
    prop_assert_eq!(single, forward);
    let literal =
        register_naive(&c.short, &c.stored, metric.cell_match().as_ref(), c.window).unwrap();
    let tolerance = 1e-9 * literal.score.abs().max(1.0);
    prop_assert!(
        (literal.score - forward.score).abs() <= tolerance,
        "{:?} vs {:?}",
        literal,
        forward
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn moravec_blackwell_in_other_log_bases_equals_its_reference(
        c in prop_oneof![case(), room_case()],
        base in prop::sample::select(vec![MbLogBase::E, MbLogBase::Ten]),
    ) {
        check_log_base(&c, base)?;
    }
}
