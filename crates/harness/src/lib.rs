//! The experiment harness of placelearn (SPEC §6): experiment files in TOML, simulated
//! datasets, pairwise score matrices, the paper's learning-curve protocol, statistics, tidy CSV,
//! plots and the generated report; plus the `placelearn` command-line tool.
//!
//! This is the only library crate that touches files, TOML, CSV or plotters.
//!
//! ```
//! use placelearn_harness::statistics::{crossover, RunningStats};
//! let mut s = RunningStats::default();
//! for x in [0.5, 1.0] { s.push(x); }
//! assert_eq!(s.mean(), 0.75);
//! assert_eq!(crossover(&[(1.0, 0.5), (2.0, 1.0)], 0.9), Some(1.8));
//! ```
#![warn(missing_docs)]

pub mod atomic_file;
pub mod dataset;
pub mod environment_file;
pub mod error;
pub mod experiment;
pub mod figures;
pub mod method_specs;
pub mod progress;
pub mod protocol;
pub mod readings_csv;
pub mod report;
pub mod reproduce;
pub mod results_table;
pub mod score_matrix;
pub mod seeds;
pub mod sensed_dataset;
pub mod settings;
pub mod statistics;
pub mod study;
pub mod toml_file;

pub use error::{HarnessError, Result};
pub use experiment::{Experiment, Scale};
pub use score_matrix::ScoreMatrix;
pub use study::{RunOptions, StudyOutcome, StudyResults, Workbench};
