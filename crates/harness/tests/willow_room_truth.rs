//! The room segmentations scored against the hand-drawn true rooms of the real Willow Garage
//! floor (`configs/maps/willow-full-rooms.png`, drawn from `willow-full-rooms.toml`; the rule
//! and provenance are in configs/maps/README.md), with their default parameters: rooms matched
//! one-to-one at IoU ≥ 0.5. The figures are in docs/DECISIONS.md §11; each test fails below
//! them (rounded down). No method reaches the goal of issue 26 (recall and precision ≥ 0.9) on
//! this map.

mod common;

use placelearn_harness::files::{load_occupancy_map, read_label_image};
use placelearn_sim::{
    SegmentationMethod, SegmentationParams, SegmentationScore, score_segmentation, segment_rooms,
};

/// The score of `method` (default parameters) on willow-full-0.10 against the hand-drawn rooms.
fn willow_score(method: SegmentationMethod) -> SegmentationScore {
    let maps = common::root().join("configs/maps");
    let map = load_occupancy_map(&maps.join("willow-full-0.10.yaml")).unwrap();
    let truth = read_label_image(&maps.join("willow-full-rooms.png")).unwrap();
    let seg = segment_rooms(
        &map,
        &SegmentationParams {
            method,
            ..Default::default()
        },
    )
    .unwrap();
    let s = score_segmentation(&seg.labels, &truth).unwrap();
    eprintln!(
        "{method:?} on willow-full: {} true, {} found, {} matched: recall {:.3} precision {:.3} mean IoU {:.3}",
        s.truth_rooms,
        s.found_rooms,
        s.matches.len(),
        s.recall(),
        s.precision(),
        s.mean_iou().unwrap_or(0.0)
    );
    s
}

/// Fails when `s` falls below the least recall, precision and mean IoU given.
fn assert_at_least(s: &SegmentationScore, recall: f64, precision: f64, mean_iou: f64) {
    let got = (s.recall(), s.precision(), s.mean_iou().unwrap_or(0.0));
    assert!(
        got.0 >= recall && got.1 >= precision && got.2 >= mean_iou,
        "recall, precision, mean IoU {got:?}: least ({recall}, {precision}, {mean_iou})"
    );
}

#[test]
fn the_hand_drawn_willow_rooms_are_48_on_the_map() {
    let s = willow_score(SegmentationMethod::DoorWidth);
    assert_eq!(s.truth_rooms, 48);
}

#[test]
fn door_width_segmentation_on_the_hand_drawn_willow_rooms() {
    // Measured: 62 found, 40 matched: recall 0.833, precision 0.645, mean IoU 0.830 (0.8297).
    assert_at_least(
        &willow_score(SegmentationMethod::DoorWidth),
        0.83,
        0.64,
        0.82,
    );
}

#[test]
fn auto_segmentation_on_the_hand_drawn_willow_rooms() {
    // Measured: 46 found, 24 matched: recall 0.500, precision 0.522, mean IoU 0.838.
    assert_at_least(&willow_score(SegmentationMethod::Auto), 0.5, 0.52, 0.83);
}

#[test]
fn two_scale_segmentation_on_the_hand_drawn_willow_rooms() {
    // Measured: 68 found, 42 matched: recall 0.875, precision 0.618, mean IoU 0.862.
    assert_at_least(
        &willow_score(SegmentationMethod::TwoScale),
        0.87,
        0.61,
        0.86,
    );
}
