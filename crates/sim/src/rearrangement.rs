//! One day's rearrangement of an environment's moveable objects (docs/DECISIONS.md §13).
//!
//! Each moveable object, in file order, draws from its own random stream (so that one object's
//! redraws never shift another's draws, and conditions that differ only in the amounts share
//! every draw): first `u` for removal (taken away when `u < removal`), then per attempt three
//! uniforms for a displacement uniform in the disc of radius `displacement_m`, and a rotation
//! uniform in `±rotation_deg` about its centroid. An attempt is kept when the moved object
//! overlaps no wall, no other object where it stands now (earlier objects already moved, later
//! ones still where the file puts them, removed ones gone) and no robot disc to keep clear, and
//! the straight path of its centroid crosses no wall (furniture is not carried through walls).
//! After [`MAX_PLACEMENT_ATTEMPTS`] failures the object stays where the file puts it, which is
//! always possible: the robot's poses were drawn with it there and every other object was placed
//! clear of it, so no object is ever refused. Then each place, in file order and from its own
//! stream, gets a new box with probability `addition`, placed by the same test or left out.

use crate::change::{ChangeParams, MAX_PLACEMENT_ATTEMPTS};
use crate::convex_overlap::{convex_overlap, disc_touches, segments_meet};
use crate::environment::{Environment, Obstacle};
use crate::error::SimError;
use crate::polygon::Polygon;
use placelearn_grid::Point2;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Which random stream a draw of a rearrangement comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChangeStream {
    /// The obstacle at this index of the environment's obstacles.
    Object(usize),
    /// A new object in the place at this index of the environment's places.
    Addition(usize),
}

/// What one day's change did: the day's environment and counts of what happened.
#[derive(Debug)]
pub struct Rearrangement {
    /// The environment of the day: its kept obstacles in file order (moved or not), then the
    /// added boxes.
    pub environment: Environment,
    /// Moveable objects moved or turned.
    pub moved: usize,
    /// Moveable objects taken away.
    pub removed: usize,
    /// Moveable objects left where the file puts them because no drawn placement was free.
    pub stayed: usize,
    /// Boxes added.
    pub added: usize,
}

impl Rearrangement {
    /// True when the day's environment is the original one: nothing moved, removed or added.
    pub fn is_unchanged(&self) -> bool {
        self.moved == 0 && self.removed == 0 && self.added == 0
    }
}

/// A convex outline with its bounding box, for quick rejection.
struct Outline {
    points: Vec<Point2>,
    lo: Point2,
    hi: Point2,
}

impl Outline {
    fn new(points: Vec<Point2>) -> Self {
        let (lo, hi) = Polygon::new(points.clone()).bounds();
        Self { points, lo, hi }
    }

    fn boxes_apart(&self, lo: Point2, hi: Point2, margin: f64) -> bool {
        self.hi.x + margin < lo.x
            || hi.x + margin < self.lo.x
            || self.hi.y + margin < lo.y
            || hi.y + margin < self.lo.y
    }
}

/// `polygon` turned by `angle_rad` about its centroid and moved by `(dx, dy)`.
fn moved(polygon: &Polygon, angle_rad: f64, dx: f64, dy: f64) -> Vec<Point2> {
    let c = polygon.centroid();
    let (s, k) = angle_rad.sin_cos();
    polygon
        .vertices()
        .iter()
        .map(|p| {
            let (x, y) = (p.x - c.x, p.y - c.y);
            Point2::new(c.x + k * x - s * y + dx, c.y + s * x + k * y + dy)
        })
        .collect()
}

/// Refuses, by name, a moveable object that overlaps a wall or another object where the file
/// puts it: staying there is then no valid placement either, so no day could place it without
/// collision. (The robot's scan positions are drawn around the objects as written, so they are
/// not part of this test.)
fn written_placements_fit(
    obstacles: &[Obstacle],
    placed: &[Option<Outline>],
    scene: &Scene<'_>,
) -> Result<(), SimError> {
    let written = Scene {
        keep_clear: &[],
        ..*scene
    };
    for (j, o) in obstacles.iter().enumerate() {
        let Some(outline) = placed[j].as_ref().filter(|_| o.moveable) else {
            continue;
        };
        if !written.fits(outline, placed, Some(j)) {
            return Err(SimError::Environment {
                item: format!("obstacle {:?} (moveable)", o.name),
                problem: "overlaps a wall or another object where the file puts it, so no day can place it without collision: move it clear in the environment file, or drop `moveable = true`".into(),
            });
        }
    }
    Ok(())
}

/// The world a candidate placement must fit in.
#[derive(Clone, Copy)]
struct Scene<'a> {
    walls: &'a [(Point2, Point2)],
    keep_clear: &'a [Point2],
    robot_radius_m: f64,
}

impl Scene<'_> {
    /// Whether `candidate` touches no wall, no robot disc and no object of `others` except
    /// number `skip`.
    fn fits(&self, candidate: &Outline, others: &[Option<Outline>], skip: Option<usize>) -> bool {
        let walls_clear = self.walls.iter().all(|&(a, b)| {
            let (lo, hi) = (
                Point2::new(a.x.min(b.x), a.y.min(b.y)),
                Point2::new(a.x.max(b.x), a.y.max(b.y)),
            );
            candidate.boxes_apart(lo, hi, 0.0) || !convex_overlap(&candidate.points, &[a, b])
        });
        let robots_clear = self.keep_clear.iter().all(|&p| {
            candidate.boxes_apart(p, p, self.robot_radius_m)
                || !disc_touches(&candidate.points, p, self.robot_radius_m)
        });
        let objects_clear = others.iter().enumerate().all(|(k, o)| match o {
            Some(o) if Some(k) != skip => {
                candidate.boxes_apart(o.lo, o.hi, 0.0)
                    || !convex_overlap(&candidate.points, &o.points)
            }
            _ => true,
        });
        walls_clear && robots_clear && objects_clear
    }

    /// Whether the straight path from `from` to `to` crosses a wall.
    fn crosses_wall(&self, from: Point2, to: Point2) -> bool {
        self.walls
            .iter()
            .any(|&(a, b)| segments_meet(from, to, a, b))
    }
}

impl Environment {
    /// The environment as rearranged for one day by `change` (see the module docs), keeping
    /// the robot's disc of `robot_radius_m` clear at every position of `keep_clear`; each
    /// object's and place's draws come from `streams`. Fixed (not `moveable`) obstacles, walls,
    /// places and the occupancy map are kept as they are.
    pub fn rearranged(
        &self,
        change: &ChangeParams,
        keep_clear: &[Point2],
        robot_radius_m: f64,
        streams: &dyn Fn(ChangeStream) -> ChaCha8Rng,
    ) -> Result<Rearrangement, SimError> {
        change.validate()?;
        let scene = Scene {
            walls: self.walls(),
            keep_clear,
            robot_radius_m,
        };
        let obstacles = self.obstacles();
        let mut placed: Vec<Option<Outline>> = obstacles
            .iter()
            .map(|o| Some(Outline::new(o.polygon.vertices().to_vec())))
            .collect();
        if change.moves() {
            written_placements_fit(obstacles, &placed, &scene)?;
        }
        let mut rngs: Vec<Option<ChaCha8Rng>> = obstacles
            .iter()
            .enumerate()
            .map(|(j, o)| o.moveable.then(|| streams(ChangeStream::Object(j))))
            .collect();
        let (mut moved_count, mut removed, mut stayed) = (0, 0, 0);
        for (slot, rng) in placed.iter_mut().zip(&mut rngs) {
            if let Some(rng) = rng
                && rng.random_range(0.0..1.0) < change.removal
            {
                *slot = None;
                removed += 1;
            }
        }
        let mut outlines: Vec<Option<Vec<Point2>>> = vec![None; obstacles.len()];
        if change.moves() {
            for j in 0..obstacles.len() {
                let Some(rng) = rngs[j].as_mut().filter(|_| placed[j].is_some()) else {
                    continue;
                };
                let polygon = &obstacles[j].polygon;
                let from = polygon.centroid();
                let found = (0..MAX_PLACEMENT_ATTEMPTS).find_map(|_| {
                    let r = change.displacement_m * rng.random_range(0.0f64..1.0).sqrt();
                    let phi = rng.random_range(0.0..std::f64::consts::TAU);
                    let turn = change.rotation_deg * (2.0 * rng.random_range(0.0..1.0) - 1.0);
                    let (dx, dy) = (r * phi.cos(), r * phi.sin());
                    let candidate = Outline::new(moved(polygon, turn.to_radians(), dx, dy));
                    let to = Point2::new(from.x + dx, from.y + dy);
                    (scene.fits(&candidate, &placed, Some(j)) && !scene.crosses_wall(from, to))
                        .then_some(candidate)
                });
                match found {
                    Some(candidate) => {
                        outlines[j] = Some(candidate.points.clone());
                        placed[j] = Some(candidate);
                        moved_count += 1;
                    }
                    None => stayed += 1,
                }
            }
        }
        let mut kept: Vec<Obstacle> = obstacles
            .iter()
            .zip(&placed)
            .zip(outlines)
            .filter(|((_, slot), _)| slot.is_some())
            .map(|((o, _), outline)| Obstacle {
                name: o.name.clone(),
                polygon: outline.map_or_else(|| o.polygon.clone(), Polygon::new),
                moveable: o.moveable,
            })
            .collect();
        let added = self.add_boxes(change, &scene, &mut placed, &mut kept, streams);
        Ok(Rearrangement {
            environment: self.with_obstacles(kept),
            moved: moved_count,
            removed,
            stayed,
            added,
        })
    }

    /// Adds the day's new boxes (see the module docs) to `kept` and `placed`; returns how many.
    fn add_boxes(
        &self,
        change: &ChangeParams,
        scene: &Scene<'_>,
        placed: &mut Vec<Option<Outline>>,
        kept: &mut Vec<Obstacle>,
        streams: &dyn Fn(ChangeStream) -> ChaCha8Rng,
    ) -> usize {
        if change.addition == 0.0 {
            return 0;
        }
        let mut added = 0;
        for (p, place) in self.places().iter().enumerate() {
            let mut rng = streams(ChangeStream::Addition(p));
            if rng.random_range(0.0..1.0) >= change.addition {
                continue;
            }
            let (lo, hi) = place.region.bounds();
            let found = (0..MAX_PLACEMENT_ATTEMPTS).find_map(|_| {
                let centre =
                    Point2::new(rng.random_range(lo.x..=hi.x), rng.random_range(lo.y..=hi.y));
                let (w, d) = (rng.random_range(0.3..0.8), rng.random_range(0.3..0.8));
                let turn = rng.random_range(0.0..std::f64::consts::PI);
                let square = Polygon::rectangle(
                    Point2::new(centre.x - w / 2.0, centre.y - d / 2.0),
                    Point2::new(centre.x + w / 2.0, centre.y + d / 2.0),
                );
                let candidate = Outline::new(moved(&square, turn, 0.0, 0.0));
                (place.region.contains(centre) && scene.fits(&candidate, placed, None))
                    .then_some(candidate)
            });
            if let Some(candidate) = found {
                kept.push(Obstacle {
                    name: format!("box added in {}", place.name),
                    polygon: Polygon::new(candidate.points.clone()),
                    moveable: true,
                });
                placed.push(Some(candidate));
                added += 1;
            }
        }
        added
    }
}
