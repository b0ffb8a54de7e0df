//! Sampling robot positions: uniform in a place, with the robot's disc free of obstacles.

use crate::environment::{Environment, Place};
use crate::error::SimError;
use crate::robot::RobotSpec;
use placelearn_grid::Point2;
use rand::{Rng, RngExt};

/// Candidates tried before a place is declared to have no free position.
pub const MAX_SAMPLING_ATTEMPTS: usize = 10_000;

/// A position drawn uniformly from the place's region (rejection sampling over its bounding
/// box) such that the robot's disc touches nothing.
pub fn sample_position<R: Rng + ?Sized>(
    env: &Environment,
    robot: &RobotSpec,
    place: &Place,
    rng: &mut R,
) -> Result<Point2, SimError> {
    let (lo, hi) = place.region.bounds();
    sample_with(rng, place, |rng| {
        let p = Point2::new(rng.random_range(lo.x..=hi.x), rng.random_range(lo.y..=hi.y));
        (place.region.contains(p) && env.disc_is_free(p, robot.radius_m)).then_some(p)
    })
}

/// A second position within `radius_m` of `near` (uniform over the disc), inside the same place
/// and collision-free: the "nearby" position of the two-position strategy.
pub fn sample_nearby_position<R: Rng + ?Sized>(
    env: &Environment,
    robot: &RobotSpec,
    place: &Place,
    near: Point2,
    radius_m: f64,
    rng: &mut R,
) -> Result<Point2, SimError> {
    sample_with(rng, place, |rng| {
        let r = radius_m * rng.random_range(0.0f64..1.0).sqrt();
        let a = rng.random_range(0.0..std::f64::consts::TAU);
        let p = Point2::new(near.x + r * a.cos(), near.y + r * a.sin());
        (place.region.contains(p) && env.disc_is_free(p, robot.radius_m)).then_some(p)
    })
}

fn sample_with<R: Rng + ?Sized>(
    rng: &mut R,
    place: &Place,
    mut candidate: impl FnMut(&mut R) -> Option<Point2>,
) -> Result<Point2, SimError> {
    for _ in 0..MAX_SAMPLING_ATTEMPTS {
        if let Some(p) = candidate(rng) {
            return Ok(p);
        }
    }
    Err(SimError::NoFreePosition {
        place: place.name.clone(),
        attempts: MAX_SAMPLING_ATTEMPTS,
    })
}
