//! A library with two levels (issue 25 part 5): the file round-trips with the generalised
//! grids, a version-1 file is still read as cases only, two-level recognition of a library
//! without generalised grids is a clear error, and the deciding level is reported.

mod common;

use common::pattern;
use placelearn_grid::{GridGeometry, Point2};
use placelearn_learner::{
    Decider, LIBRARY_FORMAT_VERSION, LearnerError, Metric, PlaceLibrary, RegistrationWindow,
    TwoLevelMode,
};

fn geometry() -> GridGeometry {
    GridGeometry {
        rows: 8,
        cols: 9,
        cell_m: 0.2,
    }
}

fn library() -> PlaceLibrary {
    let g = geometry();
    let mut lib = PlaceLibrary::new(Metric::default(), RegistrationWindow::half_grid(&g)).unwrap();
    lib.add("a", Point2::new(1.0, 2.0), pattern(g, 1, 1, 4, 5))
        .unwrap();
    lib.add("b", Point2::new(-1.0, 0.5), pattern(g, 0, 2, 5, 4))
        .unwrap();
    lib.add("a", Point2::new(1.2, 2.0), pattern(g, 1, 2, 4, 5))
        .unwrap();
    lib
}

/// FNV-1a, 64 bits (the format's checksum).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[test]
fn the_file_round_trips_with_generalised_grids() {
    let mut lib = library();
    assert!(!lib.has_two_levels());
    lib.build_generalised().unwrap();
    assert_eq!(lib.generalised().len(), 2);
    assert_eq!(lib.generalised()[0].place, "a");
    // One case of b: its generalised grid is the case.
    assert_eq!(lib.generalised()[1].grid, lib.cases()[1].grid);
    let bytes = lib.to_bytes();
    assert_eq!(bytes[8..12], LIBRARY_FORMAT_VERSION.to_le_bytes());
    let back = PlaceLibrary::from_bytes(&bytes).unwrap();
    assert_eq!(back, lib);
    assert!(back.has_two_levels());
    // Cases only round-trip too, and differ from the two-level library.
    let plain = library();
    let back = PlaceLibrary::from_bytes(&plain.to_bytes()).unwrap();
    assert_eq!(back, plain);
    assert_ne!(back, lib);
    // A damaged generalised section is an error, never a panic.
    let mut bad = bytes.clone();
    let at = bytes.len() - 8 - 4 * 72 - 1;
    bad[at] ^= 0xff;
    assert!(PlaceLibrary::from_bytes(&bad).is_err());
}

#[test]
fn a_version_one_file_reads_as_cases_only_and_two_level_recognition_of_it_is_a_clear_error() {
    let lib = library();
    let mut v1 = lib.to_bytes();
    // Version 1 ends after the cases: drop the (empty) generalised section and the checksum.
    v1.truncate(v1.len() - 16);
    v1[8..12].copy_from_slice(&1u32.to_le_bytes());
    let checksum = fnv1a(&v1);
    v1.extend_from_slice(&checksum.to_le_bytes());
    let back = PlaceLibrary::from_bytes(&v1).unwrap();
    assert_eq!(back, lib);
    let err = back
        .recognize_two_level(&lib.cases()[0].grid, TwoLevelMode::ExtraCase, 2)
        .unwrap_err();
    assert_eq!(err, LearnerError::NoGeneralisedGrids);
    assert!(err.to_string().contains("--two-level"), "{err}");
}

#[test]
fn two_level_recognition_says_which_level_decided() {
    let mut lib = library();
    lib.build_generalised().unwrap();
    let seen = &lib.cases()[1].grid;
    // Off is nearest case.
    let off = lib.recognize_two_level(seen, TwoLevelMode::Off, 2).unwrap();
    assert_eq!(off.decider, Decider::Case(1));
    assert_eq!(off.recognition, lib.recognize(seen).unwrap());
    // b's generalised grid is its case: the tie goes to the case.
    let extra = lib
        .recognize_two_level(seen, TwoLevelMode::ExtraCase, 2)
        .unwrap();
    assert_eq!(extra.decider, Decider::Case(1));
    for mode in [TwoLevelMode::Prior, TwoLevelMode::Attention] {
        let r = lib.recognize_two_level(seen, mode, 1).unwrap();
        assert_eq!(r.recognition.place, "b", "{mode:?}");
    }
    // The upper level alone: b's generalised grid (its one case) decides, at the case's place.
    let upper = lib
        .recognize_two_level(seen, TwoLevelMode::GeneralisedOnly, 2)
        .unwrap();
    assert_eq!(upper.decider, Decider::Generalised(1));
    assert_eq!(upper.recognition.place, "b");
    // A grid matching a's generalised grid best: its level decides under extra-case.
    let general = lib.generalised()[0].grid.clone();
    let g = lib
        .recognize_two_level(&general, TwoLevelMode::ExtraCase, 2)
        .unwrap();
    assert_eq!(g.recognition.place, "a");
    assert!(matches!(
        g.decider,
        Decider::Generalised(0) | Decider::Case(_)
    ));
    // Adding a case forgets the generalised grids.
    lib.add("c", Point2::new(0.0, 0.0), pattern(geometry(), 2, 2, 4, 4))
        .unwrap();
    assert!(!lib.has_two_levels());
}
