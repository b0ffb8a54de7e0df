//! Datasets: evidence grids of labelled places, simulated with a condition's robot, sonar,
//! strategy and sensor model along the [`ScanPlan`] of each grid, each in the world of its day
//! ([`DayWorlds`]: the environment as written unless the condition has a `[change]` table).

use crate::error::Result;
use crate::progress::Progress;
use crate::seeds::{STREAM_PLACE_CHOICE, rng_for};
use crate::settings::checked::{CheckedProtocol, CheckedSettings};
use crate::simulate::day_worlds::{DayWorlds, dataset_plans};
use crate::simulate::scan_plan::ScanPlan;
use crate::simulate::simulation_cache::SimulationCache;
use placelearn_grid::{EvidenceGrid, Point2, SonarReading};
use placelearn_sim::Environment;
use rand::seq::SliceRandom;
use rayon::prelude::*;

/// One grid of a dataset, with its ground truth.
#[derive(Debug, Clone)]
pub struct LabelledGrid {
    /// Index into [`Dataset::places`].
    pub place: usize,
    /// The robot's (first) position: the grid's centre.
    pub position: Point2,
    /// Every position the robot scanned from (one or two).
    pub scan_positions: Vec<Point2>,
    /// The grid, in the robot's believed frame.
    pub grid: EvidenceGrid,
    /// The compass error the grid was built with, degrees counter-clockwise (0 for a perfect
    /// compass): the grid is the world turned by it about [`LabelledGrid::position`].
    pub compass_error_deg: f64,
}

/// Labelled grids, `grids_per_place` per place, place-major.
#[derive(Debug, Clone)]
pub struct Dataset {
    /// Place names, in protocol order.
    pub places: Vec<String>,
    /// The grids: place 0's first, then place 1's, ...
    pub grids: Vec<LabelledGrid>,
}

impl Dataset {
    /// The dataset of its first `places` places only (their grids come first: place-major).
    ///
    /// # Panics
    ///
    /// When `places` exceeds the dataset's places.
    pub fn prefix(&self, places: usize) -> Dataset {
        assert!(places <= self.places.len(), "a prefix of {places} places");
        Dataset {
            places: self.places[..places].to_vec(),
            grids: self
                .grids
                .iter()
                .filter(|g| g.place < places)
                .cloned()
                .collect(),
        }
    }

    /// Indices of the grids whose place is in `places` (indices into [`Dataset::places`]).
    pub fn pool(&self, places: &[usize]) -> Vec<usize> {
        (0..self.grids.len())
            .filter(|&i| places.contains(&self.grids[i].place))
            .collect()
    }
}

/// The places of the dataset seeded `seed`, in order: the protocol's places, or `place_count`
/// of them drawn at random — the first of one seeded permutation, so that a larger count keeps
/// the places of a smaller one.
pub fn dataset_places(protocol: &CheckedProtocol, seed: u64) -> Vec<String> {
    match protocol.place_count {
        None => protocol.places.clone(),
        Some(k) => {
            let mut order: Vec<&String> = protocol.places.iter().collect();
            order.shuffle(&mut rng_for(seed, &[STREAM_PLACE_CHOICE]));
            order.into_iter().take(k).cloned().collect()
        }
    }
}

/// Simulates every grid of the dataset in parallel; the result is the same for any thread count.
pub fn build_dataset(
    env: &Environment,
    settings: &CheckedSettings,
    seed: u64,
    progress: &dyn Progress,
) -> Result<Dataset> {
    build_dataset_sharing(env, 0, settings, seed, &SimulationCache::new(), progress)
}

/// [`build_dataset`] sharing ray casts and first-position evidence with other datasets through
/// `cache`; `environment_id` identifies the environment's geometry in the cache.
pub fn build_dataset_sharing(
    env: &Environment,
    environment_id: u64,
    settings: &CheckedSettings,
    seed: u64,
    cache: &SimulationCache,
    progress: &dyn Progress,
) -> Result<Dataset> {
    let simulated = (env, environment_id, settings, seed, cache);
    let (places, grids) = simulate_dataset(simulated, progress, "simulating grids", |g| {
        Ok(LabelledGrid {
            place: g.label,
            position: g.plan.positions[0],
            grid: g.grid,
            compass_error_deg: g.plan.compass_error_deg,
            scan_positions: g.plan.positions,
        })
    })?;
    Ok(Dataset { places, grids })
}

/// One simulated grid of a dataset: its place's index in the dataset, its scan plan, its
/// readings (true, world-frame) and its grid in the robot's believed frame.
pub(crate) struct SimulatedGrid {
    pub label: usize,
    pub plan: ScanPlan,
    pub readings: Vec<SonarReading>,
    pub grid: EvidenceGrid,
}

/// The places of the dataset seeded `seed` ([`dataset_places`]) and every grid of it, place-major,
/// simulated in parallel through `cache`, each in the world of its day, and made into a `T` by
/// `make`: the one simulation of both kinds of dataset (grids, and cases with their readings).
/// The result is the same for any thread count.
pub(crate) fn simulate_dataset<T: Send>(
    (env, environment_id, settings, seed, cache): (
        &Environment,
        u64,
        &CheckedSettings,
        u64,
        &SimulationCache,
    ),
    progress: &dyn Progress,
    what: &str,
    make: impl Fn(SimulatedGrid) -> Result<T> + Sync,
) -> Result<(Vec<String>, Vec<T>)> {
    let protocol = settings.protocol();
    let places = dataset_places(protocol, seed);
    let indices = places
        .iter()
        .map(|name| env.place_index(name))
        .collect::<std::result::Result<Vec<_>, _>>()?;
    let per = protocol.grids_per_place;
    let simulation = settings.simulation();
    let plans = dataset_plans(env, simulation, seed, &indices, per)?;
    let worlds = DayWorlds::new((environment_id, env), simulation, seed, &plans, per)?;
    progress.begin(what, plans.len() as u64);
    let items = plans
        .into_par_iter()
        .enumerate()
        .map(|(i, plan)| {
            let (place, index) = (indices[i / per], i % per);
            let mut noise = ScanPlan::noise_for_grid(seed, place, index);
            let (readings, grid) = cache.simulate_in(
                environment_id,
                worlds.for_grid(index),
                simulation,
                &plan,
                &mut noise,
            )?;
            progress.advance(1);
            make(SimulatedGrid {
                label: i / per,
                plan,
                readings,
                grid,
            })
        })
        .collect::<Result<Vec<_>>>();
    progress.end();
    Ok((places, items?))
}
