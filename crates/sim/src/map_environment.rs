//! An [`Environment`] from an [`OccupancyMap`]: the solid pixels' boundaries become wall
//! segments, so the sonar physics (ray casts with surface normals for the angle of incidence)
//! is exactly the one of hand-made environments.
//!
//! Method: the boundaries of the solid pixels (occupied, and unknown under
//! [`UnknownCells::Obstacle`]) are traced along the pixel edges into closed rings (see
//! `contour`), and each ring is simplified by Douglas–Peucker within `simplify_tolerance_px`. A
//! wall therefore lies within `simplify_tolerance_px` pixels of the raster's solid boundary
//! (and that boundary within the same distance of a wall), and its normal is that of the
//! simplified ring, not of a pixel staircase. Casting on the raster with an estimated normal was not chosen: a normal per
//! pixel from a finite-difference gradient is axis-aligned or 45° on a staircase, which would
//! decide echo or no echo (the 30° critical angle) by the raster's aliasing.
//!
//! Inside a thick solid region there is no segment; the environment keeps the map and its
//! clearance is 0 in a solid pixel, so pose sampling never puts the robot inside a wall.

use crate::contour::{simplify_ring, trace_rings};
use crate::environment::Environment;
use crate::environment_spec::{EnvironmentSpec, WallSpec};
use crate::error::{SimError, env_error, invalid};
use crate::occupancy_map::{OccupancyMap, UnknownCells};
use crate::polygon::Polygon;
use placelearn_grid::Point2;
use serde::{Deserialize, Serialize};

/// How an occupancy map becomes simulator geometry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MapGeometryOptions {
    /// Whether unknown pixels are solid (default) or empty.
    pub unknown: UnknownCells,
    /// Douglas–Peucker tolerance of the traced walls, pixels (0 to 5; 0 keeps the exact pixel
    /// outline). The default, 1 pixel, straightens the staircase of a wall at any angle (the
    /// pixel outline of a straight wall at angle α to an axis has its inner corners
    /// `max(cos α, sin α) ≤ 1` pixel from the line through its outer corners) while moving no
    /// wall by more than one pixel.
    pub simplify_tolerance_px: f64,
}

impl Default for MapGeometryOptions {
    fn default() -> Self {
        Self {
            unknown: UnknownCells::Obstacle,
            simplify_tolerance_px: 1.0,
        }
    }
}

impl MapGeometryOptions {
    /// Checks the tolerance.
    pub fn validate(&self) -> Result<(), SimError> {
        if !(self.simplify_tolerance_px.is_finite()
            && (0.0..=5.0).contains(&self.simplify_tolerance_px))
        {
            return Err(invalid(
                "simplify_tolerance_px",
                self.simplify_tolerance_px,
                "0 ≤ simplify_tolerance_px ≤ 5 (pixels)",
            ));
        }
        Ok(())
    }
}

/// The walls traced from the map's solid pixels: closed rings in world coordinates, each
/// simplified within the options' tolerance.
pub fn map_wall_rings(
    map: &OccupancyMap,
    options: &MapGeometryOptions,
) -> Result<Vec<Vec<Point2>>, SimError> {
    options.validate()?;
    let solid = map.solid_mask(options.unknown);
    let w = map.width();
    let rings = trace_rings(0..w, 0..map.height(), |c, r| solid[r * w + c]);
    Ok(rings
        .iter()
        .map(|ring| {
            simplify_ring(ring, options.simplify_tolerance_px)
                .into_iter()
                .map(|(u, v)| map.image_to_world(u, v))
                .collect()
        })
        .collect())
}

/// True when some pixel whose centre lies in `region` is not solid under `unknown`.
pub fn has_free_pixel(map: &OccupancyMap, unknown: UnknownCells, region: &Polygon) -> bool {
    let (lo, hi) = region.bounds();
    let corners = [
        Point2::new(lo.x, lo.y),
        Point2::new(hi.x, lo.y),
        Point2::new(lo.x, hi.y),
        Point2::new(hi.x, hi.y),
    ];
    let (mut u0, mut u1, mut v0, mut v1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in corners {
        let (u, v) = map.world_to_image(p);
        (u0, u1, v0, v1) = (u0.min(u), u1.max(u), v0.min(v), v1.max(v));
    }
    let clamp = |x: f64, n: usize| x.floor().clamp(0.0, n as f64) as usize;
    let (c0, c1) = (clamp(u0, map.width()), clamp(u1 + 1.0, map.width()));
    let (r0, r1) = (clamp(v0, map.height()), clamp(v1 + 1.0, map.height()));
    (r0..r1).any(|r| {
        (c0..c1)
            .any(|c| !unknown.is_solid(map.cell(c, r)) && region.contains(map.pixel_centre(c, r)))
    })
}

/// The environment of `map` with the walls, furniture and places of `extras` added (its
/// `name` and `description` are the environment's). The map's traced rings are appended after
/// `extras.walls`, so errors about the extras keep their indices. Every place must cover at
/// least one free map pixel.
pub fn map_environment(
    map: &OccupancyMap,
    options: &MapGeometryOptions,
    extras: &EnvironmentSpec,
) -> Result<Environment, SimError> {
    let rings = map_wall_rings(map, options)?;
    let mut spec = extras.clone();
    spec.walls.extend(rings.into_iter().map(|ring| WallSpec {
        points: ring.iter().map(|p| [p.x, p.y]).collect(),
        closed: true,
    }));
    let env = spec.build()?;
    for (i, place) in env.places().iter().enumerate() {
        if !has_free_pixel(map, options.unknown, &place.region) {
            return Err(env_error(
                format!("places[{i}] {:?}", place.name),
                format!(
                    "the place covers no free map pixel (every pixel centre inside it is occupied{})",
                    if options.unknown == UnknownCells::Obstacle {
                        " or unknown, and unknown counts as obstacle"
                    } else {
                        ""
                    }
                ),
            ));
        }
    }
    Ok(env.with_map(map.clone(), options.unknown))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment_spec::{PlaceSpec, RectSpec};
    use crate::occupancy_map::Occupancy;

    /// A 4 m × 3 m room at 0.1 m: one-pixel walls, unknown outside.
    fn room() -> OccupancyMap {
        let (w, h) = (44, 34);
        let cells = (0..w * h)
            .map(|i| {
                let (c, r) = (i % w, i / w);
                if !(1..w - 1).contains(&c) || !(1..h - 1).contains(&r) {
                    Occupancy::Unknown
                } else if c == 1 || c == w - 2 || r == 1 || r == h - 2 {
                    Occupancy::Occupied
                } else {
                    Occupancy::Free
                }
            })
            .collect();
        OccupancyMap::from_cells(w, h, 0.1, [0.0, 0.0, 0.0], cells).unwrap()
    }

    fn extras(places: Vec<PlaceSpec>) -> EnvironmentSpec {
        EnvironmentSpec {
            name: "room".into(),
            description: String::new(),
            walls: vec![],
            obstacles: vec![],
            places,
        }
    }

    #[test]
    fn a_rectangular_room_becomes_a_few_walls_and_solid_inside() {
        let map = room();
        let env = map_environment(&map, &MapGeometryOptions::default(), &extras(vec![])).unwrap();
        // Outer boundary of the solid frame and the room's inner boundary: a handful of segments.
        assert!(env.walls().len() <= 20, "{}", env.walls().len());
        // The inner wall face lies at x = 0.2 m (pixel 1 spans 0.1–0.2).
        let hit = env
            .cast_ray(Point2::new(2.2, 1.7), std::f64::consts::PI, 10.0)
            .unwrap();
        assert!((hit.distance_m - 2.0).abs() < 0.1, "{hit:?}");
        assert!(hit.grazing_rad > 1.5, "head-on: {hit:?}");
        // Clearance is 0 in the unknown band and in the wall, positive inside the room.
        assert_eq!(env.clearance(Point2::new(0.05, 1.7)), 0.0);
        assert_eq!(env.clearance(Point2::new(0.15, 1.7)), 0.0);
        assert!(env.disc_is_free(Point2::new(2.2, 1.7), 0.229));
        assert!(!env.disc_is_free(Point2::new(0.3, 1.7), 0.229));
    }

    #[test]
    fn a_place_with_no_free_pixel_is_refused_by_name() {
        let map = room();
        let solid = PlaceSpec {
            name: "in-the-wall".into(),
            polygon: None,
            rect: Some(RectSpec {
                min: [0.0, 0.0],
                max: [0.18, 3.4],
            }),
        };
        let e = map_environment(&map, &MapGeometryOptions::default(), &extras(vec![solid]))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("in-the-wall") && e.contains("no free map pixel"),
            "{e}"
        );
    }

    #[test]
    fn a_bad_tolerance_is_refused() {
        let opts = MapGeometryOptions {
            simplify_tolerance_px: -1.0,
            ..Default::default()
        };
        let e = map_wall_rings(&room(), &opts).unwrap_err().to_string();
        assert!(e.contains("simplify_tolerance_px"), "{e}");
    }
}
