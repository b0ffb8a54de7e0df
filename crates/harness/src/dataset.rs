//! Datasets: evidence grids of labelled places, simulated with the condition's robot, sonar,
//! strategy and sensor model. Grid `g` of place `p` depends only on the seed, `p` and `g`.

use crate::error::Result;
use crate::progress::Progress;
use crate::seeds::{STREAM_NOISE, STREAM_POSITIONS, rng_for};
use crate::settings::Settings;
use placelearn_grid::{EvidenceGrid, Point2, Pose, build_grid};
use placelearn_sim::{Environment, sample_nearby_position, sample_position};
use rand::RngExt;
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
    /// The grid.
    pub grid: EvidenceGrid,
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
    /// Indices of the grids whose place is in `places` (indices into [`Dataset::places`]).
    pub fn pool(&self, places: &[usize]) -> Vec<usize> {
        (0..self.grids.len())
            .filter(|&i| places.contains(&self.grids[i].place))
            .collect()
    }
}

/// The robot's scan positions and base heading for grid `index` of place `place_index`.
pub(crate) fn scan_plan(
    env: &Environment,
    settings: &Settings,
    seed: u64,
    place_index: usize,
    index: usize,
) -> Result<(Vec<Point2>, f64)> {
    let place = env.place(&settings.protocol.places[place_index])?;
    let mut rng = rng_for(seed, &[STREAM_POSITIONS, place_index as u64, index as u64]);
    let first = sample_position(env, &settings.robot, place, &mut rng)?;
    let heading = rng.random_range(0.0..std::f64::consts::TAU);
    let mut positions = vec![first];
    for _ in 1..settings.strategy.positions {
        positions.push(sample_nearby_position(
            env,
            &settings.robot,
            place,
            first,
            settings.strategy.nearby_radius_m,
            &mut rng,
        )?);
    }
    Ok((positions, heading))
}

/// Simulates one grid of the dataset.
pub fn simulate_grid(
    env: &Environment,
    settings: &Settings,
    seed: u64,
    place_index: usize,
    index: usize,
) -> Result<LabelledGrid> {
    let (positions, heading) = scan_plan(env, settings, seed, place_index, index)?;
    let mut noise = rng_for(seed, &[STREAM_NOISE, place_index as u64, index as u64]);
    let mut readings = Vec::new();
    for p in &positions {
        for h in settings.strategy.turret_headings(heading) {
            let pose = Pose {
                position: *p,
                heading_rad: h,
            };
            readings.extend(
                settings
                    .sonar
                    .scan_ring(env, &settings.robot, pose, &mut noise),
            );
        }
    }
    let grid = build_grid(
        settings.grid.geometry(),
        settings.grid.clamp_log_odds,
        &settings.sensor_model,
        positions[0],
        &readings,
    )?;
    Ok(LabelledGrid {
        place: place_index,
        position: positions[0],
        scan_positions: positions,
        grid,
    })
}

/// Simulates every grid of the dataset in parallel; the result is the same for any thread count.
pub fn build_dataset(
    env: &Environment,
    settings: &Settings,
    seed: u64,
    progress: &dyn Progress,
) -> Result<Dataset> {
    let per = settings.protocol.grids_per_place;
    let n = settings.protocol.places.len() * per;
    progress.begin("simulating grids", n as u64);
    let grids = (0..n)
        .into_par_iter()
        .map(|i| {
            let g = simulate_grid(env, settings, seed, i / per, i % per);
            progress.advance(1);
            g
        })
        .collect::<Result<Vec<_>>>();
    progress.end();
    Ok(Dataset {
        places: settings.protocol.places.clone(),
        grids: grids?,
    })
}

/// A key identifying a dataset: everything its grids depend on.
pub fn dataset_key(environment: &std::path::Path, settings: &Settings, seed: u64) -> String {
    format!(
        "{}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{}|{seed}",
        environment.display(),
        settings.robot,
        settings.sonar,
        settings.strategy,
        settings.grid,
        settings.sensor_model,
        settings.protocol.places,
        settings.protocol.grids_per_place
    )
}
