//! Places from a label raster of a map's size: 0 = no place, `k` = place `k`. Each label's
//! pixels are traced into rings along the pixel edges and simplified like walls. A hole is kept
//! only when it holds another place's pixels (a room enclosed by a ring corridor); holes of
//! furniture or unlabelled pixels are filled, since pose sampling already refuses solid pixels.
//! The rings of one label become one [`PlaceSpec`] polygon joined by zero-width bridges, each
//! piece at its vertex nearest to the polygon so far (a "keyhole" polygon: a bridge is walked
//! there and back, so the even–odd containment test and the signed area see exactly the union
//! of the pieces minus the kept holes).

use crate::contour::{ImagePoint, ring_area, simplify_ring, trace_rings};
use crate::environment_spec::{PlaceSpec, PointSpec};
use crate::error::{SimError, env_error};
use crate::occupancy_map::OccupancyMap;
use std::collections::BTreeMap;

/// A raster of place labels, row-major, row 0 at the top (as image files store it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LabelImage {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `width × height` labels: 0 = no place, `k` = place `k`.
    pub labels: Vec<u32>,
}

/// Column and row ranges (half-open) of each non-zero label.
fn label_bounds(labels: &LabelImage) -> BTreeMap<u32, [usize; 4]> {
    let mut b: BTreeMap<u32, [usize; 4]> = BTreeMap::new();
    for (i, &k) in labels.labels.iter().enumerate() {
        if k == 0 {
            continue;
        }
        let (c, r) = (i % labels.width, i / labels.width);
        let e = b.entry(k).or_insert([c, c + 1, r, r + 1]);
        *e = [e[0].min(c), e[1].max(c + 1), e[2].min(r), e[3].max(r + 1)];
    }
    b
}

/// One polygon from rings, the first (largest) first, each further ring bridged in at the pair
/// of vertices nearest each other.
fn keyhole(rings: Vec<Vec<ImagePoint>>) -> Vec<ImagePoint> {
    let mut rings = rings.into_iter();
    let Some(mut out) = rings.next() else {
        return Vec::new();
    };
    for ring in rings {
        let d2 = |a: ImagePoint, b: ImagePoint| (a.0 - b.0).powi(2) + (a.1 - b.1).powi(2);
        let (mut best, mut at, mut from) = (f64::INFINITY, 0, 0);
        for (i, &p) in out.iter().enumerate() {
            for (j, &q) in ring.iter().enumerate() {
                let d = d2(p, q);
                if d < best {
                    (best, at, from) = (d, i, j);
                }
            }
        }
        let mut joined = Vec::with_capacity(out.len() + ring.len() + 2);
        joined.extend_from_slice(&out[..=at]);
        joined.extend(ring[from..].iter().chain(&ring[..=from]).copied());
        joined.extend_from_slice(&out[at..]);
        out = joined;
    }
    out
}

/// True when pixel centre `p` lies inside `ring` (even–odd).
fn ring_contains(ring: &[ImagePoint], p: ImagePoint) -> bool {
    let n = ring.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < (b.0 - a.0) * (p.1 - a.1) / (b.1 - a.1) + a.0 {
            inside = !inside;
        }
    }
    inside
}

/// The place polygon of label `k` within its pixel bounds `[c0, c1, r0, r1]`, in world
/// coordinates, simplified within `tolerance_px`; outer boundaries counter-clockwise.
fn label_polygon(
    map: &OccupancyMap,
    labels: &LabelImage,
    k: u32,
    bounds: [usize; 4],
    tolerance_px: f64,
) -> Vec<PointSpec> {
    let w = labels.width;
    let at = |c: usize, r: usize| labels.labels[r * w + c];
    let holds_other_place = |ring: &[ImagePoint]| {
        let (mut u0, mut u1, mut v0, mut v1) = (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
        for &(u, v) in ring {
            (u0, u1, v0, v1) = (u0.min(u), u1.max(u), v0.min(v), v1.max(v));
        }
        (v0 as usize..v1 as usize).any(|r| {
            (u0 as usize..u1 as usize).any(|c| {
                let l = at(c, r);
                l != 0 && l != k && ring_contains(ring, (c as f64 + 0.5, r as f64 + 0.5))
            })
        })
    };
    let mut rings: Vec<(f64, Vec<ImagePoint>)> =
        trace_rings(bounds[0]..bounds[1], bounds[2]..bounds[3], |c, r| {
            at(c, r) == k
        })
        .into_iter()
        .map(|r| (ring_area(&r), r))
        .filter(|(area, r)| *area > 0.0 || holds_other_place(r))
        .map(|(area, r)| (area, simplify_ring(&r, tolerance_px)))
        .collect();
    // Largest outer boundary first; ties by trace order (the sort is stable).
    rings.sort_by(|a, b| b.0.total_cmp(&a.0));
    keyhole(rings.into_iter().map(|(_, r)| r).collect())
        .into_iter()
        .map(|(u, v)| {
            let p = map.image_to_world(u, v);
            [p.x, p.y]
        })
        .collect()
}

/// The places of a label raster for `map`: one per non-zero label, in increasing label order,
/// named from `names` or `{default_prefix}-{k}`. Errors: a raster of another size than the
/// map, or a name for a label that no pixel carries.
pub fn places_from_labels(
    map: &OccupancyMap,
    labels: &LabelImage,
    names: &BTreeMap<u32, String>,
    default_prefix: &str,
    tolerance_px: f64,
) -> Result<Vec<PlaceSpec>, SimError> {
    if (labels.width, labels.height) != (map.width(), map.height()) {
        return Err(SimError::SizeMismatch {
            what: "the label image".into(),
            width: labels.width,
            height: labels.height,
            expected_width: map.width(),
            expected_height: map.height(),
        });
    }
    if labels.labels.len() != labels.width * labels.height {
        return Err(env_error(
            "label image",
            format!(
                "{} labels for {} × {} pixels",
                labels.labels.len(),
                labels.width,
                labels.height
            ),
        ));
    }
    let bounds = label_bounds(labels);
    if let Some((k, name)) = names.iter().find(|(k, _)| !bounds.contains_key(k)) {
        return Err(env_error(
            format!("label {k} ({name:?})"),
            format!(
                "no pixel of the label image has label {k}; it has labels {}",
                bounds
                    .keys()
                    .map(u32::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    Ok(bounds
        .iter()
        .map(|(&k, &b)| PlaceSpec {
            name: names
                .get(&k)
                .cloned()
                .unwrap_or_else(|| format!("{default_prefix}-{k}")),
            polygon: Some(label_polygon(map, labels, k, b, tolerance_px)),
            rect: None,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::occupancy_map::Occupancy;
    use crate::polygon::Polygon;
    use placelearn_grid::Point2;

    fn map(w: usize, h: usize) -> OccupancyMap {
        OccupancyMap::from_cells(w, h, 0.5, [10.0, 20.0, 0.0], vec![Occupancy::Free; w * h])
            .unwrap()
    }

    fn polygon(p: &PlaceSpec) -> Polygon {
        Polygon::new(
            p.polygon
                .as_ref()
                .unwrap()
                .iter()
                .map(|q| Point2::new(q[0], q[1]))
                .collect(),
        )
    }

    #[test]
    fn a_ring_shaped_label_keeps_its_hole_and_pieces() {
        // Label 1: a 6×6 square ring with a 2×2 hole, plus a separate 2×2 piece; label 2 in the hole.
        let (w, h) = (12, 8);
        let mut labels = vec![0u32; w * h];
        for r in 1..7 {
            for c in 1..7 {
                labels[r * w + c] = if (3..5).contains(&r) && (3..5).contains(&c) {
                    2
                } else {
                    1
                };
            }
        }
        for r in 2..4 {
            for c in 9..11 {
                labels[r * w + c] = 1;
            }
        }
        let m = map(w, h);
        let img = LabelImage {
            width: w,
            height: h,
            labels,
        };
        let names = BTreeMap::from([(2, "inner".to_string())]);
        let places = places_from_labels(&m, &img, &names, "place", 0.0).unwrap();
        assert_eq!(places.len(), 2);
        assert_eq!(
            (places[0].name.as_str(), places[1].name.as_str()),
            ("place-1", "inner")
        );
        let outer = polygon(&places[0]);
        let inner = polygon(&places[1]);
        assert!(outer.problem().is_none());
        // Every pixel centre is in exactly the polygon of its label.
        for r in 0..h {
            for c in 0..w {
                let p = m.pixel_centre(c, r);
                let k = img.labels[r * w + c];
                assert_eq!(outer.contains(p), k == 1, "pixel {c},{r}");
                assert_eq!(inner.contains(p), k == 2, "pixel {c},{r}");
            }
        }
        assert!(outer.signed_area() > 0.0);
    }

    #[test]
    fn a_hole_without_another_place_is_filled() {
        // Label 1 around an unlabelled 2 × 2 hole (furniture).
        let (w, h) = (6, 6);
        let labels: Vec<u32> = (0..w * h)
            .map(|i| {
                let (c, r) = (i % w, i / w);
                u32::from(
                    (1..5).contains(&c)
                        && (1..5).contains(&r)
                        && !((2..4).contains(&c) && (2..4).contains(&r)),
                )
            })
            .collect();
        let m = map(w, h);
        let img = LabelImage {
            width: w,
            height: h,
            labels,
        };
        let places = places_from_labels(&m, &img, &BTreeMap::new(), "place", 1.0).unwrap();
        let p = polygon(&places[0]);
        assert_eq!(p.vertices().len(), 4, "{:?}", p.vertices());
        assert!(p.contains(m.pixel_centre(2, 2)));
        assert!((p.signed_area() - 16.0 * 0.25).abs() < 1e-9);
    }

    #[test]
    fn wrong_size_and_unused_names_are_errors() {
        let m = map(4, 3);
        let img = LabelImage {
            width: 3,
            height: 4,
            labels: vec![1; 12],
        };
        let e = places_from_labels(&m, &img, &BTreeMap::new(), "place", 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("3 × 4") && e.contains("4 × 3"), "{e}");
        let img = LabelImage {
            width: 4,
            height: 3,
            labels: vec![1; 12],
        };
        let names = BTreeMap::from([(5, "ghost".to_string())]);
        let e = places_from_labels(&m, &img, &names, "place", 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("label 5") && e.contains("ghost"), "{e}");
    }
}
