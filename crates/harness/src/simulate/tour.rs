//! A tour: the robot led along a collision-free route through the environment, stopping at
//! sampled poses in a sequence of places; at each stop it makes one grid (by the condition's
//! sensing strategy, through [`ScanPlan`]). Between stops it records odometry: the true
//! displacement with a drift whose size grows with the path length driven.
//!
//! - **Route**: the first place is drawn uniformly; each next place is drawn uniformly from the
//!   two places (other than the current one) that were visited least often so far, nearer
//!   centroids first among equal counts: a random walk that prefers the nearest unvisited
//!   places and revisits once every place has been seen.
//! - **Stop**: a uniform collision-free position in the place (`sample_position`) and a uniform
//!   turret heading; further positions of a multi-position strategy nearby. A position with no
//!   collision-free path from the previous stop (a pocket of the place the robot cannot drive
//!   into) is drawn again, up to [`MAX_STOP_DRAWS`] times; so is a first stop outside the main
//!   part of the free space (the part holding most free cells of the toured places,
//!   [`Reach`]), since no path would leave its pocket. The draws of a tour whose every position
//!   is reachable from the main part are unchanged by this rule.
//! - **Path length**: the shortest collision-free path on a raster of `tour.raster_cell_m`
//!   (default 0.1 m) of free space inflated by the robot radius ([`FreeSpace`]).
//! - **Odometry** of the leg into stop `i`: the true displacement `d` turned by a heading error
//!   `e ~ N(0, drift_heading_deg²)`, plus `N(0, (drift_translation · L)²)` on each axis, `L` the
//!   leg's path length. The standard normal deviates are drawn whatever the drift, so tours
//!   that differ only in drift share them (and zero drift is the true displacement exactly).
//!
//! - **Change** (`[settings.change]`, docs/DECISIONS.md §15): tour `k` is taken on day
//!   `change.day_of(k)`: its route, stops and paths are drawn in the environment as written, as
//!   without change, and its readings are taken in that day's world (the environment rearranged
//!   with the robot's disc clear at the tour's stops, as a dataset's day). Without change, the
//!   environment itself.
//!
//! The true place and pose of every stop are kept for evaluation only.

use crate::error::{HarnessError, Result};
use crate::seeds::{STREAM_TOUR, STREAM_TOUR_NOISE, STREAM_TOUR_ODOMETRY, rng_for};
use crate::settings::checked::SimulationSettings;
use crate::settings::tour::TourSettings;
use crate::simulate::day_worlds::day_world;
use crate::simulate::scan_plan::ScanPlan;
use placelearn_grid::{EvidenceGrid, Point2, SonarReading};
use placelearn_sim::{Environment, FreeSpace, Reach, RobotSpec, sample_position, standard_normal};
use rand::RngExt;
use rayon::prelude::*;
use std::sync::Arc;

/// How many positions a stop draws in its place before a tour gives up for want of a
/// collision-free path from the previous stop (a place split by furniture, or a room whose
/// doors are narrower than the robot).
pub const MAX_STOP_DRAWS: usize = 100;

/// One stop of a tour.
#[derive(Debug, Clone)]
pub struct TourStop {
    /// The true place: its position in the environment's list of places (evaluation only).
    pub place: usize,
    /// Where the grid was scanned from.
    pub plan: ScanPlan,
    /// Length of the collision-free path from the previous stop's position, metres (0 for the
    /// first stop).
    pub path_m: f64,
    /// The stop's grid, centred on its first position.
    pub grid: EvidenceGrid,
}

impl TourStop {
    /// The true position of the stop (the grid's centre).
    pub fn position(&self) -> Point2 {
        self.plan.positions[0]
    }
}

/// The stops of a tour, in order.
#[derive(Debug, Clone)]
pub struct Tour {
    /// The stops.
    pub stops: Vec<TourStop>,
    /// Per stop, the standard normal deviates of its odometry error: heading, x, y (the first
    /// stop's are unused).
    deviates: Vec<[f64; 3]>,
    /// The seed and tour index it was simulated under (the readings' noise streams).
    seed: u64,
    tour_index: u64,
    /// The world the readings were taken in when it is not the environment as written (the
    /// tour's day under change).
    world: Option<Arc<Environment>>,
}

/// The noise generator of stop `i` of tour `tour_index` under `seed`.
fn stop_noise(seed: u64, tour_index: u64, i: usize) -> rand_chacha::ChaCha8Rng {
    rng_for(seed, &[STREAM_TOUR_NOISE, tour_index, i as u64])
}

impl Tour {
    /// The odometry of each stop: the measured displacement `(dx, dy)` from the previous stop,
    /// metres, under the drift of `tour` (`(0, 0)` for the first stop).
    pub fn odometry(&self, tour: &TourSettings) -> Vec<(f64, f64)> {
        let sigma_heading = tour.drift_heading_deg.to_radians();
        self.stops
            .iter()
            .enumerate()
            .map(|(i, stop)| {
                if i == 0 {
                    return (0.0, 0.0);
                }
                let (a, b) = (self.stops[i - 1].position(), stop.position());
                let (dx, dy) = (b.x - a.x, b.y - a.y);
                let [zh, zx, zy] = self.deviates[i];
                let e = sigma_heading * zh;
                let (s, c) = e.sin_cos();
                let sigma = tour.drift_translation * stop.path_m;
                (c * dx - s * dy + sigma * zx, s * dx + c * dy + sigma * zy)
            })
            .collect()
    }

    /// The true places of the stops, in order.
    pub fn true_places(&self) -> Vec<usize> {
        self.stops.iter().map(|s| s.place).collect()
    }

    /// The readings of each stop, in scan order: drawn again from the stops' noise streams, so
    /// they are the readings its grids were built from, bit for bit (`env` and `settings` must
    /// be those the tour was simulated with; under change the readings are taken in the tour's
    /// day's world, which the tour keeps).
    pub fn readings(
        &self,
        env: &Environment,
        settings: &SimulationSettings,
    ) -> Vec<Vec<SonarReading>> {
        let env = self.world.as_deref().unwrap_or(env);
        self.stops
            .par_iter()
            .enumerate()
            .map(|(i, stop)| {
                let mut noise = stop_noise(self.seed, self.tour_index, i);
                stop.plan.readings(env, settings, &mut noise)
            })
            .collect()
    }
}

/// The order of places a tour visits: `stops` place indices drawn from `places` (see the
/// module's route rule).
fn route(
    env: &Environment,
    places: &[usize],
    stops: usize,
    rng: &mut impl rand::Rng,
) -> Vec<usize> {
    let centroid = |p: usize| env.places()[p].region.centroid();
    let mut visits = vec![0usize; places.len()];
    let mut current = rng.random_range(0..places.len());
    let mut order = Vec::with_capacity(stops);
    for step in 0..stops {
        if step > 0 && places.len() > 1 {
            let here = centroid(places[current]);
            let mut others: Vec<usize> = (0..places.len()).filter(|&k| k != current).collect();
            others.sort_by(|&a, &b| {
                visits[a].cmp(&visits[b]).then(
                    here.distance(centroid(places[a]))
                        .total_cmp(&here.distance(centroid(places[b]))),
                )
            });
            current = others[rng.random_range(0..others.len().min(2))];
        }
        visits[current] += 1;
        order.push(current);
    }
    order.into_iter().map(|k| places[k]).collect()
}

/// The free space on which tours plan their paths: `env` inflated by the robot's radius, on a
/// raster of `tour.raster_cell_m`. `placelearn places` checks its rooms on the same raster, so
/// that a room it keeps is one a tour can reach.
pub fn tour_free_space(
    env: &Environment,
    robot: &RobotSpec,
    tour: &TourSettings,
) -> Result<FreeSpace> {
    Ok(FreeSpace::new(env, robot.radius_m, tour.raster_cell_m)?)
}

/// Tour number `tour_index` of `env` under `seed`: `tour.stops` stops in the places numbered
/// `places` (positions in the environment's list), each grid simulated by `settings`.
///
/// Errors when a place has no free position or two consecutive stops are not joined by a
/// collision-free path.
pub fn simulate_tour(
    env: &Environment,
    settings: &SimulationSettings,
    tour: &TourSettings,
    places: &[usize],
    seed: u64,
    tour_index: u64,
) -> Result<Tour> {
    if places.is_empty() {
        return Err(HarnessError::Settings {
            path: None,
            error: Box::new(crate::settings::SettingsError::NoPlaces),
        });
    }
    let free = tour_free_space(env, settings.robot(), tour)?;
    let reach = Reach::of(env, &free, places);
    let mut rng = rng_for(seed, &[STREAM_TOUR, tour_index]);
    let order = route(env, places, tour.stops, &mut rng);
    let mut plans: Vec<(usize, ScanPlan, f64)> = Vec::with_capacity(order.len());
    for &place in &order {
        let region = &env.places()[place];
        let mut draws = 0;
        let (plan, path_m) = loop {
            let first = sample_position(env, settings.robot(), region, &mut rng)?;
            let heading = rng.random_range(0.0..std::f64::consts::TAU);
            let plan = ScanPlan::starting_at(env, settings, region, first, heading, &mut rng)?;
            match plans.last() {
                None if reach.joins_main(&free, first) => break (plan, 0.0),
                Some((_, prev, _)) => {
                    if let Some(path_m) = free.path_length(prev.positions[0], first) {
                        break (plan, path_m);
                    }
                }
                None => {}
            }
            draws += 1;
            if draws == MAX_STOP_DRAWS {
                let from = match plans.last() {
                    Some((from, _, _)) => format!("from {}", env.places()[*from].name),
                    None => "from the main free space (the part holding most of the toured places' free space)".into(),
                };
                return Err(HarnessError::config(
                    env.name(),
                    format!(
                        "no collision-free path for the robot {from} to {} on a raster of {} m \
                         ({MAX_STOP_DRAWS} positions drawn in {}; placelearn places leaves out \
                         rooms the robot cannot reach)",
                        region.name, tour.raster_cell_m, region.name
                    ),
                ));
            }
        };
        plans.push((place, plan, path_m));
    }
    let mut odometry_rng = rng_for(seed, &[STREAM_TOUR_ODOMETRY, tour_index]);
    let deviates = (0..plans.len())
        .map(|_| {
            [
                standard_normal(&mut odometry_rng),
                standard_normal(&mut odometry_rng),
                standard_normal(&mut odometry_rng),
            ]
        })
        .collect();
    let positions: Vec<Point2> = plans.iter().flat_map(|p| p.1.positions.clone()).collect();
    let day = settings.change().day_of(tour_index as usize);
    let world = day_world(env, settings, seed, day, &positions)?.map(Arc::new);
    let reading_env = world.as_deref().unwrap_or(env);
    let stops = plans
        .into_par_iter()
        .enumerate()
        .map(|(i, (place, plan, path_m))| {
            let mut noise = stop_noise(seed, tour_index, i);
            let readings = plan.readings(reading_env, settings, &mut noise);
            let grid = plan.grid(settings, &readings)?;
            Ok(TourStop {
                place,
                plan,
                path_m,
                grid,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Tour {
        stops,
        deviates,
        seed,
        tour_index,
        world,
    })
}
