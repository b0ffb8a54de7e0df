//! The `two-scale` room segmentation on two rooms joined by a narrow and by a wide door: both
//! split, where `door-width` joins the rooms through the wide one.

use placelearn_sim::{
    Occupancy, OccupancyMap, SegmentationMethod, SegmentationParams, segment_rooms,
};

/// 0.1 m pixels: two 4 m × 4 m rooms side by side, joined through a door `door` pixels wide
/// in the wall between them.
fn two_rooms(door: usize) -> OccupancyMap {
    let (w, h) = (83, 42);
    let top = (h - door) / 2;
    let cells = (0..w * h)
        .map(|i| {
            let (c, r) = (i % w, i / w);
            let wall = c == 0
                || r == 0
                || c == w - 1
                || r == h - 1
                || (c == 41 && !(top..top + door).contains(&r));
            if wall {
                Occupancy::Occupied
            } else {
                Occupancy::Free
            }
        })
        .collect();
    OccupancyMap::from_cells(w, h, 0.1, [0.0; 3], cells).unwrap()
}

#[test]
fn narrow_and_wide_doors_both_separate_rooms() {
    let params = SegmentationParams {
        method: SegmentationMethod::TwoScale,
        ..Default::default()
    };
    for door in [8, 20] {
        let seg = segment_rooms(&two_rooms(door), &params).unwrap();
        assert_eq!(seg.rooms.len(), 2, "door {door}: {:?}", seg.rooms);
    }
    // door-width alone joins the rooms through the 2 m door.
    let door_width = SegmentationParams {
        method: SegmentationMethod::DoorWidth,
        ..params
    };
    assert_eq!(
        segment_rooms(&two_rooms(20), &door_width)
            .unwrap()
            .rooms
            .len(),
        1
    );
}
