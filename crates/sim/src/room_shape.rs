//! The shape of each room of a segmentation, from its pixels: area, perimeter along the pixel
//! edges, compactness, and the rooms it borders. `placelearn places` reads its warnings off
//! them (the rules are the harness's `ops::room_checks`).

use crate::occupancy_map::OccupancyMap;
use crate::room_segmentation::RoomSegmentation;
use std::collections::BTreeSet;

/// Shape measures of one room.
#[derive(Debug, Clone, PartialEq)]
pub struct RoomShape {
    /// The room's label.
    pub label: u32,
    /// Area, square metres.
    pub area_m2: f64,
    /// Length of its border along pixel edges (to other rooms, solid or unlabelled pixels and
    /// the map's edge), metres.
    pub perimeter_m: f64,
    /// The labels of the rooms it borders (sharing a pixel edge).
    pub neighbours: BTreeSet<u32>,
}

impl RoomShape {
    /// Compactness `4π · area / perimeter²`: 1 for a disc of smooth outline, π/4 ≈ 0.785 for
    /// a pixel square, π²/16 ≈ 0.62 for a pixel disc, 0.26 for a 1 × 10 rectangle; low for a
    /// long ragged border around little area (a laser fanning out through glass leaves rays of
    /// free pixels with unknown between them).
    pub fn compactness(&self) -> f64 {
        if self.perimeter_m > 0.0 {
            4.0 * std::f64::consts::PI * self.area_m2 / (self.perimeter_m * self.perimeter_m)
        } else {
            0.0
        }
    }
}

/// The shape of every room of `segmentation` on `map` (its resolution), in room order.
pub fn room_shapes(map: &OccupancyMap, segmentation: &RoomSegmentation) -> Vec<RoomShape> {
    let labels = &segmentation.labels;
    let (w, h) = (labels.width, labels.height);
    let index: std::collections::BTreeMap<u32, usize> = segmentation
        .rooms
        .iter()
        .enumerate()
        .map(|(i, r)| (r.label, i))
        .collect();
    let n = segmentation.rooms.len();
    let mut edges = vec![0usize; n];
    let mut neighbours = vec![BTreeSet::new(); n];
    for r in 0..h {
        for c in 0..w {
            let k = labels.labels[r * w + c];
            let Some(&i) = index.get(&k) else { continue };
            let around = [
                (c > 0).then(|| r * w + c - 1),
                (c + 1 < w).then(|| r * w + c + 1),
                (r > 0).then(|| (r - 1) * w + c),
                (r + 1 < h).then(|| (r + 1) * w + c),
            ];
            for other in around {
                let l = other.map_or(0, |j| labels.labels[j]);
                if l != k {
                    edges[i] += 1;
                    if l != 0 {
                        neighbours[i].insert(l);
                    }
                }
            }
        }
    }
    let res = map.resolution();
    segmentation
        .rooms
        .iter()
        .zip(edges)
        .zip(neighbours)
        .map(|((room, edges), neighbours)| RoomShape {
            label: room.label,
            area_m2: room.area_m2,
            perimeter_m: edges as f64 * res,
            neighbours,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::occupancy_map::Occupancy;
    use crate::place_labels::LabelImage;
    use crate::room_segmentation::Room;

    /// A 40 × 20 free map of 0.1 m pixels; rooms labelled by `label(col, row)`.
    fn segmentation(label: impl Fn(usize, usize) -> u32) -> (OccupancyMap, RoomSegmentation) {
        let (w, h) = (40, 20);
        let map =
            OccupancyMap::from_cells(w, h, 0.1, [0.0, 0.0, 0.0], vec![Occupancy::Free; w * h])
                .unwrap();
        let labels: Vec<u32> = (0..w * h).map(|i| label(i % w, i / w)).collect();
        let count = *labels.iter().max().unwrap();
        let rooms = (1..=count)
            .map(|k| {
                let pixels = labels.iter().filter(|&&l| l == k).count();
                Room {
                    label: k,
                    pixels,
                    area_m2: pixels as f64 * 0.01,
                    centre_pixel: (0, 0),
                }
            })
            .collect();
        let labels = LabelImage {
            width: w,
            height: h,
            labels,
        };
        (map, RoomSegmentation { labels, rooms })
    }

    #[test]
    fn squares_are_compact_and_combs_are_not() {
        // Room 1: a 20 × 20 square; room 2: a comb of one-pixel teeth on every other column.
        let (map, seg) = segmentation(|c, r| match c {
            0..20 => 1,
            _ if c % 2 == 0 || r == 19 => 2,
            _ => 0,
        });
        let shapes = room_shapes(&map, &seg);
        let square = &shapes[0];
        assert!((square.area_m2 - 4.0).abs() < 1e-9);
        assert!((square.perimeter_m - 8.0).abs() < 1e-9);
        assert!((square.compactness() - std::f64::consts::FRAC_PI_4).abs() < 1e-9);
        assert_eq!(square.neighbours, BTreeSet::from([2]));
        // A comb of one-pixel teeth: the border is long for the area.
        let comb = &shapes[1];
        assert!(comb.compactness() < 0.1, "{comb:?}: {}", comb.compactness());
        assert_eq!(comb.neighbours, BTreeSet::from([1]));
    }
}
