//! Overlap tests between convex polygons, wall segments and the robot's disc: what a moved or
//! added object must not touch. Exact in `f64` (separating axes), independent of the parry2d
//! geometry that rays are cast against.

use placelearn_grid::Point2;

/// Whether the projections of `points` onto the axis `n` span an interval `[lo, hi]`.
fn project(points: &[Point2], n: (f64, f64)) -> (f64, f64) {
    points
        .iter()
        .map(|p| p.x * n.0 + p.y * n.1)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
}

/// Whether some edge normal of `a` separates `a` from `b` (touching counts as separated).
fn separated_by_edges_of(a: &[Point2], b: &[Point2]) -> bool {
    (0..a.len()).any(|i| {
        let (p, q) = (a[i], a[(i + 1) % a.len()]);
        let n = (p.y - q.y, q.x - p.x);
        if n.0 == 0.0 && n.1 == 0.0 {
            return false;
        }
        let (a_lo, a_hi) = project(a, n);
        let (b_lo, b_hi) = project(b, n);
        a_hi <= b_lo || b_hi <= a_lo
    })
}

/// Whether two convex shapes, each given by its vertices in order (a segment is two), share
/// interior: the separating axis test over the edge normals of both. Shapes that only touch
/// along an edge or at a point do not overlap.
pub(crate) fn convex_overlap(a: &[Point2], b: &[Point2]) -> bool {
    !(separated_by_edges_of(a, b) || separated_by_edges_of(b, a))
}

/// Distance from `p` to the segment `a`–`b`.
fn distance_to_segment(p: Point2, a: Point2, b: Point2) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.x - a.x) * dx + (p.y - a.y) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    Point2::new(a.x + t * dx, a.y + t * dy).distance(p)
}

/// Whether the disc of `radius` about `centre` touches the convex polygon `polygon`: the centre
/// is inside it or within `radius` of an edge. A disc at exactly `radius` counts as touching, as
/// in robot pose sampling (a pose is free only when its clearance exceeds the radius).
pub(crate) fn disc_touches(polygon: &[Point2], centre: Point2, radius: f64) -> bool {
    let n = polygon.len();
    let inside = {
        let mut sign = 0.0f64;
        (0..n).all(|i| {
            let (a, b) = (polygon[i], polygon[(i + 1) % n]);
            let cross = (b.x - a.x) * (centre.y - a.y) - (b.y - a.y) * (centre.x - a.x);
            if cross == 0.0 {
                return true;
            }
            if sign == 0.0 {
                sign = cross.signum();
            }
            cross.signum() == sign
        })
    };
    inside
        || (0..n).any(|i| distance_to_segment(centre, polygon[i], polygon[(i + 1) % n]) <= radius)
}

/// Whether the segments `p`–`q` and `a`–`b` meet (touching included).
pub(crate) fn segments_meet(p: Point2, q: Point2, a: Point2, b: Point2) -> bool {
    let orient = |o: Point2, s: Point2, t: Point2| {
        ((s.x - o.x) * (t.y - o.y) - (s.y - o.y) * (t.x - o.x)).signum()
    };
    let within = |o: Point2, s: Point2, t: Point2| {
        t.x >= o.x.min(s.x) && t.x <= o.x.max(s.x) && t.y >= o.y.min(s.y) && t.y <= o.y.max(s.y)
    };
    let (d1, d2) = (orient(a, b, p), orient(a, b, q));
    let (d3, d4) = (orient(p, q, a), orient(p, q, b));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return true;
    }
    (d1 == 0.0 && within(a, b, p))
        || (d2 == 0.0 && within(a, b, q))
        || (d3 == 0.0 && within(p, q, a))
        || (d4 == 0.0 && within(p, q, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x: f64, y: f64, side: f64) -> Vec<Point2> {
        vec![
            Point2::new(x, y),
            Point2::new(x + side, y),
            Point2::new(x + side, y + side),
            Point2::new(x, y + side),
        ]
    }

    #[test]
    fn polygons_overlap_only_when_they_share_interior() {
        let a = square(0.0, 0.0, 1.0);
        assert!(convex_overlap(&a, &square(0.5, 0.5, 1.0)));
        assert!(convex_overlap(&a, &square(0.25, 0.25, 0.5)), "contained");
        assert!(!convex_overlap(&a, &square(1.0, 0.0, 1.0)), "touching edge");
        assert!(!convex_overlap(&a, &square(1.5, 0.0, 1.0)));
        // A diamond whose corner reaches into the square, though no vertex of the square is
        // inside it: only the diamond's edge normals separate nothing.
        let diamond = vec![
            Point2::new(1.4, 0.5),
            Point2::new(1.9, 0.0),
            Point2::new(2.4, 0.5),
            Point2::new(1.9, 1.0),
        ];
        assert!(!convex_overlap(&a, &diamond));
        let reaching: Vec<Point2> = diamond
            .iter()
            .map(|p| Point2::new(p.x - 0.5, p.y))
            .collect();
        assert!(convex_overlap(&a, &reaching));
    }

    #[test]
    fn segments_are_thin_shapes() {
        let a = square(0.0, 0.0, 1.0);
        let wall = |x0, y0, x1, y1| [Point2::new(x0, y0), Point2::new(x1, y1)];
        assert!(convex_overlap(&a, &wall(-1.0, 0.5, 2.0, 0.5)), "crossing");
        assert!(convex_overlap(&a, &wall(0.5, 0.5, 0.6, 0.6)), "inside");
        assert!(
            !convex_overlap(&a, &wall(-1.0, 1.0, 2.0, 1.0)),
            "along an edge"
        );
        assert!(!convex_overlap(&a, &wall(-1.0, 2.0, 2.0, 1.5)));
    }

    #[test]
    fn discs_touch_when_within_their_radius() {
        let a = square(0.0, 0.0, 1.0);
        assert!(disc_touches(&a, Point2::new(0.5, 0.5), 0.1), "inside");
        assert!(disc_touches(&a, Point2::new(1.2, 0.5), 0.25));
        assert!(!disc_touches(&a, Point2::new(1.3, 0.5), 0.25));
        assert!(
            !disc_touches(&a, Point2::new(1.2, 1.2), 0.25),
            "off the corner"
        );
        let mut clockwise = a.clone();
        clockwise.reverse();
        assert!(disc_touches(&clockwise, Point2::new(0.5, 0.5), 0.1));
    }

    #[test]
    fn segments_meet_when_crossing_or_touching() {
        let p = |x, y| Point2::new(x, y);
        assert!(segments_meet(
            p(0.0, 0.0),
            p(2.0, 2.0),
            p(0.0, 2.0),
            p(2.0, 0.0)
        ));
        assert!(segments_meet(
            p(0.0, 0.0),
            p(1.0, 1.0),
            p(1.0, 1.0),
            p(2.0, 0.0)
        ));
        assert!(!segments_meet(
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(0.0, 1.0),
            p(1.0, 1.0)
        ));
        assert!(!segments_meet(
            p(0.0, 0.0),
            p(1.0, 1.0),
            p(2.0, 0.0),
            p(1.6, 0.5)
        ));
    }
}
