//! Boundaries of a pixel region as closed rings along the pixel edges, and their
//! simplification (Douglas–Peucker within a tolerance).
//!
//! Coordinates are image coordinates in pixels: `u` grows to the right from the image's left
//! edge, `v` downwards from its top edge; pixel `(col, row)` spans `[col, col+1] × [row, row+1]`.
//!
//! A ring follows the edges between inside and outside pixels exactly (crack following; the
//! pixels outside the traced range count as outside, so every ring closes). Where two inside
//! pixels touch only at a corner the ring joins them: the region is 8-connected and its
//! complement 4-connected, so a ray cannot slip between two solid pixels that touch diagonally.
//! (Marching squares on the pixel centres was tried first: its rings cut every pixel corner by
//! 0.354 pixel, and rays clipping a corner then missed walls the raster has.)
//!
//! Rings are oriented with the region on the left as the image is seen (north up): an outer
//! boundary runs counter-clockwise, in the image as in the world, and a hole clockwise.

use std::collections::HashMap;

/// A point in image coordinates, pixels.
pub(crate) type ImagePoint = (f64, f64);

/// Unit steps along the pixel grid, as seen: right, down, left, up (`v` grows downwards).
const STEPS: [(i64, i64); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];

/// The closed boundary rings of the pixels for which `inside(col, row)` holds, within the
/// column range `cols` and row range `rows` (pixels outside count as outside). Rings are in
/// image coordinates with one vertex per pixel corner passed, in a deterministic order (by their
/// first edge in row-major order).
pub(crate) fn trace_rings(
    cols: std::ops::Range<usize>,
    rows: std::ops::Range<usize>,
    inside: impl Fn(usize, usize) -> bool,
) -> Vec<Vec<ImagePoint>> {
    let (c0, r0) = (cols.start as i64, rows.start as i64);
    let (w, h) = (cols.len() as i64, rows.len() as i64);
    if w == 0 || h == 0 {
        return Vec::new();
    }
    let at = |c: i64, r: i64| {
        c >= 0 && r >= 0 && c < w && r < h && inside((c0 + c) as usize, (r0 + r) as usize)
    };
    let vertex = |c: i64, r: i64| (r * (w + 1) + c) as u64;
    // Directed boundary edges (start vertex, step index) with the region on the left as seen.
    let mut edges: Vec<(i64, i64, usize)> = Vec::new();
    let mut outgoing: HashMap<u64, [Option<usize>; 2]> = HashMap::new();
    for r in 0..h {
        for c in 0..w {
            if !at(c, r) {
                continue;
            }
            let sides = [
                (!at(c - 1, r), (c, r, 1)),         // left side, walking down
                (!at(c, r + 1), (c, r + 1, 0)),     // bottom side, walking right
                (!at(c + 1, r), (c + 1, r + 1, 3)), // right side, walking up
                (!at(c, r - 1), (c + 1, r, 2)),     // top side, walking left
            ];
            for (open, e) in sides {
                if open {
                    let slot = outgoing.entry(vertex(e.0, e.1)).or_default();
                    let free = if slot[0].is_none() { 0 } else { 1 };
                    slot[free] = Some(edges.len());
                    edges.push(e);
                }
            }
        }
    }
    let mut used = vec![false; edges.len()];
    let mut rings = Vec::new();
    for first in 0..edges.len() {
        if used[first] {
            continue;
        }
        let mut ring = Vec::new();
        let mut e = first;
        loop {
            used[e] = true;
            let (c, r, dir) = edges[e];
            ring.push(((c + c0) as f64, (r + r0) as f64));
            let (nc, nr) = (c + STEPS[dir].0, r + STEPS[dir].1);
            let slot = outgoing[&vertex(nc, nr)];
            // At a saddle, turn right as seen (dir + 1): that keeps the diagonal inside pixels
            // joined.
            let next = match slot {
                [Some(a), Some(b)] => {
                    if edges[a].2 == (dir + 1) % 4 {
                        a
                    } else {
                        b
                    }
                }
                [Some(a), None] => a,
                _ => unreachable!("every boundary vertex has an outgoing edge"),
            };
            if next == first {
                break;
            }
            e = next;
        }
        rings.push(ring);
    }
    rings
}

/// Signed area of a ring as seen north up, pixels² (positive for an outer boundary as traced:
/// counter-clockwise as seen, which is clockwise in `(u, v)` with `v` down).
pub(crate) fn ring_area(ring: &[ImagePoint]) -> f64 {
    let n = ring.len();
    -(0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum::<f64>()
        / 2.0
}

/// Distance from `p` to the segment `a`–`b`.
fn segment_distance(p: ImagePoint, a: ImagePoint, b: ImagePoint) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
}

/// Douglas–Peucker on the open path `path[first..=last]`: marks in `keep` the vertices to keep so
/// that every dropped vertex lies within `tolerance` of the kept chord spanning it.
fn douglas_peucker(
    path: &[ImagePoint],
    first: usize,
    last: usize,
    tolerance: f64,
    keep: &mut [bool],
) {
    let mut stack = vec![(first, last)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (mut worst, mut worst_d) = (a, -1.0f64);
        for i in a + 1..b {
            let d = segment_distance(path[i], path[a], path[b]);
            if d > worst_d {
                worst = i;
                worst_d = d;
            }
        }
        if worst_d > tolerance {
            keep[worst] = true;
            stack.push((a, worst));
            stack.push((worst, b));
        }
    }
}

/// A closed ring simplified by Douglas–Peucker within `tolerance` (pixels): the simplified ring
/// stays within `tolerance` of the original and the original within `tolerance` of it (the
/// distance is to segments, so this is a Hausdorff bound). The ring is split at its first
/// vertex and the vertex farthest from it, both kept. A ring that would keep fewer than 3
/// vertices (a speck narrower than about twice the tolerance) keeps its exact outline, with
/// only collinear vertices removed.
pub(crate) fn simplify_ring(ring: &[ImagePoint], tolerance: f64) -> Vec<ImagePoint> {
    let n = ring.len();
    if n <= 3 {
        return ring.to_vec();
    }
    let far = (1..n)
        .max_by(|&i, &j| {
            let d = |k: usize| (ring[k].0 - ring[0].0).hypot(ring[k].1 - ring[0].1);
            d(i).total_cmp(&d(j)).then(j.cmp(&i))
        })
        .unwrap_or(1);
    let mut path = ring.to_vec();
    path.push(ring[0]);
    let mut keep = vec![false; n + 1];
    keep[0] = true;
    keep[far] = true;
    douglas_peucker(&path, 0, far, tolerance, &mut keep);
    douglas_peucker(&path, far, n, tolerance, &mut keep);
    let out: Vec<ImagePoint> = (0..n).filter(|&i| keep[i]).map(|i| ring[i]).collect();
    if out.len() < 3 && tolerance > 0.0 {
        simplify_ring(ring, 0.0)
    } else {
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mask(rows: &[&str]) -> (usize, usize, Vec<bool>) {
        let w = rows[0].len();
        let cells = rows
            .iter()
            .flat_map(|r| r.bytes().map(|b| b == b'#'))
            .collect();
        (w, rows.len(), cells)
    }

    fn trace(rows: &[&str]) -> Vec<Vec<ImagePoint>> {
        let (w, h, m) = mask(rows);
        trace_rings(0..w, 0..h, |c, r| m[r * w + c])
    }

    #[test]
    fn one_pixel_is_its_square() {
        let rings = trace(&["...", ".#.", "..."]);
        assert_eq!(rings.len(), 1);
        assert_eq!(
            rings[0],
            vec![(1.0, 1.0), (1.0, 2.0), (2.0, 2.0), (2.0, 1.0)]
        );
        assert!((ring_area(&rings[0]) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_hole_runs_the_other_way_and_diagonal_pixels_join() {
        let rings = trace(&["#####", "#...#", "#...#", "#####"]);
        assert_eq!(rings.len(), 2);
        let areas: Vec<f64> = rings.iter().map(|r| ring_area(r)).collect();
        assert!(
            areas.iter().any(|&a| a > 0.0) && areas.iter().any(|&a| a < 0.0),
            "{areas:?}"
        );
        // Two pixels touching at a corner form one region.
        assert_eq!(trace(&["#.", ".#"]).len(), 1);
        // Region at the image edge still closes.
        assert_eq!(trace(&["##", "##"]).len(), 1);
    }

    #[test]
    fn simplification_straightens_a_rectangle_within_tolerance() {
        let rows: Vec<String> = (0..20)
            .map(|r| {
                (0..30)
                    .map(|c| {
                        if (3..27).contains(&c) && (4..16).contains(&r) {
                            '#'
                        } else {
                            '.'
                        }
                    })
                    .collect()
            })
            .collect();
        let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
        let rings = trace(&refs);
        assert_eq!(rings.len(), 1);
        let s = simplify_ring(&rings[0], 0.5);
        assert_eq!(s.len(), 4, "{s:?}");
        assert!((ring_area(&s) - 24.0 * 12.0).abs() < 1e-9);
        for p in &rings[0] {
            let n = s.len();
            let d = (0..n)
                .map(|i| segment_distance(*p, s[i], s[(i + 1) % n]))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= 0.5 + 1e-12);
        }
    }

    #[test]
    fn a_speck_is_kept_unsimplified() {
        let rings = trace(&["...", ".#.", "..."]);
        assert_eq!(simplify_ring(&rings[0], 2.0).len(), 4);
        // A 2 × 1 speck loses only its collinear midpoints.
        let rings = trace(&["....", ".##.", "...."]);
        assert_eq!(rings[0].len(), 6);
        assert_eq!(simplify_ring(&rings[0], 2.0).len(), 4);
    }

    fn even_odd(rings: &[Vec<ImagePoint>], p: ImagePoint) -> bool {
        let mut inside = false;
        for ring in rings {
            let n = ring.len();
            for i in 0..n {
                let (a, b) = (ring[i], ring[(i + 1) % n]);
                if (a.1 > p.1) != (b.1 > p.1) && p.0 < (b.0 - a.0) * (p.1 - a.1) / (b.1 - a.1) + a.0
                {
                    inside = !inside;
                }
            }
        }
        inside
    }

    fn ring_distance(p: ImagePoint, ring: &[ImagePoint]) -> f64 {
        let n = ring.len();
        (0..n)
            .map(|i| segment_distance(p, ring[i], ring[(i + 1) % n]))
            .fold(f64::INFINITY, f64::min)
    }

    proptest::proptest! {
        #[test]
        fn rings_contain_exactly_the_region_and_simplify_within_tolerance(
            w in 1usize..14,
            h in 1usize..14,
            bits in proptest::collection::vec(proptest::bool::ANY, 196),
            tolerance in 0.0f64..2.5,
        ) {
            let inside = |c: usize, r: usize| bits[r * 14 + c];
            let rings = trace_rings(0..w, 0..h, inside);
            for r in 0..h {
                for c in 0..w {
                    let centre = (c as f64 + 0.5, r as f64 + 0.5);
                    proptest::prop_assert_eq!(even_odd(&rings, centre), inside(c, r), "pixel {},{}", c, r);
                }
            }
            let total: f64 = rings.iter().map(|r| ring_area(r)).sum();
            let count = (0..w * h).filter(|&i| inside(i % w, i / w)).count();
            proptest::prop_assert!((total - count as f64).abs() < 1e-9);
            for ring in &rings {
                let s = simplify_ring(ring, tolerance);
                proptest::prop_assert!(s.len() >= 3);
                for &p in ring {
                    proptest::prop_assert!(ring_distance(p, &s) <= tolerance + 1e-9);
                }
                for &p in &s {
                    proptest::prop_assert!(ring_distance(p, ring) <= 1e-9);
                }
            }
        }
    }
}
