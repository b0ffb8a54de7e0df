//! A built environment: parry2d geometry for ray casting and collision, and named places.

use crate::error::SimError;
use crate::occupancy_map::{OccupancyMap, UnknownCells};
use crate::polygon::Polygon;
use parry2d::math::{Pose as ParryPose, Vector};
use parry2d::query::{PointQuery, Ray, RayCast};
use parry2d::shape::{Compound, ConvexPolygon, Segment, SharedShape};
use placelearn_grid::Point2;

/// A solid convex obstacle (furniture, a table).
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Label from the environment file.
    pub name: String,
    /// Its outline.
    pub polygon: Polygon,
    /// Whether the object may move between days (`moveable` in the environment file).
    pub moveable: bool,
}

/// A named place: a region of positions the robot may stand in.
#[derive(Debug, Clone, PartialEq)]
pub struct Place {
    /// Unique name, e.g. `lower-left-room`.
    pub name: String,
    /// The region.
    pub region: Polygon,
}

/// Where a ray first meets a surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    /// Distance from the ray's origin, metres.
    pub distance_m: f64,
    /// Grazing angle between the ray and the surface, radians: 90° is a head-on hit, 0° a ray
    /// sliding along the surface.
    pub grazing_rad: f64,
}

/// Walls, obstacles and places, with the geometry in one parry2d `Compound` of segments and
/// convex polygons; an environment built from an occupancy map also keeps the map, whose solid
/// pixels are the inside of its walls.
pub struct Environment {
    name: String,
    walls: Vec<(Point2, Point2)>,
    obstacles: Vec<Obstacle>,
    places: Vec<Place>,
    compound: Compound,
    map: Option<(OccupancyMap, UnknownCells)>,
}

impl std::fmt::Debug for Environment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Environment")
            .field("name", &self.name)
            .field("walls", &self.walls.len())
            .field("obstacles", &self.obstacles.len())
            .field("places", &self.places)
            .field(
                "map",
                &self.map.as_ref().map(|(m, _)| (m.width(), m.height())),
            )
            .finish()
    }
}

fn v(p: Point2) -> Vector {
    Vector::new(p.x as f32, p.y as f32)
}

impl Environment {
    /// Builds the parry2d geometry; inputs are assumed validated (see `EnvironmentSpec::build`).
    pub(crate) fn new(
        name: String,
        walls: Vec<(Point2, Point2)>,
        obstacles: Vec<Obstacle>,
        places: Vec<Place>,
    ) -> Self {
        let mut shapes: Vec<(ParryPose, SharedShape)> = Vec::new();
        for (a, b) in &walls {
            shapes.push((
                ParryPose::IDENTITY,
                SharedShape::new(Segment::new(v(*a), v(*b))),
            ));
        }
        for o in &obstacles {
            let pts: Vec<Vector> = o.polygon.counter_clockwise().into_iter().map(v).collect();
            let poly = ConvexPolygon::from_convex_polyline(pts)
                .expect("validated convex polygon with non-zero area");
            shapes.push((ParryPose::IDENTITY, SharedShape::new(poly)));
        }
        Self {
            name,
            walls,
            obstacles,
            places,
            compound: Compound::new(shapes),
            map: None,
        }
    }

    /// Attaches the occupancy map the walls were traced from: its solid pixels (under
    /// `unknown`) count as inside an obstacle for [`Environment::clearance`].
    pub(crate) fn with_map(mut self, map: OccupancyMap, unknown: UnknownCells) -> Self {
        self.map = Some((map, unknown));
        self
    }

    /// The occupancy map this environment was built from, with its unknown-pixel policy.
    pub fn occupancy_map(&self) -> Option<(&OccupancyMap, UnknownCells)> {
        self.map.as_ref().map(|(m, u)| (m, *u))
    }

    /// The environment's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Wall segments.
    pub fn walls(&self) -> &[(Point2, Point2)] {
        &self.walls
    }

    /// Obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Places, in file order.
    pub fn places(&self) -> &[Place] {
        &self.places
    }

    /// The same environment with every place region scaled by `factor` about its centroid
    /// (walls, obstacles and map unchanged): smaller places for studies of place extent.
    pub fn with_places_scaled(&self, factor: f64) -> Environment {
        self.with_places(
            self.places
                .iter()
                .map(|p| Place {
                    name: p.name.clone(),
                    region: p.region.scaled_about_centroid(factor),
                })
                .collect(),
        )
    }

    /// The same environment with every place region cut to the part within `radius_m` of its
    /// [`Polygon::interior_centre`] (a 32-gon): places of one fixed extent whatever the room's
    /// size. Fails, naming the place, when a region has no such centre.
    pub fn with_places_within(&self, radius_m: f64) -> Result<Environment, SimError> {
        let places = self
            .places
            .iter()
            .map(|p| {
                let centre = p
                    .region
                    .interior_centre()
                    .ok_or_else(|| SimError::Environment {
                        item: format!("place {:?}", p.name),
                        problem: "its region has no interior point to centre a disc on".into(),
                    })?;
                Ok(Place {
                    name: p.name.clone(),
                    region: p
                        .region
                        .clipped_to_convex(&Polygon::regular(centre, radius_m, 32, 0.0)),
                })
            })
            .collect::<Result<Vec<_>, SimError>>()?;
        Ok(self.with_places(places))
    }

    /// The same walls, obstacles, geometry and map with other places.
    fn with_places(&self, places: Vec<Place>) -> Environment {
        Environment {
            name: self.name.clone(),
            walls: self.walls.clone(),
            obstacles: self.obstacles.clone(),
            places,
            compound: self.compound.clone(),
            map: self.map.clone(),
        }
    }

    /// The same walls, places and map with other obstacles (a day's rearrangement of the
    /// furniture): the geometry is built again from them.
    pub(crate) fn with_obstacles(&self, obstacles: Vec<Obstacle>) -> Environment {
        let env = Environment::new(
            self.name.clone(),
            self.walls.clone(),
            obstacles,
            self.places.clone(),
        );
        match &self.map {
            Some((map, unknown)) => env.with_map(map.clone(), *unknown),
            None => env,
        }
    }

    /// The place called `name`, or an error listing the known names.
    pub fn place(&self, name: &str) -> Result<&Place, SimError> {
        Ok(&self.places[self.place_index(name)?])
    }

    /// The position of the place called `name` in the environment's list of places, or an
    /// error listing the known names.
    pub fn place_index(&self, name: &str) -> Result<usize, SimError> {
        self.places
            .iter()
            .position(|p| p.name == name)
            .ok_or_else(|| SimError::UnknownPlace {
                name: name.to_string(),
                known: self
                    .places
                    .iter()
                    .map(|p| p.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// Axis-aligned bounds of all geometry: (min, max).
    pub fn bounds(&self) -> (Point2, Point2) {
        let mut lo = Point2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        let pts = self.walls.iter().flat_map(|(a, b)| [*a, *b]).chain(
            self.obstacles
                .iter()
                .flat_map(|o| o.polygon.vertices().to_vec()),
        );
        for p in pts {
            lo = Point2::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Point2::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        (lo, hi)
    }

    /// First surface hit by a ray from `origin` along `bearing_rad`, within `max_distance_m`.
    pub fn cast_ray(
        &self,
        origin: Point2,
        bearing_rad: f64,
        max_distance_m: f64,
    ) -> Option<RayHit> {
        let dir = Vector::new(bearing_rad.cos() as f32, bearing_rad.sin() as f32);
        let ray = Ray::new(v(origin), dir);
        let hit = self.compound.cast_ray_and_get_normal(
            &ParryPose::IDENTITY,
            &ray,
            max_distance_m as f32,
            true,
        )?;
        let n = hit.normal;
        let norm = n.length();
        let cos_to_normal = if norm > 0.0 {
            (dir.dot(n) / norm).abs().min(1.0)
        } else {
            1.0
        };
        Some(RayHit {
            distance_m: hit.time_of_impact as f64,
            grazing_rad: (cos_to_normal as f64).asin(),
        })
    }

    /// Distance from `p` to the nearest surface (0 inside an obstacle, or in a solid pixel of
    /// the occupancy map), metres.
    pub fn clearance(&self, p: Point2) -> f64 {
        if let Some((map, unknown)) = &self.map
            && let Some((col, row)) = map.pixel_at(p)
            && unknown.is_solid(map.cell(col, row))
        {
            return 0.0;
        }
        self.compound
            .distance_to_point(&ParryPose::IDENTITY, v(p), true) as f64
    }

    /// True when a disc of `radius_m` centred at `p` touches no wall or obstacle.
    pub fn disc_is_free(&self, p: Point2, radius_m: f64) -> bool {
        self.clearance(p) > radius_m
    }
}
