//! Evidence grids built from sonar readings (docs/DECISIONS.md §3).
//!
//! An [`EvidenceGrid`] holds per-cell log-odds of occupancy, centred on the robot's first
//! position and aligned with the world axes. A [`SensorModel`] of the Moravec & Elfes lineage
//! folds each [`SonarReading`] in with a Bayesian log-odds update. A [`SensingStrategy`] says how
//! many ring scans make one grid (the paper's one- and two-position strategies). This crate knows
//! readings as plain data, never the simulator's geometry, so readings of a real robot work too.
//!
//! ```
//! use placelearn_grid::{build_grid, GridGeometry, Point2, SensorModel, SonarReading};
//! // A sensor at the origin looking east sees an obstacle 2 m away.
//! let reading = SonarReading {
//!     origin: Point2::new(0.0, 0.0),
//!     bearing_rad: 0.0,
//!     range_m: 2.0,
//!     halfcone_rad: 12.5f64.to_radians(),
//!     max_range_m: 6.477,
//! };
//! let geometry = GridGeometry::default();
//! let grid = build_grid(geometry, 4.0, &SensorModel::default(), Point2::new(0.0, 0.0), &[reading; 5])
//!     .unwrap();
//! let (r, c) = geometry.cell_of(grid.centre(), Point2::new(2.0, 0.0)).unwrap();
//! assert!(grid.probability(r, c) > 0.8); // the obstacle
//! let (r, c) = geometry.cell_of(grid.centre(), Point2::new(1.0, 0.0)).unwrap();
//! assert!(grid.probability(r, c) < 0.2); // free space before it
//! ```
#![warn(missing_docs)]

mod beam;
mod beam_batch;
mod beam_footprint;
mod believed_frame;
mod error;
mod evidence;
mod evidence_grid;
pub mod export;
mod geometry;
mod grid_geometry;
mod grid_rotation;
mod reading;
mod sensor_model;
mod smoothing;
mod strategy;

pub use believed_frame::readings_in_believed_frame;
pub use error::GridError;
pub use evidence::Evidence;
pub use evidence_grid::{
    DEFAULT_CLAMP_LOG_ODDS, EvidenceGrid, log_odds_from_probability, probability_from_log_odds,
};
pub use geometry::{Point2, Pose};
pub use grid_geometry::{GridGeometry, MAX_CELLS};
pub use reading::{SonarReading, check_reading};
pub use sensor_model::{NoEchoPolicy, SensorModel};
pub use smoothing::{MAX_SMOOTH_SIGMA_CELLS, check_smooth_sigma, gaussian_kernel, smooth_log_odds};
pub use strategy::{SensingStrategy, build_grid};
