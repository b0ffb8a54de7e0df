//! Datasets: evidence grids of labelled places, simulated with a condition's robot, sonar,
//! strategy and sensor model along the [`ScanPlan`] of each grid.

use crate::checked_settings::{CheckedSettings, SimulationSettings};
use crate::error::Result;
use crate::progress::Progress;
use crate::scan_plan::{ScanPlan, simulate_grid};
use placelearn_grid::{EvidenceGrid, Point2};
use placelearn_sim::Environment;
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

/// Grid `index` of the environment's place `name`, labelled as place `label` of a dataset.
fn labelled_grid(
    env: &Environment,
    settings: &SimulationSettings,
    seed: u64,
    (label, name): (usize, &str),
    index: usize,
) -> Result<LabelledGrid> {
    let place = env.place_index(name)?;
    let (ScanPlan { positions, .. }, grid) = simulate_grid(env, settings, seed, place, index)?;
    Ok(LabelledGrid {
        place: label,
        position: positions[0],
        scan_positions: positions,
        grid,
    })
}

/// Simulates every grid of the dataset in parallel; the result is the same for any thread count.
pub fn build_dataset(
    env: &Environment,
    settings: &CheckedSettings,
    seed: u64,
    progress: &dyn Progress,
) -> Result<Dataset> {
    let protocol = settings.protocol();
    let per = protocol.grids_per_place;
    let n = protocol.places.len() * per;
    progress.begin("simulating grids", n as u64);
    let grids = (0..n)
        .into_par_iter()
        .map(|i| {
            let place = (i / per, protocol.places[i / per].as_str());
            let g = labelled_grid(env, settings.simulation(), seed, place, i % per);
            progress.advance(1);
            g
        })
        .collect::<Result<Vec<_>>>();
    progress.end();
    Ok(Dataset {
        places: protocol.places.clone(),
        grids: grids?,
    })
}
