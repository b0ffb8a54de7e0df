//! Automatic places on a synthetic floor with known rooms: a generated building rasterised at
//! 5 cm; every true room must be found with an intersection-over-union of at least 0.95.
//!
//! Furniture that leaves gaps narrower than the door width splits a room (a table in the middle
//! of a 3 m room leaves two 0.9 m passages): the distance-transform method cannot tell such a
//! gap from a door. The furnished floor below has none; the large floor is unfurnished.

use placelearn_grid::Point2;
use placelearn_sim::{
    BuildingParams, EnvironmentSpec, MapGeometryOptions, Occupancy, OccupancyMap,
    SegmentationMethod, SegmentationParams, generate_building, map_environment, segment_rooms,
};

/// The building rasterised: a pixel is occupied when its centre lies within 6 cm of a wall or
/// inside furniture.
fn rasterise(spec: &EnvironmentSpec, resolution: f64) -> OccupancyMap {
    let env = spec.build().unwrap();
    let (lo, hi) = env.bounds();
    let (w, h) = (
        ((hi.x - lo.x) / resolution).ceil() as usize + 4,
        ((hi.y - lo.y) / resolution).ceil() as usize + 4,
    );
    let origin = [lo.x - 2.0 * resolution, lo.y - 2.0 * resolution, 0.0];
    let mut cells = vec![Occupancy::Free; w * h];
    for r in 0..h {
        for c in 0..w {
            let p = Point2::new(
                origin[0] + (c as f64 + 0.5) * resolution,
                origin[1] + (h as f64 - r as f64 - 0.5) * resolution,
            );
            let outside = p.x < lo.x || p.y < lo.y || p.x > hi.x || p.y > hi.y;
            cells[r * w + c] = if outside {
                Occupancy::Unknown
            } else if env.clearance(p) < 0.06 {
                Occupancy::Occupied
            } else {
                Occupancy::Free
            };
        }
    }
    OccupancyMap::from_cells(w, h, resolution, origin, cells).unwrap()
}

#[test]
fn rooms_of_a_synthetic_floor_are_found_within_iou_0_95() {
    // A furnished floor of one band (a corridor), and an unfurnished one of three bands joined
    // by a spine (one corridor region).
    check_floor(9, 4, true);
    check_floor(45, 2, false);
}

fn check_floor(rooms: usize, seed: u64, furnished: bool) {
    let mut spec = generate_building(&BuildingParams {
        rooms,
        seed,
        corridor_places: false,
    })
    .unwrap();
    if !furnished {
        spec.obstacles.clear();
    }
    let env = spec.build().unwrap();
    let map = rasterise(&spec, 0.05);
    // Doors are 0.9–1.1 m between wall ends; the rasterised walls narrow them by 12 cm.
    let params = SegmentationParams {
        method: SegmentationMethod::DoorWidth,
        door_width_m: 1.2,
        ..Default::default()
    };
    let seg = segment_rooms(&map, &params).unwrap();
    // The rooms and the corridor.
    assert_eq!(seg.rooms.len(), rooms + 1, "{:?}", seg.rooms);
    let labels = &seg.labels.labels;
    let mut matched = Vec::new();
    for place in env.places() {
        // The true room: free pixels whose centre lies in the room.
        let mut truth = Vec::new();
        for (i, cell) in map.cells().iter().enumerate() {
            let (c, r) = (i % map.width(), i / map.width());
            if *cell == Occupancy::Free && place.region.contains(map.pixel_centre(c, r)) {
                truth.push(i);
            }
        }
        let best = seg
            .rooms
            .iter()
            .map(|room| {
                let inter = truth.iter().filter(|&&i| labels[i] == room.label).count();
                let union = truth.len() + room.pixels - inter;
                (inter as f64 / union as f64, room.label)
            })
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap();
        eprintln!("{}: IoU {:.3} with room {}", place.name, best.0, best.1);
        assert!(best.0 >= 0.95, "{}: best IoU {:.3}", place.name, best.0);
        matched.push(best.1);
    }
    matched.sort_unstable();
    matched.dedup();
    assert_eq!(
        matched.len(),
        rooms,
        "two true rooms matched the same found room"
    );
    // The found rooms are places of the map's environment, each with a free pixel.
    let places = seg.places(&map, 1.0).unwrap();
    let extras = EnvironmentSpec {
        name: "floor".into(),
        description: String::new(),
        walls: vec![],
        obstacles: vec![],
        places,
    };
    let built = map_environment(&map, &MapGeometryOptions::default(), &extras).unwrap();
    assert_eq!(built.places().len(), rooms + 1);
}

#[test]
fn segmentation_is_deterministic() {
    let spec = generate_building(&BuildingParams {
        rooms: 6,
        seed: 1,
        corridor_places: false,
    })
    .unwrap();
    let map = rasterise(&spec, 0.1);
    let a = segment_rooms(&map, &SegmentationParams::default()).unwrap();
    let b = segment_rooms(&map, &SegmentationParams::default()).unwrap();
    assert_eq!(a, b);
}
