//! The experiment harness of placelearn: experiment files in TOML, checked settings, simulated
//! datasets, pairwise score matrices, the paper's learning-curve protocol, statistics, tidy CSV,
//! plots and the generated report. The `placelearn` command-line tool (crate `placelearn-cli`)
//! and `cargo xtask` are built on this API.
//!
//! This is the only library crate that touches files, TOML, CSV or plotters. The decisions the
//! code relies on are in `docs/DECISIONS.md`.
//!
//! ```
//! use placelearn_harness::{Settings, crossover, RunningStats};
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

mod atomic_file;
mod cache_keys;
mod checked_settings;
pub mod claims;
mod dataset;
mod durations;
mod environment_file;
mod environment_source;
mod error;
mod experiment;
pub mod figures;
mod generated_building_file;
mod key_lines;
mod map_environment_file;
mod map_json;
mod map_layout;
mod measure;
mod method_answers;
mod method_specs;
mod occupancy_map_file;
mod partition_scores;
mod places_file;
pub mod progress;
mod protocol;
mod raster_file;
pub mod readings_csv;
mod recognition_timing;
mod recorded_tour;
mod report;
mod reproduce;
mod results;
mod scan_plan;
mod score_matrix;
mod seeds;
mod sensed_dataset;
mod settings;
mod settings_error;
mod shards;
mod simulation_cache;
mod statistics;
mod study_runner;
mod study_summary;
mod synthetic_library;
mod toml_file;
mod tour;
mod tour_csv;
mod tour_settings;
mod tour_timing;
mod unsupervised_study;
mod words;

pub use atomic_file::write_atomic;
pub use cache_keys::{DatasetKey, MatrixKey, MetricKey, condition_fingerprint};
pub use checked_settings::{
    CheckedProtocol, CheckedSettings, MAX_CLAMP_LOG_ODDS, MAX_DATASET_MIB, MAX_SHIFT_CELLS,
    SimulationSettings,
};
pub use claims::{Claim, ClaimCheck, Judgement, Verdict};
pub use dataset::{Dataset, LabelledGrid, build_dataset, build_dataset_sharing, dataset_places};
pub use durations::{mean_duration, median_duration};
pub use environment_file::{load_environment, place_names};
pub use environment_source::{EnvironmentSource, GeneratedSpec};
pub use error::{HarnessError, Result};
pub use experiment::{
    Condition, ContrastSpec, Experiment, ExperimentFile, FigureKind, FigureSpec, METHOD_KEY,
    RawCondition, Scale, StudyKind, SweepAxis, expand, value_label, values_match,
};
pub use generated_building_file::{building_toml, write_generated_building};
pub use map_environment_file::{
    LabelsSpec, MapEnvironmentFile, SegmentationSpec, is_map_yaml, load_bare_map,
    load_map_environment, read_map_environment_file,
};
pub use map_json::{map_json, read_map_json};
pub use map_layout::{LayoutEdge, LayoutNode, MapLayout, map_layout};
pub use measure::{Measure, NEAREST_BIN_EDGES_M, NEAREST_BINS, nearest_bin};
pub use method_answers::MethodAnswers;
pub use method_specs::{Method, MethodTable, method_of_kind, parse_methods};
pub use occupancy_map_file::{MapYaml, load_occupancy_map, parse_map_yaml};
pub use partition_scores::{adjusted_rand_index, majority_places, purity};
pub use places_file::{FoundPlaces, find_places, write_automatic_places};
pub use protocol::{
    Answer, HeadingLookup, LearningCurve, PointStats, RunAnswers, TestAnswers,
    angle_difference_deg, heading_error_deg, partition, recognition_trace, run_protocol,
    run_protocol_answers, run_protocol_with_heading, subsets,
};
pub use raster_file::{read_label_image, read_map_image};
pub use recognition_timing::{RecognitionTiming, time_recognitions};
pub use recorded_tour::{ODOMETRY_COLUMNS, RecordedStop, parse_recorded_tour, read_recorded_tour};
pub use report::{check_claims, write_report, write_timings};
pub use reproduce::{experiment_files, load_all, merge_experiment, reproduce, run_experiment};
pub use results::{
    ConditionRows, CurvePoint, CurveRow, StudyTable, curve, curve_rows, dataset_values, pooled_rows,
};
pub use scan_plan::{ScanPlan, simulate_grid};
pub use score_matrix::ScoreMatrix;
pub use seeds::{dataset_seed, derive_seed, rng_for};
pub use sensed_dataset::{
    LabelledCase, SensedDataset, build_sensed_dataset, build_sensed_dataset_sharing,
    recorded_sensed_case, simulate_case,
};
pub use settings::{GridSettings, LearnerSettings, ProtocolSettings, Settings};
pub use settings_error::SettingsError;
pub use shards::{
    Shard, ShardOutcome, Unit, merge_parts, part_count, part_files, study_fingerprint, study_units,
};
pub use simulation_cache::SimulationCache;
pub use statistics::{Estimate, PairedDifference, RunningStats, crossover, t_quantile_975};
pub use study_runner::{
    RunOptions, StudyOutcome, StudyResults, StudyRunner, condition_fingerprints, partial_dir,
    study_csv, with_pooled_rows,
};
pub use study_summary::{ConditionSummary, condition_words, summarise};
pub use synthetic_library::{MAX_SHIFT_CELLS as SYNTHETIC_MAX_SHIFT_CELLS, perturbed_copies};
pub use toml_file::{load_toml, parse_toml};
pub use tour::{Tour, TourStop, simulate_tour};
pub use tour_csv::tour_csv;
pub use tour_settings::{MAX_TOUR_STOPS, TourSettings, UnsupervisedSettings};
pub use tour_timing::{TourTiming, time_tour_learning};
pub use unsupervised_study::{
    LEARNING_TOUR, TEST_TOUR, learn_stops, learn_tour, second_tour_accuracy, unsupervised_learner,
    unsupervised_rows, unsupervised_table,
};
