//! The serialisable description of an environment (what `configs/*.toml` holds) and its
//! validation into an [`Environment`].

use crate::environment::{Environment, Obstacle, Place};
use crate::error::{SimError, env_error};
use crate::polygon::Polygon;
use placelearn_grid::Point2;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

/// A point as written in files: `[x, y]` in metres.
pub type PointSpec = [f64; 2];

/// An environment as written in a file: walls, obstacles, places.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// Name of the environment.
    pub name: String,
    /// Free-text description.
    #[serde(default)]
    pub description: String,
    /// Wall polylines; a door is a gap between two polylines.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// Furniture and other solid obstacles, each a convex shape.
    #[serde(default)]
    pub obstacles: Vec<ShapeSpec>,
    /// Named place regions.
    #[serde(default)]
    pub places: Vec<PlaceSpec>,
}

/// A wall polyline: consecutive points are joined by wall segments.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Points of the polyline, metres (at least 2).
    pub points: Vec<PointSpec>,
    /// Join the last point back to the first.
    #[serde(default)]
    pub closed: bool,
}

/// A convex solid shape; exactly one of `polygon`, `rect` or `regular` must be given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ShapeSpec {
    /// Optional label ("desk", "octagonal table").
    #[serde(default)]
    pub name: String,
    /// Vertices of a convex polygon.
    pub polygon: Option<Vec<PointSpec>>,
    /// An axis-aligned rectangle.
    pub rect: Option<RectSpec>,
    /// A regular polygon (the paper's octagonal table is `sides = 8`).
    pub regular: Option<RegularSpec>,
    /// Furniture that may be moved, turned or taken away between days when a study asks for
    /// change in the world (docs/DECISIONS.md §13); `false` (the default, left out when
    /// written) keeps the object where the file puts it on every day.
    #[serde(default, skip_serializing_if = "is_false")]
    pub moveable: bool,
}

/// Whether a flag is off (serde's test for leaving it out of a written file).
fn is_false(flag: &bool) -> bool {
    !*flag
}

/// An axis-aligned rectangle by two opposite corners.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RectSpec {
    /// One corner, metres.
    pub min: PointSpec,
    /// The opposite corner, metres.
    pub max: PointSpec,
}

/// A regular polygon.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegularSpec {
    /// Centre, metres.
    pub centre: PointSpec,
    /// Circumradius, metres.
    pub radius: f64,
    /// Number of sides (3 to 64).
    pub sides: usize,
    /// Rotation of the first vertex from +x, degrees.
    #[serde(default)]
    pub rotation_deg: f64,
}

/// A named place region: a polygon or a rectangle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaceSpec {
    /// Unique place name, e.g. `lower-left-room`.
    pub name: String,
    /// Region vertices (need not be convex).
    pub polygon: Option<Vec<PointSpec>>,
    /// Region as an axis-aligned rectangle.
    pub rect: Option<RectSpec>,
}

fn point(p: PointSpec) -> Point2 {
    Point2::new(p[0], p[1])
}

fn region(
    item: &str,
    polygon: &Option<Vec<PointSpec>>,
    rect: &Option<RectSpec>,
) -> Result<Polygon, SimError> {
    match (polygon, rect) {
        (Some(points), None) => Ok(Polygon::new(points.iter().copied().map(point).collect())),
        (None, Some(r)) => Ok(Polygon::rectangle(point(r.min), point(r.max))),
        _ => Err(env_error(item, "give exactly one of `polygon` or `rect`")),
    }
}

impl ShapeSpec {
    fn to_polygon(&self, item: &str) -> Result<Polygon, SimError> {
        let given = [
            self.polygon.is_some(),
            self.rect.is_some(),
            self.regular.is_some(),
        ];
        if given.iter().filter(|&&g| g).count() != 1 {
            return Err(env_error(
                item,
                "give exactly one of `polygon`, `rect` or `regular`",
            ));
        }
        if let Some(r) = self.regular {
            if !(3..=64).contains(&r.sides) {
                return Err(env_error(
                    item,
                    format!("regular.sides = {}: allowed 3 to 64", r.sides),
                ));
            }
            if !(r.radius.is_finite() && r.radius > 0.0) {
                return Err(env_error(
                    item,
                    format!("regular.radius = {}: must be > 0", r.radius),
                ));
            }
            return Ok(Polygon::regular(
                point(r.centre),
                r.radius,
                r.sides,
                r.rotation_deg.to_radians(),
            ));
        }
        region(item, &self.polygon, &self.rect)
    }
}

impl EnvironmentSpec {
    /// Checks the description and builds the environment. Errors name the entry at fault:
    /// polygons with fewer than 3 points, non-convex obstacles, walls with fewer than 2 points,
    /// duplicate or empty place names, places reaching outside the walls' extent.
    pub fn build(&self) -> Result<Environment, SimError> {
        let mut walls = Vec::new();
        for (i, w) in self.walls.iter().enumerate() {
            let item = format!("walls[{i}]");
            if w.points.len() < 2 {
                return Err(env_error(
                    item,
                    format!("a wall needs at least 2 points, got {}", w.points.len()),
                ));
            }
            if w.points.iter().flatten().any(|v| !v.is_finite()) {
                return Err(env_error(item, "a wall point is not a finite number"));
            }
            let pts: Vec<Point2> = w.points.iter().copied().map(point).collect();
            for pair in pts.windows(2) {
                walls.push((pair[0], pair[1]));
            }
            if w.closed && pts.len() > 2 {
                walls.push((pts[pts.len() - 1], pts[0]));
            }
        }
        if walls.iter().any(|(a, b)| a.distance(*b) < 1e-9) {
            return Err(env_error(
                "walls",
                "a wall segment has zero length (repeated point)",
            ));
        }
        let mut obstacles = Vec::new();
        for (i, o) in self.obstacles.iter().enumerate() {
            let item = format!("obstacles[{i}] {:?}", o.name);
            let poly = o.to_polygon(&item)?;
            if let Some(p) = poly.problem() {
                return Err(env_error(item, p));
            }
            if !poly.is_convex() {
                return Err(env_error(
                    item,
                    "obstacles must be convex (split a concave one into convex parts)",
                ));
            }
            obstacles.push(Obstacle {
                name: o.name.clone(),
                polygon: poly,
                moveable: o.moveable,
            });
        }
        if walls.is_empty() && obstacles.is_empty() {
            return Err(env_error(
                "walls",
                "the environment has no walls and no obstacles",
            ));
        }
        let (lo, hi) = extent(&walls, &obstacles);
        let mut names = BTreeSet::new();
        let mut places = Vec::new();
        for (i, p) in self.places.iter().enumerate() {
            let item = format!("places[{i}] {:?}", p.name);
            if p.name.trim().is_empty() {
                return Err(env_error(item, "a place needs a non-empty name"));
            }
            if !names.insert(p.name.clone()) {
                return Err(env_error(
                    item,
                    format!("duplicate place name {:?}", p.name),
                ));
            }
            let poly = region(&item, &p.polygon, &p.rect)?;
            if let Some(problem) = poly.problem() {
                return Err(env_error(item, problem));
            }
            let (plo, phi) = poly.bounds();
            if plo.x < lo.x || plo.y < lo.y || phi.x > hi.x || phi.y > hi.y {
                return Err(env_error(
                    item,
                    format!(
                        "the place region reaches outside the walls (walls span x {:.2}..{:.2}, y {:.2}..{:.2})",
                        lo.x, hi.x, lo.y, hi.y
                    ),
                ));
            }
            places.push(Place {
                name: p.name.clone(),
                region: poly,
            });
        }
        Ok(Environment::new(
            self.name.clone(),
            walls,
            obstacles,
            places,
        ))
    }
}

fn extent(walls: &[(Point2, Point2)], obstacles: &[Obstacle]) -> (Point2, Point2) {
    let mut lo = Point2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    let pts = walls
        .iter()
        .flat_map(|(a, b)| [*a, *b])
        .chain(obstacles.iter().flat_map(|o| o.polygon.vertices().to_vec()));
    for p in pts {
        lo = Point2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    (lo, hi)
}
