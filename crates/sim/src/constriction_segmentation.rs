//! Rooms without a door width: the `auto` room segmentation. Doors are found as the *critical
//! points* of the clearance map in the manner of Thrun's critical lines (Thrun, "Learning
//! metric-topological maps for indoor mobile robot navigation", Artificial Intelligence 99,
//! 1998) and the Voronoi segmentation of Bormann et al. (ICRA 2016, "Room segmentation: survey,
//! implementation, and analysis"): points of the free space's skeleton where the clearance has a
//! local minimum between two wider parts, the critical line running between the two walls
//! nearest to it. Here the skeleton is not traced; its critical points are the saddles of the
//! clearance function, found by a watershed (a merge tree) of the distance transform:
//!
//! 1. Basins: the free pixels in decreasing clearance (ties by pixel index) each join the basin
//!    of the processed 4-neighbour whose peak is highest (ties: the older basin), or start a new
//!    basin. Where a pixel touches a second basin, the first such pixel (the highest) is the
//!    *saddle* between the two.
//! 2. A saddle of clearance `s` is a door when it is a short constriction: on each side of its
//!    critical line (the line through it towards its nearest solid pixel), within
//!    [`SIDE_REACH`]` · s` of it (but at least [`MIN_SIDE_REACH_PX`] pixels), the free space
//!    reaches a clearance of at least [`WIDENING`]` · s`.
//!    The ratio is scale-free, so a door may be of any width: a 2 m door onto a 2 m corridor
//!    widens by 25 % into the junction in front of it, while a corridor between two doors (a
//!    long constriction) does not widen on both sides within that reach. The least reach
//!    makes a crack a door too: a gap of a pixel or two in a wall (the dotted walls of a real
//!    map) or between a wall and furniture, whose reach would otherwise hold no pixel to widen.
//! 3. A critical line must end on walls: a saddle whose nearest solid pixels include a free
//!    standing object (a solid component of less than [`ISLAND_MAX_M2`], such as a table, not
//!    touching the image's edge) is a gap beside furniture, not a door.
//! 4. Rooms: the basins joined by every saddle that is not a door (connected components of the
//!    basin graph without its door edges).
//!
//! The shared steps of [`crate::segment_rooms`] (small rooms merged, rooms numbered) follow.
//! Deterministic: the order of every step is fixed by clearance and pixel index.

use crate::pixel_neighbours::neighbours;
use std::collections::BTreeMap;

/// A door must widen to this multiple of its clearance on both sides. Chosen with
/// [`SIDE_REACH`] on generated buildings of seeds 101–105 (doors 0.8–2 m, corridors 1.5–3 m),
/// which the quality test (seeds 1–5) does not use.
pub const WIDENING: f64 = 1.12;
/// How far from the saddle, in multiples of its clearance, each side may widen.
pub const SIDE_REACH: f64 = 1.25;
/// The least reach of each side, in pixels. [`SIDE_REACH`]` · s` is under one pixel for a
/// saddle of clearance under 0.8 pixels, a crack, where no pixel lies on a side to show a
/// widening, so without a least reach a crack in a wall was never a door and merged the rooms on
/// both sides: 2 pixels gave, on generated buildings of seeds 101–105 (5 cm pixels), recall
/// 1.000 and 0.987 (12 and 30 rooms) against 0.938 and 0.910 without, and any value from 1.5 to
/// 5 gave the same figures there.
pub const MIN_SIDE_REACH_PX: f64 = 2.0;
/// Solid components smaller than this, square metres, are furniture, not walls.
pub const ISLAND_MAX_M2: f64 = 2.0;

/// Union–find root of `x`, halving paths.
fn root(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let p = parent[parent[x as usize] as usize];
        parent[x as usize] = p;
        x = p;
    }
    x
}

/// True for each solid pixel of a free-standing object: its 8-connected solid component is
/// smaller than `max_pixels` and does not touch the image's edge.
fn island_mask(w: usize, h: usize, solid: &[bool], max_pixels: f64) -> Vec<bool> {
    let mut seen = vec![false; w * h];
    let mut island = vec![false; w * h];
    let mut stack = Vec::new();
    let mut component = Vec::new();
    for start in 0..w * h {
        if !solid[start] || seen[start] {
            continue;
        }
        seen[start] = true;
        stack.push(start);
        component.clear();
        let mut touches_edge = false;
        while let Some(i) = stack.pop() {
            component.push(i);
            let (c, r) = ((i % w) as i64, (i / w) as i64);
            touches_edge |= c == 0 || r == 0 || c as usize == w - 1 || r as usize == h - 1;
            for (dc, dr) in [
                (-1, -1),
                (0, -1),
                (1, -1),
                (-1, 0),
                (1, 0),
                (-1, 1),
                (0, 1),
                (1, 1),
            ] {
                let (cc, rr) = (c + dc, r + dr);
                if cc < 0 || rr < 0 || cc as usize >= w || rr as usize >= h {
                    continue;
                }
                let j = rr as usize * w + cc as usize;
                if solid[j] && !seen[j] {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
        if !touches_edge && (component.len() as f64) < max_pixels {
            for &i in &component {
                island[i] = true;
            }
        }
    }
    island
}

/// The nearest solid pixel to `p` (`None` when none lies within its distance's window, as for
/// a pixel whose nearest solid is the frame outside the image), first in row-major order.
fn nearest_solid(w: usize, h: usize, solid: &[bool], d2: &[f64], p: usize) -> Option<(i64, i64)> {
    let (c, r) = ((p % w) as i64, (p / w) as i64);
    let k = d2[p].sqrt().ceil() as i64;
    let mut best: Option<(i64, (i64, i64))> = None;
    for rr in (r - k).max(0)..=(r + k).min(h as i64 - 1) {
        for cc in (c - k).max(0)..=(c + k).min(w as i64 - 1) {
            let e = (cc - c).pow(2) + (rr - r).pow(2);
            if solid[rr as usize * w + cc as usize] && best.is_none_or(|b| e < b.0) {
                best = Some((e, (cc, rr)));
            }
        }
    }
    best.map(|b| b.1)
}

/// The largest squared distance among free pixels within `reach` pixels of `p` on the
/// `sign` side (+1 or −1) of the line through `p` along `across` (the critical line).
#[allow(clippy::too_many_arguments)]
fn peak_on_side(
    w: usize,
    h: usize,
    solid: &[bool],
    d2: &[f64],
    p: usize,
    across: (f64, f64),
    sign: f64,
    reach: f64,
) -> f64 {
    let (c, r) = ((p % w) as i64, (p / w) as i64);
    let along = (-across.1, across.0);
    let k = reach.ceil() as i64;
    let mut best = 0.0f64;
    for rr in (r - k).max(0)..=(r + k).min(h as i64 - 1) {
        for cc in (c - k).max(0)..=(c + k).min(w as i64 - 1) {
            let q = rr as usize * w + cc as usize;
            let (dx, dy) = ((cc - c) as f64, (rr - r) as f64);
            if !solid[q]
                && dx * dx + dy * dy <= reach * reach
                && sign * (dx * along.0 + dy * along.1) > 0.5
            {
                best = best.max(d2[q]);
            }
        }
    }
    best
}

/// True when a solid pixel of a free-standing object is among the nearest solid pixels of `p`
/// (those within one and a half pixels of its distance to the nearest).
fn touches_island(w: usize, h: usize, island: &[bool], d2: &[f64], p: usize) -> bool {
    let (c, r) = ((p % w) as i64, (p / w) as i64);
    let reach = d2[p].sqrt() + 1.5;
    let k = reach.ceil() as i64;
    for rr in (r - k).max(0)..=(r + k).min(h as i64 - 1) {
        for cc in (c - k).max(0)..=(c + k).min(w as i64 - 1) {
            let q = rr as usize * w + cc as usize;
            if island[q] && (((cc - c).pow(2) + (rr - r).pow(2)) as f64) <= reach * reach {
                return true;
            }
        }
    }
    false
}

/// Step 1 of the module docs: the basins of the clearance map and the saddle between each
/// pair of touching basins.
#[derive(Debug)]
pub(crate) struct MergeTree {
    /// The basin of each pixel (1, 2, …; 0 = solid).
    pub basin: Vec<u32>,
    /// The peak squared distance of each basin (index 0 unused).
    pub peak: Vec<f64>,
    /// The saddle pixel of each pair of touching basins `(smaller, larger)`.
    pub saddles: BTreeMap<(u32, u32), usize>,
}

impl MergeTree {
    /// The basins and saddles of the free pixels, `d2` the squared distance to the nearest solid.
    pub(crate) fn of(w: usize, h: usize, solid: &[bool], d2: &[f64]) -> Self {
        let n = w * h;
        let mut order: Vec<usize> = (0..n).filter(|&i| !solid[i]).collect();
        order.sort_unstable_by(|&a, &b| d2[b].total_cmp(&d2[a]).then(a.cmp(&b)));
        let mut basin = vec![0u32; n];
        let mut peak: Vec<f64> = vec![0.0];
        let mut saddles: BTreeMap<(u32, u32), usize> = BTreeMap::new();
        for &p in &order {
            let mut touching: Vec<u32> = neighbours(p, w, h)
                .map(|q| basin[q])
                .filter(|&b| b != 0)
                .collect();
            touching.sort_unstable();
            touching.dedup();
            let Some(&joined) = touching.iter().max_by(|&&a, &&b| {
                peak[a as usize]
                    .total_cmp(&peak[b as usize])
                    .then(b.cmp(&a))
            }) else {
                basin[p] = peak.len() as u32;
                peak.push(d2[p]);
                continue;
            };
            basin[p] = joined;
            for &other in touching.iter().filter(|&&b| b != joined) {
                saddles
                    .entry((joined.min(other), joined.max(other)))
                    .or_insert(p);
            }
        }
        Self {
            basin,
            peak,
            saddles,
        }
    }

    /// Rooms: the basins joined across every saddle for which `joins` holds, numbered 1, 2, …
    /// by their smallest basin; the room of each pixel (0 = solid) and the number of rooms.
    pub(crate) fn rooms(&self, mut joins: impl FnMut(u32, u32, usize) -> bool) -> (Vec<u32>, u32) {
        let mut parent: Vec<u32> = (0..self.peak.len() as u32).collect();
        for (&(a, b), &p) in &self.saddles {
            if joins(a, b, p) {
                let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                parent[ra.max(rb) as usize] = ra.min(rb);
            }
        }
        let mut room_of_root = vec![0u32; self.peak.len()];
        let mut rooms = 0u32;
        for b in 1..self.peak.len() as u32 {
            let r = root(&mut parent, b);
            if room_of_root[r as usize] == 0 {
                rooms += 1;
                room_of_root[r as usize] = rooms;
            }
        }
        let mut room_of_basin = vec![0u32; self.peak.len()];
        for b in 1..self.peak.len() as u32 {
            room_of_basin[b as usize] = room_of_root[root(&mut parent, b) as usize];
        }
        (
            self.basin
                .iter()
                .map(|&b| room_of_basin[b as usize])
                .collect(),
            rooms,
        )
    }
}

/// Steps 2–3 of the module docs: whether the saddle pixel `p` is a door.
#[derive(Debug)]
pub(crate) struct DoorTest<'a> {
    w: usize,
    h: usize,
    solid: &'a [bool],
    d2: &'a [f64],
    island: Vec<bool>,
}

impl<'a> DoorTest<'a> {
    /// The test on a map of `w × h` pixels of `res` metres.
    pub(crate) fn new(w: usize, h: usize, solid: &'a [bool], d2: &'a [f64], res: f64) -> Self {
        let island = island_mask(w, h, solid, ISLAND_MAX_M2 / (res * res));
        Self {
            w,
            h,
            solid,
            d2,
            island,
        }
    }

    /// True when the saddle pixel `p` is a short constriction between walls.
    pub(crate) fn is_door(&self, p: usize) -> bool {
        let (w, h, solid, d2) = (self.w, self.h, self.solid, self.d2);
        let s = (d2[p].sqrt() - 0.5).max(0.5);
        let reach = (SIDE_REACH * s).max(MIN_SIDE_REACH_PX);
        nearest_solid(w, h, solid, d2, p).is_some_and(|(qc, qr)| {
            let (dx, dy) = (((p % w) as i64 - qc) as f64, ((p / w) as i64 - qr) as f64);
            let norm = dx.hypot(dy).max(1e-9);
            let across = (dx / norm, dy / norm);
            let widens = |sign: f64| {
                peak_on_side(w, h, solid, d2, p, across, sign, reach).sqrt() - 0.5 >= WIDENING * s
            };
            widens(1.0) && widens(-1.0)
        }) && !touches_island(w, h, &self.island, d2, p)
    }
}

/// Steps 1–4 of the module docs: the room of each free pixel (1, 2, …) and the number of rooms.
/// `d2` holds the squared distance to the nearest solid pixel, `res` the metres per pixel.
pub(crate) fn constriction_basins(
    w: usize,
    h: usize,
    solid: &[bool],
    d2: &[f64],
    res: f64,
) -> (Vec<u32>, u32) {
    let tree = MergeTree::of(w, h, solid, d2);
    let doors = DoorTest::new(w, h, solid, d2, res);
    tree.rooms(|_, _, p| !doors.is_door(p))
}
