//! The `auto` and `two-scale` room segmentations scored against the true rooms of generated buildings
//! whose door widths (0.8–2 m) and corridor widths (1.5–3 m) vary, rasterised at 5 cm: rooms
//! matched at IoU ≥ 0.5 ([`score_segmentation`]). The goal of issue 26 is recall ≥ 0.9 and
//! precision ≥ 0.9 on every evaluation set; the test fails below the figures it asserts, which
//! are at least the goal. The constants of `auto` and `two-scale` were chosen on seeds 101–105;
//! this test uses seeds 1–5. (The real Willow floor's hand-drawn rooms: crates/harness/tests/willow_room_truth.rs.)

use placelearn_sim::{
    BuildingParams, BuildingWidths, SegmentationMethod, SegmentationParams,
    generate_building_layout, rasterise_building, score_segmentation, segment_rooms,
};

/// Pooled figures of `method` over the buildings of `rooms` rooms and seeds `seeds`.
fn evaluate(
    method: SegmentationMethod,
    rooms: usize,
    seeds: std::ops::Range<u64>,
) -> (f64, f64, f64) {
    let widths = BuildingWidths {
        door_m: [0.8, 2.0],
        corridor_m: [1.5, 3.0],
    };
    let (mut truth, mut found, mut matched, mut iou_sum) = (0, 0, 0, 0.0);
    for seed in seeds {
        let layout = generate_building_layout(
            &BuildingParams {
                rooms,
                seed,
                corridor_places: false,
            },
            &widths,
        )
        .unwrap();
        let raster = rasterise_building(&layout, 0.05).unwrap();
        let params = SegmentationParams {
            method,
            ..Default::default()
        };
        let seg = segment_rooms(&raster.map, &params).unwrap();
        let s = score_segmentation(&seg.labels, &raster.truth).unwrap();
        eprintln!(
            "{method:?} rooms {rooms} seed {seed}: recall {:.3} precision {:.3} ({} true, {} found)",
            s.recall(),
            s.precision(),
            s.truth_rooms,
            s.found_rooms
        );
        truth += s.truth_rooms;
        found += s.found_rooms;
        matched += s.matches.len();
        iou_sum += s.matches.iter().map(|m| m.2).sum::<f64>();
    }
    let r = matched as f64 / truth as f64;
    let p = matched as f64 / found as f64;
    let m = iou_sum / matched as f64;
    eprintln!("{method:?} rooms {rooms}: recall {r:.3} precision {p:.3} mean IoU {m:.3}");
    (r, p, m)
}

/// The goal of issue 26 on every evaluation set.
const GOAL: f64 = 0.9;

/// Fails unless `method` reaches, on 12 and 30 rooms, the least (recall, precision, mean IoU)
/// given, each at least the goal.
fn assert_figures(method: SegmentationMethod, least: [(usize, [f64; 3]); 2]) {
    let mut short = Vec::new();
    for (rooms, [least_recall, least_precision, least_iou]) in least {
        assert!(least_recall >= GOAL && least_precision >= GOAL);
        let (recall, precision, iou) = evaluate(method, rooms, 1..6);
        if recall < least_recall || precision < least_precision || iou < least_iou {
            short.push(format!(
                "{rooms} rooms: recall {recall:.3} (least {least_recall}), precision {precision:.3} (least {least_precision}), mean IoU {iou:.3} (least {least_iou})"
            ));
        }
    }
    assert!(short.is_empty(), "{method:?}: {}", short.join("; "));
}

#[test]
fn auto_segmentation_finds_the_rooms_of_varied_buildings() {
    // The measured figures rounded down (12 rooms: 0.969, 1.000, 0.987; 30 rooms: 0.994,
    // 1.000, 0.998).
    assert_figures(
        SegmentationMethod::Auto,
        [(12, [0.96, 1.0, 0.98]), (30, [0.99, 1.0, 0.99])],
    );
}

#[test]
fn two_scale_segmentation_finds_the_rooms_of_varied_buildings() {
    // The measured figures rounded down (12 rooms: 0.985, 1.000, 0.992; 30 rooms: 0.994,
    // 1.000, 0.998).
    assert_figures(
        SegmentationMethod::TwoScale,
        [(12, [0.98, 1.0, 0.99]), (30, [0.99, 1.0, 0.99])],
    );
}

#[test]
#[ignore = "prints the door-width method's figures on the same buildings, for the docs"]
fn door_width_method_figures() {
    for rooms in [12, 30] {
        evaluate(SegmentationMethod::DoorWidth, rooms, 1..6);
    }
}
