//! The place library: learning, recognition, position estimates, errors and the file format.

mod common;

use common::{Room, pattern};
use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
use placelearn_learner::{
    LIBRARY_FORMAT_VERSION, LearnerError, Metric, PlaceLibrary, RegistrationWindow,
};
use proptest::prelude::*;

fn geometry() -> GridGeometry {
    GridGeometry::default()
}

const WIDE: Room = Room {
    x0: 0.0,
    y0: 0.0,
    x1: 6.3,
    y1: 4.0,
};
const NARROW: Room = Room {
    x0: 20.0,
    y0: -3.0,
    x1: 22.8,
    y1: 4.5,
};

fn library(metric: Metric) -> PlaceLibrary {
    let g = geometry();
    let mut lib = PlaceLibrary::new(metric, RegistrationWindow::half_grid(&g)).unwrap();
    for p in [Point2::new(1.5, 1.2), Point2::new(4.6, 2.9)] {
        lib.add("wide", p, WIDE.grid(g, p)).unwrap();
    }
    for p in [Point2::new(21.0, -1.5), Point2::new(21.7, 2.8)] {
        lib.add("narrow", p, NARROW.grid(g, p)).unwrap();
    }
    lib
}

#[test]
fn two_rooms_are_told_apart_and_the_robot_is_located() {
    for metric in [Metric::default(), Metric::MoravecBlackwell] {
        let lib = library(metric);
        assert_eq!(lib.len(), 4);
        assert_eq!(lib.place_names(), vec!["wide", "narrow"]);
        let tolerance = if metric == Metric::MoravecBlackwell {
            0.45
        } else {
            0.3
        };
        for (room, truth, place) in [
            (WIDE, Point2::new(3.1, 1.9), "wide"),
            (WIDE, Point2::new(5.2, 1.0), "wide"),
            (NARROW, Point2::new(21.4, 0.6), "narrow"),
            (NARROW, Point2::new(22.0, -2.0), "narrow"),
        ] {
            let seen = room.grid(geometry(), truth);
            let r = lib.recognize(&seen).unwrap();
            assert_eq!(r.place, place, "{metric:?} at {truth:?}: {r:?}");
            assert_eq!(lib.cases()[r.case_index].place, place);
            assert_eq!(r.score, r.registration.score);
            let error = r.estimated_position.distance(truth);
            assert!(
                error < tolerance,
                "{metric:?}: estimate {:?} for {truth:?}",
                r.estimated_position
            );
        }
    }
}

#[test]
fn recognition_ties_go_to_the_lowest_case_index() {
    let g = GridGeometry {
        rows: 12,
        cols: 12,
        cell_m: 0.5,
    };
    let grid = pattern(g, 2, 2, 7, 6);
    let mut lib = PlaceLibrary::new(Metric::default(), RegistrationWindow::half_grid(&g)).unwrap();
    lib.add("first", Point2::new(0.0, 0.0), grid.clone())
        .unwrap();
    lib.add("second", Point2::new(5.0, 5.0), grid.clone())
        .unwrap();
    let r = lib.recognize(&grid).unwrap();
    assert_eq!((r.place.as_str(), r.case_index), ("first", 0));
}

#[test]
fn errors_instead_of_panics() {
    let g = geometry();
    let lib = PlaceLibrary::new(Metric::default(), RegistrationWindow::half_grid(&g)).unwrap();
    let grid = WIDE.grid(g, Point2::new(2.0, 2.0));
    assert!(lib.is_empty());
    assert_eq!(
        lib.recognize(&grid).unwrap_err(),
        LearnerError::EmptyLibrary
    );
    let mut lib = library(Metric::default());
    let other = EvidenceGrid::new(GridGeometry { rows: 32, ..g }, Point2::new(0.0, 0.0)).unwrap();
    assert!(matches!(
        lib.add("x", Point2::new(0.0, 0.0), other.clone()),
        Err(LearnerError::GeometryMismatch(_))
    ));
    assert!(matches!(
        lib.recognize(&other),
        Err(LearnerError::GeometryMismatch(_))
    ));
    assert!(lib.add("", Point2::new(0.0, 0.0), grid.clone()).is_err());
    assert!(lib.add("x", Point2::new(f64::NAN, 0.0), grid).is_err());
    let e =
        PlaceLibrary::new(Metric::Ternary { tau: 0.0 }, RegistrationWindow::new(1, 1)).unwrap_err();
    assert!(e.to_string().contains("invalid tau"), "{e}");
}

#[test]
fn byte_format_round_trips() {
    for metric in [Metric::Ternary { tau: 0.55 }, Metric::MoravecBlackwell] {
        let lib = library(metric);
        let bytes = lib.to_bytes();
        assert_eq!(&bytes[..8], b"PLACELIB");
        let back = PlaceLibrary::from_bytes(&bytes).unwrap();
        assert_eq!(back, lib);
        assert_eq!(back.to_bytes(), bytes);
        let probe = WIDE.grid(geometry(), Point2::new(3.0, 2.0));
        assert_eq!(
            back.recognize(&probe).unwrap(),
            lib.recognize(&probe).unwrap()
        );
    }
    let empty = PlaceLibrary::new(Metric::default(), RegistrationWindow::new(3, 4)).unwrap();
    assert_eq!(PlaceLibrary::from_bytes(&empty.to_bytes()).unwrap(), empty);
}

/// A small valid library file.
fn small_file() -> Vec<u8> {
    let g = GridGeometry {
        rows: 6,
        cols: 7,
        cell_m: 0.2,
    };
    let mut lib = PlaceLibrary::new(Metric::default(), RegistrationWindow::half_grid(&g)).unwrap();
    lib.add("a", Point2::new(1.0, 2.0), pattern(g, 1, 1, 4, 5))
        .unwrap();
    lib.add("bé", Point2::new(-1.0, 0.5), pattern(g, 0, 2, 5, 4))
        .unwrap();
    lib.to_bytes()
}

#[test]
fn bad_files_are_clear_errors() {
    let good = small_file();
    let err = |b: &[u8]| PlaceLibrary::from_bytes(b).unwrap_err();
    assert_eq!(err(b"GIF89a......"), LearnerError::NotALibrary);
    assert!(matches!(err(b""), LearnerError::Truncated { .. }));
    assert!(matches!(err(b"PLACE"), LearnerError::Truncated { .. }));
    // Another version.
    let mut v7 = good.clone();
    v7[8..12].copy_from_slice(&7u32.to_le_bytes());
    let msg = err(&v7).to_string();
    assert_eq!(
        msg,
        format!(
            "library format version 7, this build reads versions 1 to {LIBRARY_FORMAT_VERSION} (a later version was written by a newer placelearn: use that one)"
        )
    );
    // Every truncation is an error.
    for n in 0..good.len() {
        let e = err(&good[..n]);
        assert!(
            matches!(
                e,
                LearnerError::Truncated { .. } | LearnerError::NotALibrary
            ),
            "{n}: {e}"
        );
    }
    // Trailing garbage.
    let mut long = good.clone();
    long.push(0);
    assert!(matches!(err(&long), LearnerError::Corrupt { .. }));
    // A huge case count: no giant allocation, a clear error.
    let count_at = 8 + 4 + 1 + 4 + 16;
    let mut huge = good.clone();
    huge[count_at..count_at + 8].copy_from_slice(&u64::MAX.to_le_bytes());
    assert!(
        matches!(
            err(&huge),
            LearnerError::Truncated {
                what: "case list",
                ..
            }
        ),
        "{}",
        err(&huge)
    );
    // A huge name length.
    let mut name = good.clone();
    name[count_at + 8..count_at + 12].copy_from_slice(&u32::MAX.to_le_bytes());
    assert!(matches!(
        err(&name),
        LearnerError::Truncated {
            what: "place name",
            ..
        }
    ));
    // Huge grid dimensions.
    let rows_at = count_at + 8 + 4 + 1 + 16;
    let mut dims = good.clone();
    dims[rows_at..rows_at + 8].copy_from_slice(&(1u64 << 40).to_le_bytes());
    assert!(
        matches!(err(&dims), LearnerError::Corrupt { .. }),
        "{}",
        err(&dims)
    );
    // A NaN cell.
    let cells_at = rows_at + 24 + 16 + 4;
    let mut nan = good.clone();
    nan[cells_at + 8..cells_at + 12].copy_from_slice(&f32::NAN.to_le_bytes());
    let msg = err(&nan).to_string();
    assert!(msg.contains("NaN") && msg.contains("(0, 2)"), "{msg}");
    // A flipped bit in a cell value: the checksum catches it.
    let mut flip = good.clone();
    flip[cells_at + 1] ^= 0x10;
    assert!(
        err(&flip).to_string().contains("checksum"),
        "{}",
        err(&flip)
    );
    // An unknown metric kind and an invalid tau.
    let mut kind = good.clone();
    kind[12] = 9;
    assert!(err(&kind).to_string().contains("metric kind 9"));
    let mut tau = good;
    tau[13..17].copy_from_slice(&2.0f32.to_le_bytes());
    assert!(
        err(&tau).to_string().contains("invalid tau"),
        "{}",
        err(&tau)
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..300), magic in any::<bool>()) {
        let mut input = bytes;
        if magic {
            let mut v = b"PLACELIB\x01\x00\x00\x00".to_vec();
            v.extend_from_slice(&input);
            input = v;
        }
        let _ = PlaceLibrary::from_bytes(&input);
    }

    #[test]
    fn damaged_files_never_panic(cut in any::<prop::sample::Index>(), flips in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..4)) {
        let good = small_file();
        let mut bytes = good[..cut.index(good.len() + 1)].to_vec();
        if !bytes.is_empty() {
            for (at, value) in flips {
                let i = at.index(bytes.len());
                bytes[i] = value;
            }
        }
        let _ = PlaceLibrary::from_bytes(&bytes);
    }
}
