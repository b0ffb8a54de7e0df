//! Asking for registrations only above a floor changes no answer: the offers
//! `deciding_offers` keeps give exactly the nearest case, the own place's nearest case and the
//! margins of all the offers (random score tables with many ties), and a matrix registered on
//! demand reads exactly as the one computed up front, in the protocol and in leave-one-out.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::protocol::{
    Confusion, PairRegistrations, ScoreMatrix, deciding_offers, margins_among,
    recognition_trace_among, run_protocol,
};
use placelearn_learner::{NearestCase, Registration};
use proptest::prelude::*;

fn reg(score: f64, shift: i32) -> Registration {
    Registration {
        score,
        shift_rows: shift,
        shift_cols: -shift,
        overlap_cells: 1,
    }
}

/// The own place's nearest case after each offer.
fn own_trace(
    offers: &[Option<(usize, Registration)>],
    own: impl Fn(usize) -> bool,
) -> Vec<Option<usize>> {
    let mut nearest = NearestCase::default();
    offers
        .iter()
        .map(|o| {
            if let Some((case, r)) = *o
                && own(case)
            {
                nearest.offer(case, r);
            }
            nearest.best().map(|(case, _)| case)
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn the_deciding_offers_give_every_answer_of_all_offers(
        scores in proptest::collection::vec(0u8..6, 2..40),
        own_mask in proptest::collection::vec(any::<bool>(), 40),
        margins in any::<bool>(),
    ) {
        // Case i (stored in order i = 1, 2, …) scores `scores[i]` against test grid 0; a score
        // says which shift it has, so that a wrong winner among ties would show.
        let n = scores.len();
        let table = |t: usize, s: usize| {
            assert_eq!(t, 0);
            reg(f64::from(scores[s]), s as i32)
        };
        let own = |s: usize| own_mask[s];
        let cases: Vec<usize> = (1..n).collect();
        let all: Vec<Option<(usize, Registration)>> =
            cases.iter().map(|&s| Some((s, table(0, s)))).collect();
        let deciding = deciding_offers(&table, 0, cases.iter().copied().map(Some), own, margins);
        prop_assert_eq!(deciding.len(), all.len());
        prop_assert_eq!(
            recognition_trace_among(deciding.iter().copied()),
            recognition_trace_among(all.iter().copied())
        );
        prop_assert_eq!(own_trace(&deciding, own), own_trace(&all, own));
        if margins {
            prop_assert_eq!(
                margins_among(deciding.iter().copied(), own),
                margins_among(all.iter().copied(), own)
            );
        }
    }
}

/// A floor query of a closure is the registration when it beats the floor, else nothing.
#[test]
fn a_registration_is_above_a_floor_only_when_it_beats_it() {
    let table = |_: usize, _: usize| reg(3.0, 1);
    assert_eq!(table.registration_above(0, 1, 2.0), Some(reg(3.0, 1)));
    assert_eq!(table.registration_above(0, 1, 3.0), None);
    assert_eq!(
        table.registration_above(0, 1, f64::NEG_INFINITY),
        Some(reg(3.0, 1))
    );
}

#[test]
fn a_matrix_registered_on_demand_reads_as_the_one_computed_up_front() {
    let dir = common::scratch("matrix-on-demand");
    let body = common::TINY_STUDY.replace(
        "[settings.strategy]",
        "coverage = true\n\n[settings.strategy]",
    );
    let path = common::write_experiment(&dir, "tiny", &body);
    let (exp, dataset) = common::second_condition_dataset(&path);
    let c = &exp.conditions[1];
    let (metric, window, geometry) = (
        c.settings.metric(),
        c.settings.window(),
        c.settings.geometry(),
    );
    let computed = ScoreMatrix::compute(&dataset, metric, window, &Silent).unwrap();
    let n = computed.len();

    // The protocol and leave-one-out first (the floor queries fill the matrix as they go), then
    // every cell and floor query against the computed matrix.
    let lazy = ScoreMatrix::lazy(&dataset, metric, window).unwrap();
    assert!(c.settings.protocol().coverage);
    assert_eq!(
        run_protocol(&dataset, &geometry, c.settings.protocol(), 7, &lazy),
        run_protocol(&dataset, &geometry, c.settings.protocol(), 7, &computed)
    );
    let (mut a, mut b) = (Confusion::default(), Confusion::default());
    a.add_dataset(&dataset, &lazy);
    b.add_dataset(&dataset, &computed);
    assert_eq!(a, b);
    // A prefix shares the cells.
    let prefix = lazy.prefix(n - 4);
    assert_eq!(prefix.get(1, 0), computed.get(1, 0));
    for t in 0..n {
        for s in (0..n).filter(|&s| s != t) {
            let want = computed.get(t, s);
            for floor in [want.score - 1.0, want.score, want.score + 0.5] {
                let expected = (want.score > floor).then_some(want);
                assert_eq!(
                    lazy.registration_above(t, s, floor),
                    expected,
                    "({t}, {s}) above {floor}"
                );
            }
            assert_eq!(lazy.get(t, s), want, "({t}, {s})");
        }
    }
    // Nothing known beforehand: the reversed order of questions, on a fresh matrix.
    let fresh = ScoreMatrix::lazy(&dataset, metric, window).unwrap();
    for t in (0..n).rev() {
        for s in (0..n).filter(|&s| s != t) {
            let want = computed.get(t, s);
            assert_eq!(fresh.registration_above(t, s, want.score - 1.0), Some(want));
            assert_eq!(
                fresh.registration_above(s, t, computed.get(s, t).score),
                None
            );
        }
    }
    // Under Moravec/Blackwell a floor question compares the full registration.
    let mb = placelearn_learner::Metric::MoravecBlackwell;
    let (computed, lazy) = (
        ScoreMatrix::compute(&dataset, mb, window, &Silent).unwrap(),
        ScoreMatrix::lazy(&dataset, mb, window).unwrap(),
    );
    for t in 0..n {
        for s in (0..n).filter(|&s| s != t) {
            let want = computed.get(t, s);
            assert_eq!(lazy.registration_above(t, s, want.score), None);
            assert_eq!(lazy.registration_above(t, s, want.score - 1.0), Some(want));
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}
