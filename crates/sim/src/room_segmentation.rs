//! Automatic places: the free space of a map segmented into rooms, by one of three methods
//! ([`SegmentationMethod`]): `auto` ([`crate::constriction_segmentation`]: doors found as short
//! constrictions of the clearance map, no width to tune), `two-scale` (narrow doors by the door
//! width, wide ones as `auto` finds them, corridor pieces joined: [`crate::corridor_merge`]) or
//! `door-width` (the default: neither other method meets the goal on the real Willow floor,
//! docs/DECISIONS.md §11), the
//! distance-transform segmentation surveyed by Bormann et al. (ICRA 2016, "Room segmentation:
//! survey, implementation, and analysis"), with the door width as its explicit parameter:
//!
//! 1. The exact Euclidean distance transform of the free pixels (to the nearest solid pixel;
//!    outside the image counts as solid). A pixel's *clearance* is its distance to the nearest
//!    solid pixel's edge, `(d − ½) · resolution`.
//! 2. Seeds: the 4-connected components of the pixels whose clearance exceeds
//!    `door_width_m / 2`. A gap at most `door_width_m` wide (a door) has no such pixel, so it
//!    separates the seeds of the rooms it joins.
//! 3. The seeds grow back over all free pixels by a priority flood in decreasing clearance
//!    (ties by pixel index), so two rooms meet where the free space is narrowest: in the door.
//!
//! Every method then shares the last steps:
//!
//! 4. Rooms smaller than `min_room_area_m2` merge into the neighbouring room they share the
//!    longest border with (smallest first), or are dropped when they touch no room. Free pixels
//!    no seed reaches (pockets narrower than a door everywhere) belong to no room.
//! 5. Rooms are numbered 1, 2, … by their first pixel in row-major order (north-west first).
//!
//! The output is deterministic: no step depends on hashing or thread order.

use crate::constriction_segmentation::constriction_basins;
use crate::environment_spec::PlaceSpec;
use crate::error::{SimError, invalid};
use crate::occupancy_map::{OccupancyMap, UnknownCells};
use crate::pixel_neighbours::neighbours;
use crate::place_labels::{LabelImage, places_from_labels};
use crate::two_scale_segmentation::two_scale_rooms;
use serde::{Deserialize, Serialize};
use std::cmp::Reverse;
use std::collections::{BTreeMap, BinaryHeap};

/// How rooms are told apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SegmentationMethod {
    /// Doors are the short constrictions of the free space, whatever their width
    /// ([`crate::constriction_segmentation`]); needs no per-map tuning.
    Auto,
    /// Doors are the gaps at most `door_width_m` wide (the module docs' steps 1–3).
    #[default]
    DoorWidth,
    /// Doors narrower than `door_width_m` as `door-width` finds them, wider ones as `auto` does,
    /// then the pieces of one corridor joined ([`crate::corridor_merge`]).
    TwoScale,
}

impl SegmentationMethod {
    /// The method a settings file means: the one it names, else `door-width` when it gives a
    /// `door_width_m` (whatever the default), else the default.
    pub fn implied(named: Option<Self>, door_width_given: bool) -> Self {
        named.unwrap_or(if door_width_given {
            Self::DoorWidth
        } else {
            Self::default()
        })
    }
}

/// [`SegmentationParams`] as a settings file spells them: every key optional.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentationKeys {
    method: Option<SegmentationMethod>,
    door_width_m: Option<f64>,
    min_room_area_m2: Option<f64>,
    unknown: Option<UnknownCells>,
}

impl From<SegmentationKeys> for SegmentationParams {
    fn from(k: SegmentationKeys) -> Self {
        let d = Self::default();
        Self {
            method: SegmentationMethod::implied(k.method, k.door_width_m.is_some()),
            door_width_m: k.door_width_m.unwrap_or(d.door_width_m),
            min_room_area_m2: k.min_room_area_m2.unwrap_or(d.min_room_area_m2),
            unknown: k.unknown.unwrap_or(d.unknown),
        }
    }
}

/// Parameters of the room segmentation. In a settings file every key is optional; a file that
/// gives `door_width_m` but no `method` means `door-width` ([`SegmentationMethod::implied`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "SegmentationKeys")]
pub struct SegmentationParams {
    /// How rooms are told apart (default `door-width`).
    pub method: SegmentationMethod,
    /// With `door-width` and `two-scale`: the widest gap, metres, that separates two rooms by
    /// its width alone (0.3 to 5; default 1.0: office doors are
    /// 0.8–1.0 m and a corridor narrower than this would be cut at every constriction).
    pub door_width_m: f64,
    /// Rooms smaller than this, square metres, merge into a neighbour (0 to 10 000; default 4,
    /// a little more than a large closet).
    pub min_room_area_m2: f64,
    /// Whether unknown pixels are solid (default) or free space.
    pub unknown: UnknownCells,
}

impl Default for SegmentationParams {
    fn default() -> Self {
        Self {
            method: SegmentationMethod::DoorWidth,
            door_width_m: 1.0,
            min_room_area_m2: 4.0,
            unknown: UnknownCells::Obstacle,
        }
    }
}

impl SegmentationParams {
    /// The method and its parameters in words, e.g. `auto doors, minimum room 4 m²` or
    /// `door width 1 m, minimum room 4 m²`.
    pub fn describe(&self) -> String {
        let doors = match self.method {
            SegmentationMethod::Auto => "auto doors (constrictions)".to_string(),
            SegmentationMethod::DoorWidth => format!("door width {} m", self.door_width_m),
            SegmentationMethod::TwoScale => {
                format!("two-scale doors (door width {} m)", self.door_width_m)
            }
        };
        format!("{doors}, minimum room {} m²", self.min_room_area_m2)
    }

    /// Checks each parameter against its range.
    pub fn validate(&self) -> Result<(), SimError> {
        if !(self.door_width_m.is_finite() && (0.3..=5.0).contains(&self.door_width_m)) {
            return Err(invalid(
                "door_width_m",
                self.door_width_m,
                "0.3 ≤ door_width_m ≤ 5 (metres)",
            ));
        }
        if !(self.min_room_area_m2.is_finite() && (0.0..=10_000.0).contains(&self.min_room_area_m2))
        {
            return Err(invalid(
                "min_room_area_m2",
                self.min_room_area_m2,
                "0 ≤ min_room_area_m2 ≤ 10000 (square metres)",
            ));
        }
        Ok(())
    }
}

/// One room found by [`segment_rooms`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Room {
    /// Its label in [`RoomSegmentation::labels`] (1, 2, …).
    pub label: u32,
    /// Its pixels.
    pub pixels: usize,
    /// Its area, square metres.
    pub area_m2: f64,
    /// The pixel `(col, row)` of largest clearance: well inside the room (for labels).
    pub centre_pixel: (usize, usize),
}

/// Rooms found in a map's free space.
#[derive(Debug, Clone, PartialEq)]
pub struct RoomSegmentation {
    /// The room of each pixel (0 = none), the map's size.
    pub labels: LabelImage,
    /// The rooms, in label order.
    pub rooms: Vec<Room>,
}

impl RoomSegmentation {
    /// The rooms as places named `room-1`, `room-2`, …, traced and simplified within
    /// `tolerance_px` pixels.
    pub fn places(
        &self,
        map: &OccupancyMap,
        tolerance_px: f64,
    ) -> Result<Vec<PlaceSpec>, SimError> {
        places_from_labels(map, &self.labels, &BTreeMap::new(), "room", tolerance_px)
    }
}

/// Squared distances along one line to the nearest zero of `f` (Felzenszwalb & Huttenlocher's
/// lower envelope of parabolas); `f` holds 0 at sources and a large value elsewhere.
fn distance_1d(f: &[f64], out: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    let mut k = 0usize;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        let mut s;
        loop {
            let p = v[k];
            s = ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
            // z[0] is −∞, so k never goes below 0.
            if s <= z[k] {
                k -= 1;
            } else {
                break;
            }
        }
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f64::INFINITY;
    }
    k = 0;
    for (q, o) in out.iter_mut().enumerate() {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        let d = q as f64 - p as f64;
        *o = d * d + f[p];
    }
}

/// Exact squared Euclidean distance (pixels²) from each pixel to the nearest solid pixel, with
/// a frame of solid pixels around the image.
pub(crate) fn squared_distance_transform(width: usize, height: usize, solid: &[bool]) -> Vec<f64> {
    let (w, h) = (width + 2, height + 2);
    let big = ((w * w + h * h) as f64) * 4.0;
    let mut grid = vec![0.0f64; w * h];
    for r in 0..height {
        for c in 0..width {
            grid[(r + 1) * w + c + 1] = if solid[r * width + c] { 0.0 } else { big };
        }
    }
    let n = w.max(h);
    let (mut f, mut out) = (vec![0.0; n], vec![0.0; n]);
    let (mut v, mut z) = (vec![0usize; n], vec![0.0f64; n + 1]);
    for c in 0..w {
        for r in 0..h {
            f[r] = grid[r * w + c];
        }
        distance_1d(&f[..h], &mut out[..h], &mut v, &mut z);
        for r in 0..h {
            grid[r * w + c] = out[r];
        }
    }
    for r in 0..h {
        f[..w].copy_from_slice(&grid[r * w..(r + 1) * w]);
        distance_1d(&f[..w], &mut out[..w], &mut v, &mut z);
        grid[r * w..(r + 1) * w].copy_from_slice(&out[..w]);
    }
    let mut d = Vec::with_capacity(width * height);
    for r in 0..height {
        d.extend_from_slice(&grid[(r + 1) * w + 1..(r + 1) * w + 1 + width]);
    }
    d
}

/// Segments the free space of `map` into rooms (see the module docs for the method).
pub fn segment_rooms(
    map: &OccupancyMap,
    params: &SegmentationParams,
) -> Result<RoomSegmentation, SimError> {
    params.validate()?;
    let (w, h) = (map.width(), map.height());
    let solid = map.solid_mask(params.unknown);
    let d2 = squared_distance_transform(w, h, &solid);
    let res = map.resolution();
    let (label, rooms) = match params.method {
        SegmentationMethod::DoorWidth => door_width_seeds_grown(w, h, &solid, &d2, res, params),
        SegmentationMethod::Auto => constriction_basins(w, h, &solid, &d2, res),
        SegmentationMethod::TwoScale => {
            two_scale_rooms(w, h, &solid, &d2, res, params.door_width_m)
        }
    };
    Ok(merged_and_numbered(w, h, &d2, res, params, label, rooms))
}

/// Steps 1–3 of the module docs: the room of each pixel (0 = none) and the number of rooms.
fn door_width_seeds_grown(
    w: usize,
    h: usize,
    solid: &[bool],
    d2: &[f64],
    res: f64,
    params: &SegmentationParams,
) -> (Vec<u32>, u32) {
    let n = w * h;
    let clearance = |i: usize| (d2[i].sqrt() - 0.5) * res;
    let seed_clearance = params.door_width_m / 2.0;
    // Seeds: components of high-clearance pixels.
    let mut label = vec![0u32; n];
    let mut next_label = 0u32;
    let mut stack = Vec::new();
    for start in 0..n {
        if solid[start] || label[start] != 0 || clearance(start) <= seed_clearance {
            continue;
        }
        next_label += 1;
        label[start] = next_label;
        stack.push(start);
        while let Some(i) = stack.pop() {
            for j in neighbours(i, w, h) {
                if !solid[j] && label[j] == 0 && clearance(j) > seed_clearance {
                    label[j] = next_label;
                    stack.push(j);
                }
            }
        }
    }
    // Priority flood in decreasing clearance; squared distances are exact small integers.
    let key = |i: usize| (d2[i] as u64, Reverse(i));
    let mut heap: BinaryHeap<(u64, Reverse<usize>)> =
        (0..n).filter(|&i| label[i] != 0).map(key).collect();
    while let Some((_, Reverse(i))) = heap.pop() {
        for j in neighbours(i, w, h) {
            if !solid[j] && label[j] == 0 {
                label[j] = label[i];
                heap.push(key(j));
            }
        }
    }
    (label, next_label)
}

/// Steps 4–5 of the module docs on rooms labelled `1..=next_label` in `label`.
fn merged_and_numbered(
    w: usize,
    h: usize,
    d2: &[f64],
    res: f64,
    params: &SegmentationParams,
    mut label: Vec<u32>,
    next_label: u32,
) -> RoomSegmentation {
    // Merge small rooms.
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); next_label as usize + 1];
    for (i, &k) in label.iter().enumerate() {
        if k != 0 {
            members[k as usize].push(i);
        }
    }
    let min_pixels = params.min_room_area_m2 / (res * res);
    while let Some(small) = (1..members.len())
        .filter(|&k| !members[k].is_empty() && (members[k].len() as f64) < min_pixels)
        .min_by_key(|&k| (members[k].len(), k))
    {
        let mut border: BTreeMap<u32, usize> = BTreeMap::new();
        for &i in &members[small] {
            for j in neighbours(i, w, h) {
                let k = label[j];
                if k != 0 && k as usize != small {
                    *border.entry(k).or_default() += 1;
                }
            }
        }
        let pixels = std::mem::take(&mut members[small]);
        let target = border
            .iter()
            .max_by_key(|&(&k, &count)| (count, Reverse(k)))
            .map_or(0, |(&k, _)| k);
        for &i in &pixels {
            label[i] = target;
        }
        if target != 0 {
            members[target as usize].extend(pixels);
        }
    }
    // Renumber by first pixel.
    let mut order: Vec<(usize, usize)> = (1..members.len())
        .filter(|&k| !members[k].is_empty())
        .map(|k| (*members[k].iter().min().expect("non-empty"), k))
        .collect();
    order.sort_unstable();
    let mut renumber = vec![0u32; members.len()];
    let mut rooms = Vec::with_capacity(order.len());
    for (new, &(_, old)) in order.iter().enumerate() {
        let new_label = new as u32 + 1;
        renumber[old] = new_label;
        let centre = *members[old]
            .iter()
            .max_by_key(|&&i| (d2[i] as u64, Reverse(i)))
            .expect("non-empty");
        rooms.push(Room {
            label: new_label,
            pixels: members[old].len(),
            area_m2: members[old].len() as f64 * res * res,
            centre_pixel: (centre % w, centre / w),
        });
    }
    for k in &mut label {
        *k = renumber[*k as usize];
    }
    RoomSegmentation {
        labels: LabelImage {
            width: w,
            height: h,
            labels: label,
        },
        rooms,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::occupancy_map::Occupancy;

    fn brute_force_d2(w: usize, h: usize, solid: &[bool]) -> Vec<f64> {
        let mut sources: Vec<(i64, i64)> = Vec::new();
        for r in -1..=h as i64 {
            for c in -1..=w as i64 {
                let inside = r >= 0 && c >= 0 && r < h as i64 && c < w as i64;
                if !inside || solid[r as usize * w + c as usize] {
                    sources.push((c, r));
                }
            }
        }
        (0..w * h)
            .map(|i| {
                let (c, r) = ((i % w) as i64, (i / w) as i64);
                sources
                    .iter()
                    .map(|&(sc, sr)| ((sc - c).pow(2) + (sr - r).pow(2)) as f64)
                    .fold(f64::INFINITY, f64::min)
            })
            .collect()
    }

    #[test]
    fn distance_transform_is_exact() {
        let (w, h) = (23, 17);
        let solid: Vec<bool> = (0..w * h)
            .map(|i| (i * 7919) % 13 == 0 || i % 29 == 3)
            .collect();
        assert_eq!(
            squared_distance_transform(w, h, &solid),
            brute_force_d2(w, h, &solid)
        );
        let empty = vec![false; w * h];
        assert_eq!(
            squared_distance_transform(w, h, &empty),
            brute_force_d2(w, h, &empty)
        );
    }

    proptest::proptest! {
        #[test]
        fn distance_transform_equals_brute_force(
            w in 1usize..20,
            h in 1usize..20,
            bits in proptest::collection::vec(proptest::bool::weighted(0.15), 400),
        ) {
            let solid: Vec<bool> = bits[..w * h].to_vec();
            proptest::prop_assert_eq!(
                squared_distance_transform(w, h, &solid),
                brute_force_d2(w, h, &solid)
            );
        }
    }

    #[test]
    fn two_rooms_joined_by_a_door_are_two_rooms() {
        // 0.1 m pixels: two 3 m × 3 m rooms side by side, a 0.8 m door in the wall between.
        let (w, h) = (64, 32);
        let cells = (0..w * h)
            .map(|i| {
                let (c, r) = (i % w, i / w);
                let wall = c == 0
                    || r == 0
                    || c == w - 1
                    || r == h - 1
                    || (c == 31 && !(12..20).contains(&r));
                if wall {
                    Occupancy::Occupied
                } else {
                    Occupancy::Free
                }
            })
            .collect();
        let map = OccupancyMap::from_cells(w, h, 0.1, [0.0, 0.0, 0.0], cells).unwrap();
        let door_width = SegmentationParams {
            method: SegmentationMethod::DoorWidth,
            ..Default::default()
        };
        let seg = segment_rooms(&map, &door_width).unwrap();
        assert_eq!(seg.rooms.len(), 2, "{:?}", seg.rooms);
        // The split is in the door: every free pixel left of it is room 1, right of it room 2.
        assert_eq!(seg.labels.labels[10 * w + 10], 1);
        assert_eq!(seg.labels.labels[10 * w + 50], 2);
        // A wider door joins them.
        let wide = SegmentationParams {
            door_width_m: 0.6,
            ..door_width
        };
        assert_eq!(segment_rooms(&map, &wide).unwrap().rooms.len(), 1);
    }

    #[test]
    fn bad_parameters_are_named() {
        let map = OccupancyMap::from_cells(2, 2, 0.1, [0.0; 3], vec![Occupancy::Free; 4]).unwrap();
        for (p, key) in [
            (
                SegmentationParams {
                    door_width_m: 0.0,
                    ..Default::default()
                },
                "door_width_m",
            ),
            (
                SegmentationParams {
                    min_room_area_m2: -1.0,
                    ..Default::default()
                },
                "min_room_area_m2",
            ),
        ] {
            let e = segment_rooms(&map, &p).unwrap_err().to_string();
            assert!(e.contains(key), "{e}");
        }
    }
}

#[cfg(test)]
mod settings_tests {
    use super::*;

    fn parse(text: &str) -> SegmentationParams {
        serde_json::from_str(text).unwrap()
    }

    #[test]
    fn a_door_width_without_a_method_means_the_door_width_method() {
        assert_eq!(parse("{}").method, SegmentationMethod::DoorWidth);
        let old = parse(r#"{"door_width_m": 1.5}"#);
        assert_eq!(
            (old.method, old.door_width_m),
            (SegmentationMethod::DoorWidth, 1.5)
        );
        let named = parse(r#"{"door_width_m": 1.5, "method": "auto"}"#);
        assert_eq!(named.method, SegmentationMethod::Auto);
        let two = parse(r#"{"door_width_m": 0.9, "method": "two-scale"}"#);
        assert_eq!(
            (two.method, two.door_width_m),
            (SegmentationMethod::TwoScale, 0.9)
        );
        assert!(serde_json::from_str::<SegmentationParams>(r#"{"door_width": 1}"#).is_err());
    }
}
