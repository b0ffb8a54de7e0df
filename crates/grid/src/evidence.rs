//! Summed log-odds evidence of readings, before it is added to a grid and clamped. A grid is
//! built from one batch of readings by summing their evidence and clamping once, so evidence can
//! be accumulated in steps (the readings of a first scan position, then of a second) and give
//! exactly the grid of the whole batch.

use crate::error::GridError;
use crate::evidence_grid::EvidenceGrid;
use crate::geometry::Point2;
use crate::grid_geometry::GridGeometry;
use crate::reading::SonarReading;
use crate::sensor_model::{SensorModel, check_reading};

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
            model.accumulate(&mut self.sums, &self.geometry, self.centre, r);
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
