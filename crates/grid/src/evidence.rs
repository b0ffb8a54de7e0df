//! Summed log-odds evidence of readings, before it is added to a grid and clamped. A grid is
//! built from one batch of readings by summing their evidence and clamping once, so evidence can
//! be accumulated in steps (the readings of a first scan position, then of a second) and give
//! exactly the grid of the whole batch. The sensor model's update of a grid
//! ([`SensorModel::update`], [`SensorModel::fuse`]) is this, in one step.

use crate::beam_footprint::accumulate;
use crate::error::GridError;
use crate::evidence_grid::EvidenceGrid;
use crate::geometry::Point2;
use crate::grid_geometry::GridGeometry;
use crate::reading::{SonarReading, check_reading};
use crate::sensor_model::SensorModel;

/// The summed evidence of the readings added so far, per cell, unclamped.
#[derive(Debug, Clone, PartialEq)]
pub struct Evidence {
    geometry: GridGeometry,
    centre: Point2,
    sums: Vec<f32>,
}

impl Evidence {
    /// No evidence yet, for grids of `geometry` centred on `centre`.
    pub fn new(geometry: GridGeometry, centre: Point2) -> Result<Self, GridError> {
        geometry.validate()?;
        Ok(Self {
            geometry,
            centre,
            sums: vec![0.0; geometry.cells()],
        })
    }

    /// Adds the evidence of `readings`, in order, under `model`. Every reading is checked
    /// before any is added.
    pub fn add(&mut self, model: &SensorModel, readings: &[SonarReading]) -> Result<(), GridError> {
        for r in readings {
            check_reading(r)?;
        }
        for r in readings {
            accumulate(model, &mut self.sums, &self.geometry, self.centre, r);
        }
        Ok(())
    }

    /// The per-cell sums, row-major.
    pub fn sums(&self) -> &[f32] {
        &self.sums
    }

    /// The grid of this evidence: the prior plus the sums, clamped once.
    pub fn to_grid(&self, clamp_log_odds: f32) -> Result<EvidenceGrid, GridError> {
        let mut grid = EvidenceGrid::with_clamp(self.geometry, self.centre, clamp_log_odds)?;
        grid.add_evidence(&self.sums);
        Ok(grid)
    }
}

impl SensorModel {
    /// Folds one reading into the grid with the Bayesian log-odds update, clamping after it.
    ///
    /// Errors on a reading with a NaN or negative range, a non-finite origin or bearing, or a
    /// half-cone outside (0, 90°).
    pub fn update(&self, grid: &mut EvidenceGrid, reading: &SonarReading) -> Result<(), GridError> {
        self.fuse(grid, std::slice::from_ref(reading))
    }

    /// Folds a batch of readings into the grid: their evidence is summed, then added to the
    /// grid and clamped once, so the result does not depend on the order of the batch (up to
    /// float rounding). Every reading is checked before the grid changes.
    pub fn fuse(
        &self,
        grid: &mut EvidenceGrid,
        readings: &[SonarReading],
    ) -> Result<(), GridError> {
        let mut evidence = Evidence::new(*grid.geometry(), grid.centre())?;
        evidence.add(self, readings)?;
        grid.add_evidence(evidence.sums());
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn evidence_in_steps_is_the_evidence_of_the_whole_batch() {
        let g = GridGeometry {
            rows: 20,
            cols: 20,
            cell_m: 0.2,
        };
        let reading = |bearing: f64, range: f64| SonarReading {
            origin: Point2::new(0.1, -0.2),
            bearing_rad: bearing,
            range_m: range,
            halfcone_rad: 0.2,
            max_range_m: 6.0,
        };
        let batch: Vec<SonarReading> = (0..12)
            .map(|i| reading(i as f64 * 0.5, 0.8 + 0.1 * i as f64))
            .collect();
        let model = SensorModel::default();
        let mut whole = Evidence::new(g, Point2::new(0.0, 0.0)).unwrap();
        whole.add(&model, &batch).unwrap();
        let mut steps = Evidence::new(g, Point2::new(0.0, 0.0)).unwrap();
        steps.add(&model, &batch[..5]).unwrap();
        steps.add(&model, &batch[5..]).unwrap();
        assert_eq!(steps, whole);
        let mut grid = EvidenceGrid::with_clamp(g, Point2::new(0.0, 0.0), 4.0).unwrap();
        model.fuse(&mut grid, &batch).unwrap();
        assert_eq!(whole.to_grid(4.0).unwrap(), grid);
        let bad = [reading(f64::NAN, 1.0)];
        assert!(steps.add(&model, &bad).is_err());
        assert_eq!(steps, whole, "a refused batch adds nothing");
    }
}
