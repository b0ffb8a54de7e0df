//! The `two-scale` room segmentation: each rule where it holds. Doors narrower than the door
//! width are found as `door-width` finds them, wider openings as `auto` finds them, and pieces of
//! one corridor that either rule cut apart are joined again ([`crate::corridor_merge`]). On one
//! merge tree of the clearance map ([`MergeTree`], the basins and saddles of `auto`):
//!
//! 1. A basin whose peak clearance is at most `door_width_m / 2` (no seed of `door-width`) joins
//!    its neighbour across its highest saddle only, as `door-width`'s flood gives its pixels to
//!    one seed.
//! 2. Between two basins that both rise above `door_width_m / 2`, a saddle of clearance at most
//!    `door_width_m / 2` (a gap at most a door wide) is a door: `door-width`'s rule.
//! 3. A wider saddle is a door when `auto`'s test holds ([`DoorTest`]: a short constriction,
//!    widening on both sides, between walls).
//! 4. Rooms are the basins joined across every saddle that is not a door; then adjacent pieces
//!    whose shared border is nearly as wide as the wider of them are joined
//!    ([`crate::corridor_merge::corridor_merged`]).
//!
//! `door-width` on its own misses doors wider than `door_width_m` (generated floors' doors are up
//! to 2 m); `auto` on its own breaks a real corridor wherever clutter makes a short
//! constriction of it and misses narrow doors among clutter (docs/DECISIONS.md §11).
//! Deterministic: every step's order is fixed by clearance and pixel index.

use crate::constriction_segmentation::{DoorTest, MergeTree};
use crate::corridor_merge::corridor_merged;

/// Steps 1–4 of the module docs: the room of each free pixel (0 = solid; labels may skip
/// numbers) and the largest label. `d2` holds the squared distance to the nearest solid pixel
/// (pixels²), `res` the metres per pixel.
pub(crate) fn two_scale_rooms(
    w: usize,
    h: usize,
    solid: &[bool],
    d2: &[f64],
    res: f64,
    door_width_m: f64,
) -> (Vec<u32>, u32) {
    let tree = MergeTree::of(w, h, solid, d2);
    let doors = DoorTest::new(w, h, solid, d2, res);
    // Clearance (d − ½) · res above door_width_m / 2, in squared pixels.
    let seed_d2 = (door_width_m / 2.0 / res + 0.5).powi(2);
    let low = |x: u32| tree.peak[x as usize] <= seed_d2;
    // The highest saddle of each basin (ties: the first pixel).
    let mut highest: Vec<Option<usize>> = vec![None; tree.peak.len()];
    for (&(a, b), &p) in &tree.saddles {
        for x in [a, b] {
            let cur = &mut highest[x as usize];
            if cur.is_none_or(|q| d2[p] > d2[q] || (d2[p] == d2[q] && p < q)) {
                *cur = Some(p);
            }
        }
    }
    let (label, rooms) = tree.rooms(|a, b, p| {
        if low(a) || low(b) {
            let via = |x: u32| low(x) && highest[x as usize] == Some(p);
            via(a) || via(b)
        } else {
            d2[p] > seed_d2 && !doors.is_door(p)
        }
    });
    (corridor_merged(w, h, d2, label, rooms), rooms)
}
