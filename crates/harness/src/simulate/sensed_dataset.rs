//! Datasets for the baseline study: every labelled case carries the raw sonar readings its
//! evidence grid was built from, so grid methods and reading methods see the same scans. Case
//! `g` of a place is the [`ScanPlan`] of grid `g` (positions, heading, noise), so its grid is bit
//! for bit the grid of the grid-only dataset (tested), and a recorded-readings CSV gives the same
//! kind of case.

use crate::error::Result;
use crate::files::readings_csv::RecordedCase;
use crate::progress::Progress;
use crate::settings::checked::{CheckedSettings, SimulationSettings};
use crate::simulate::dataset::{Dataset, LabelledGrid, simulate_dataset};
use crate::simulate::scan_plan::ScanPlan;
use crate::simulate::simulation_cache::SimulationCache;
use placelearn_grid::Point2;
use placelearn_learner::SensedCase;
use placelearn_sim::Environment;

/// One case of a dataset, with its ground truth.
#[derive(Debug, Clone)]
pub struct LabelledCase {
    /// Index into [`SensedDataset::places`].
    pub place: usize,
    /// Every position the robot scanned from (one or two); the first is the case's position.
    pub scan_positions: Vec<Point2>,
    /// The grid and its readings, both as the robot records them: in its believed frame (the
    /// world frame for a perfect compass).
    pub case: SensedCase,
    /// The compass error the grid was built with, degrees (0 for a perfect compass).
    pub compass_error_deg: f64,
}

/// Labelled cases, `grids_per_place` per place, place-major (the order of [`Dataset`]).
#[derive(Debug, Clone)]
pub struct SensedDataset {
    /// Place names, in protocol order.
    pub places: Vec<String>,
    /// The cases: place 0's first, then place 1's, ...
    pub cases: Vec<LabelledCase>,
}

impl SensedDataset {
    /// The grid-only dataset of the same cases (same order), e.g. for a [`ScoreMatrix`](crate::protocol::ScoreMatrix)
    /// or [`run_protocol`](crate::protocol::run_protocol).
    pub fn grid_dataset(&self) -> Dataset {
        Dataset {
            places: self.places.clone(),
            grids: self
                .cases
                .iter()
                .map(|c| LabelledGrid {
                    place: c.place,
                    position: c.case.position(),
                    scan_positions: c.scan_positions.clone(),
                    grid: c.case.grid().clone(),
                    compass_error_deg: c.compass_error_deg,
                })
                .collect(),
        }
    }
}

/// Case `index` of the environment's place number `place`: the readings of its scan plan and
/// the grid fused from them, labelled as place `label` of a dataset.
pub fn simulate_case(
    env: &Environment,
    settings: &SimulationSettings,
    seed: u64,
    (label, place): (usize, usize),
    index: usize,
) -> Result<LabelledCase> {
    let plan = ScanPlan::for_grid(env, settings, seed, place, index)?;
    let mut noise = ScanPlan::noise_for_grid(seed, place, index);
    let readings = plan.readings(env, settings, &mut noise);
    let grid = plan.grid(settings, &readings)?;
    Ok(LabelledCase {
        place: label,
        case: SensedCase::new(grid, plan.believed(&readings)?.into_owned())?,
        compass_error_deg: plan.compass_error_deg,
        scan_positions: plan.positions,
    })
}

/// Simulates every case in parallel; the result is the same for any thread count.
pub fn build_sensed_dataset(
    env: &Environment,
    settings: &CheckedSettings,
    seed: u64,
    progress: &dyn Progress,
) -> Result<SensedDataset> {
    build_sensed_dataset_sharing(env, 0, settings, seed, &SimulationCache::new(), progress)
}

/// [`build_sensed_dataset`] sharing ray casts and first-position evidence with other datasets
/// through `cache` (`environment_id` identifies the environment's geometry in it): the same
/// simulation as [`build_dataset_sharing`](crate::simulate::build_dataset_sharing), so the cases
/// are that dataset's grids, grid for grid, with their readings.
pub fn build_sensed_dataset_sharing(
    env: &Environment,
    environment_id: u64,
    settings: &CheckedSettings,
    seed: u64,
    cache: &SimulationCache,
    progress: &dyn Progress,
) -> Result<SensedDataset> {
    let simulated = (env, environment_id, settings, seed, cache);
    let (places, cases) = simulate_dataset(simulated, progress, "simulating cases", |g| {
        Ok(LabelledCase {
            place: g.label,
            case: SensedCase::new(g.grid, g.plan.believed(&g.readings)?.into_owned())?,
            compass_error_deg: g.plan.compass_error_deg,
            scan_positions: g.plan.positions,
        })
    })?;
    Ok(SensedDataset { places, cases })
}

/// A recorded case (readings CSV) as a case: its grid built with the settings' grid and sensor
/// model, centred on its first scan, and its readings.
pub fn recorded_sensed_case(
    settings: &SimulationSettings,
    recorded: &RecordedCase,
) -> Result<SensedCase> {
    let grid = settings.build_grid(recorded.first_position, &recorded.readings)?;
    Ok(SensedCase::new(grid, recorded.readings.clone())?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::environment::load_environment;
    use crate::settings::raw::Settings;
    use crate::simulate::scan_plan::simulate_grid;
    use placelearn_grid::SensingStrategy;

    fn office() -> Environment {
        load_environment(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/office.toml"),
        )
        .unwrap()
    }

    #[test]
    fn a_case_holds_exactly_the_grid_of_the_grid_dataset_and_its_readings() {
        let env = office();
        for strategy in [
            SensingStrategy::one_position(),
            SensingStrategy::two_position(),
        ] {
            let settings = Settings {
                strategy,
                ..Settings::default()
            }
            .check_simulation()
            .unwrap();
            for (place, index) in [(0, 0), (3, 5)] {
                let case = simulate_case(&env, &settings, 42, (place, place), index).unwrap();
                let (plan, grid) = simulate_grid(&env, &settings, 42, place, index).unwrap();
                assert_eq!(case.case.grid(), &grid);
                assert_eq!(case.scan_positions, plan.positions);
                let expected = strategy.positions * strategy.scans_per_position * 16;
                assert_eq!(case.case.readings().len(), expected);
                // The readings are the grid's: fusing them again gives the grid.
                let again = settings
                    .build_grid(plan.positions[0], case.case.readings())
                    .unwrap();
                assert_eq!(&again, case.case.grid());
            }
        }
    }

    #[test]
    fn recorded_cases_build_the_same_case() {
        let env = office();
        let settings = Settings::default().check_simulation().unwrap();
        let simulated = simulate_case(&env, &settings, 7, (1, 1), 2).unwrap();
        let recorded = RecordedCase {
            case_id: 0,
            place: Some("lower-right-room".into()),
            first_position: simulated.case.position(),
            readings: simulated.case.readings().to_vec(),
            line: 2,
        };
        assert_eq!(
            recorded_sensed_case(&settings, &recorded).unwrap(),
            simulated.case
        );
    }
}
