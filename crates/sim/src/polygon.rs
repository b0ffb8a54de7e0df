//! Simple planar polygons: containment, area, convexity, bounds, uniform sampling support.

use placelearn_grid::Point2;

/// A simple polygon given by its vertices in order (either orientation).
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    vertices: Vec<Point2>,
}

impl Polygon {
    /// A polygon from its vertices; callers validate with [`Polygon::problem`].
    pub fn new(vertices: Vec<Point2>) -> Self {
        Self { vertices }
    }

    /// An axis-aligned rectangle from two opposite corners.
    pub fn rectangle(min: Point2, max: Point2) -> Self {
        Self::new(vec![
            Point2::new(min.x, min.y),
            Point2::new(max.x, min.y),
            Point2::new(max.x, max.y),
            Point2::new(min.x, max.y),
        ])
    }

    /// A regular polygon with `sides` vertices on a circle of `radius` around `centre`, the
    /// first vertex at angle `rotation_rad`.
    pub fn regular(centre: Point2, radius: f64, sides: usize, rotation_rad: f64) -> Self {
        let step = std::f64::consts::TAU / sides as f64;
        Self::new(
            (0..sides)
                .map(|i| {
                    let a = rotation_rad + i as f64 * step;
                    Point2::new(centre.x + radius * a.cos(), centre.y + radius * a.sin())
                })
                .collect(),
        )
    }

    /// The vertices in order.
    pub fn vertices(&self) -> &[Point2] {
        &self.vertices
    }

    /// Signed area (positive when counter-clockwise), square metres.
    pub fn signed_area(&self) -> f64 {
        let n = self.vertices.len();
        (0..n)
            .map(|i| {
                let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
                a.x * b.y - b.x * a.y
            })
            .sum::<f64>()
            / 2.0
    }

    /// Why the polygon cannot be used (fewer than 3 vertices, non-finite, zero area), if so.
    pub fn problem(&self) -> Option<String> {
        if self.vertices.len() < 3 {
            return Some(format!(
                "a polygon needs at least 3 points, got {}",
                self.vertices.len()
            ));
        }
        if self
            .vertices
            .iter()
            .any(|p| !(p.x.is_finite() && p.y.is_finite()))
        {
            return Some("a polygon point is not a finite number".into());
        }
        if self.signed_area().abs() < 1e-9 {
            return Some("the polygon has zero area".into());
        }
        None
    }

    /// True when the polygon is convex (no reflex vertex).
    pub fn is_convex(&self) -> bool {
        let n = self.vertices.len();
        let mut sign = 0.0f64;
        for i in 0..n {
            let (a, b, c) = (
                self.vertices[i],
                self.vertices[(i + 1) % n],
                self.vertices[(i + 2) % n],
            );
            let cross = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
            if cross.abs() < 1e-12 {
                continue;
            }
            if sign == 0.0 {
                sign = cross.signum();
            } else if cross.signum() != sign {
                return false;
            }
        }
        true
    }

    /// Even–odd containment test.
    pub fn contains(&self, p: Point2) -> bool {
        let n = self.vertices.len();
        let mut inside = false;
        let mut j = n - 1;
        for i in 0..n {
            let (a, b) = (self.vertices[i], self.vertices[j]);
            if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
                inside = !inside;
            }
            j = i;
        }
        inside
    }

    /// Axis-aligned bounds: (min, max).
    pub fn bounds(&self) -> (Point2, Point2) {
        let mut lo = Point2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for p in &self.vertices {
            lo = Point2::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Point2::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        (lo, hi)
    }

    /// The area centroid (for a polygon of zero area, the mean of the vertices).
    pub fn centroid(&self) -> Point2 {
        let n = self.vertices.len();
        let a = self.signed_area();
        if a.abs() < 1e-12 {
            let (sx, sy) = self
                .vertices
                .iter()
                .fold((0.0, 0.0), |(x, y), p| (x + p.x, y + p.y));
            return Point2::new(sx / n as f64, sy / n as f64);
        }
        let (mut cx, mut cy) = (0.0, 0.0);
        for i in 0..n {
            let (p, q) = (self.vertices[i], self.vertices[(i + 1) % n]);
            let cross = p.x * q.y - q.x * p.y;
            cx += (p.x + q.x) * cross;
            cy += (p.y + q.y) * cross;
        }
        Point2::new(cx / (6.0 * a), cy / (6.0 * a))
    }

    /// The polygon scaled by `factor` about its centroid (1 leaves it unchanged).
    pub fn scaled_about_centroid(&self, factor: f64) -> Self {
        let c = self.centroid();
        Self::new(
            self.vertices
                .iter()
                .map(|p| Point2::new(c.x + factor * (p.x - c.x), c.y + factor * (p.y - c.y)))
                .collect(),
        )
    }

    /// A point inside the polygon near its middle: the centroid when the polygon contains it,
    /// else the midpoint of the longest inside stretch of the horizontal line through the
    /// centroid (an L-shaped or ring-shaped room's centroid can lie outside it). `None` when
    /// that line misses the polygon.
    pub fn interior_centre(&self) -> Option<Point2> {
        let c = self.centroid();
        if self.contains(c) {
            return Some(c);
        }
        let n = self.vertices.len();
        let mut xs: Vec<f64> = (0..n)
            .filter_map(|i| {
                let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
                ((a.y > c.y) != (b.y > c.y)).then(|| a.x + (c.y - a.y) * (b.x - a.x) / (b.y - a.y))
            })
            .collect();
        xs.sort_by(f64::total_cmp);
        xs.chunks_exact(2)
            .max_by(|p, q| (p[1] - p[0]).total_cmp(&(q[1] - q[0])))
            .map(|p| Point2::new(0.5 * (p[0] + p[1]), c.y))
    }

    /// The part of this polygon inside the convex polygon `clip` (Sutherland–Hodgman). Exact
    /// for a convex `self`; for a concave one the result may hold zero-width bridges along
    /// `clip`'s boundary, which change neither its area nor which points it contains away from
    /// that boundary. An empty polygon when they do not overlap.
    pub fn clipped_to_convex(&self, clip: &Polygon) -> Polygon {
        let clip = clip.counter_clockwise();
        let mut out = self.vertices.clone();
        for i in 0..clip.len() {
            let (a, b) = (clip[i], clip[(i + 1) % clip.len()]);
            // > 0: left of a→b, inside a counter-clockwise clip polygon.
            let side = |p: Point2| (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
            let input = std::mem::take(&mut out);
            for j in 0..input.len() {
                let (p, q) = (input[j], input[(j + 1) % input.len()]);
                let (sp, sq) = (side(p), side(q));
                if sp >= 0.0 {
                    out.push(p);
                }
                if (sp >= 0.0) != (sq >= 0.0) {
                    let t = sp / (sp - sq);
                    out.push(Point2::new(p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)));
                }
            }
        }
        Polygon::new(out)
    }

    /// Vertices in counter-clockwise order.
    pub fn counter_clockwise(&self) -> Vec<Point2> {
        let mut v = self.vertices.clone();
        if self.signed_area() < 0.0 {
            v.reverse();
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaling_about_the_centroid_keeps_the_centroid_and_scales_the_area() {
        let r = Polygon::rectangle(Point2::new(1.0, 2.0), Point2::new(5.0, 4.0));
        assert_eq!(r.centroid(), Point2::new(3.0, 3.0));
        let half = r.scaled_about_centroid(0.5);
        assert!((half.signed_area() - r.signed_area() / 4.0).abs() < 1e-12);
        assert_eq!(half.centroid(), Point2::new(3.0, 3.0));
        assert!(half.contains(Point2::new(3.9, 3.4)) && !half.contains(Point2::new(4.1, 3.0)));
        assert_eq!(r.scaled_about_centroid(1.0), r);
    }

    #[test]
    fn clipping_to_a_convex_polygon_keeps_the_overlap() {
        let r = Polygon::rectangle(Point2::new(0.0, 0.0), Point2::new(4.0, 2.0));
        let c = Polygon::rectangle(Point2::new(3.0, -1.0), Point2::new(6.0, 1.0));
        let both = r.clipped_to_convex(&c);
        assert!((both.signed_area().abs() - 1.0).abs() < 1e-12);
        assert!(both.contains(Point2::new(3.5, 0.5)) && !both.contains(Point2::new(2.5, 0.5)));
        // A disc well inside keeps the disc; one far away leaves nothing.
        let disc = Polygon::regular(Point2::new(2.0, 1.0), 0.5, 32, 0.0);
        let inside = r.clipped_to_convex(&disc);
        assert!((inside.signed_area().abs() - disc.signed_area().abs()).abs() < 1e-9);
        let far = Polygon::regular(Point2::new(20.0, 1.0), 0.5, 32, 0.0);
        assert!(r.clipped_to_convex(&far).vertices().is_empty());
        // A concave L: clipping keeps the area of the overlap.
        let l = Polygon::new(vec![
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(2.0, 1.0),
            Point2::new(1.0, 1.0),
            Point2::new(1.0, 2.0),
            Point2::new(0.0, 2.0),
        ]);
        let square = Polygon::rectangle(Point2::new(0.5, 0.5), Point2::new(1.5, 1.5));
        assert!((l.clipped_to_convex(&square).signed_area().abs() - 0.75).abs() < 1e-12);
    }

    #[test]
    fn the_interior_centre_lies_inside() {
        let r = Polygon::rectangle(Point2::new(0.0, 0.0), Point2::new(4.0, 2.0));
        assert_eq!(r.interior_centre(), Some(Point2::new(2.0, 1.0)));
        // A U whose centroid falls in its notch.
        let u = Polygon::new(vec![
            Point2::new(0.0, 0.0),
            Point2::new(3.0, 0.0),
            Point2::new(3.0, 3.0),
            Point2::new(2.0, 3.0),
            Point2::new(2.0, 0.5),
            Point2::new(1.0, 0.5),
            Point2::new(1.0, 3.0),
            Point2::new(0.0, 3.0),
        ]);
        assert!(!u.contains(u.centroid()));
        let c = u.interior_centre().expect("a centre");
        assert!(u.contains(c), "{c:?}");
    }

    #[test]
    fn square_contains_centre_not_outside() {
        let sq = Polygon::rectangle(Point2::new(0.0, 0.0), Point2::new(2.0, 2.0));
        assert!(sq.contains(Point2::new(1.0, 1.0)));
        assert!(!sq.contains(Point2::new(3.0, 1.0)));
        assert!((sq.signed_area() - 4.0).abs() < 1e-12);
        assert!(sq.is_convex());
    }

    #[test]
    fn octagon_is_convex_and_l_shape_is_not() {
        assert!(Polygon::regular(Point2::new(0.0, 0.0), 1.0, 8, 0.3).is_convex());
        let l = Polygon::new(
            [
                (0.0, 0.0),
                (2.0, 0.0),
                (2.0, 1.0),
                (1.0, 1.0),
                (1.0, 2.0),
                (0.0, 2.0),
            ]
            .map(|(x, y)| Point2::new(x, y))
            .to_vec(),
        );
        assert!(!l.is_convex());
        assert!(l.contains(Point2::new(0.5, 1.5)));
        assert!(!l.contains(Point2::new(1.5, 1.5)));
    }

    #[test]
    fn degenerate_polygons_have_problems() {
        let two = Polygon::new(vec![Point2::new(0.0, 0.0), Point2::new(1.0, 0.0)]);
        assert!(two.problem().unwrap().contains("at least 3"));
        let flat = Polygon::new(vec![
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(2.0, 0.0),
        ]);
        assert!(flat.problem().unwrap().contains("zero area"));
    }
}
