//! The experiment harness of placelearn: experiment files in TOML, checked settings, simulated
//! datasets, pairwise score matrices, the paper's learning-curve protocol, statistics, tidy CSV,
//! plots and the generated report. The `placelearn` command-line tool (crate `placelearn-cli`)
//! and `cargo xtask` are built on this API.
//!
//! This is the only library crate that touches files, TOML, CSV or plotters. The decisions the
//! code relies on are in `docs/DECISIONS.md`.
//!
//! ```
//! use placelearn_harness::protocol::{RunningStats, crossover};
//! use placelearn_harness::settings::Settings;
//! let mut s = RunningStats::default();
//! for x in [0.5, 1.0] { s.push(x); }
//! assert_eq!(s.mean(), 0.75);
//! assert_eq!(crossover(&[(1.0, 0.5), (2.0, 1.0)], 0.9), Some(1.8));
//! // Settings are checked before any work: a sonar error of 2 is refused with its key.
//! let mut settings = Settings::default();
//! settings.sonar.error = 2.0;
//! let e = settings.check_simulation().unwrap_err();
//! assert_eq!(e.to_string(), "invalid sonar.error = 2: allowed range is 0 ≤ error < 1");
//! ```
#![warn(missing_docs)]

// The folders, in their downhill order (each may import only the ones above it in this list;
// `xtask/tests/module_layering.rs` holds it): settings, the base files (error, seeds,
// progress), files, simulate, protocol, claims, experiment, study, figures, report, bench, ops.
pub mod settings;

pub mod error;
pub mod progress;
pub mod seeds;

pub mod bench;
pub mod claims;
pub mod experiment;
pub mod figures;
pub mod files;
pub mod ops;
pub mod protocol;
pub mod report;
pub mod simulate;
pub mod study;

pub use error::{HarnessError, Result};
