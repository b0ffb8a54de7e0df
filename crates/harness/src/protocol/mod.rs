//! The paper's protocol and its numbers: score matrices, the learning-curve protocol (partitions,
//! storage orders, the nearest case), the per-run answers of other methods and of the two-level
//! learner, the measures and the
//! tidy rows of a study's CSV, statistics over datasets, and partition scores (purity, ARI).
//! May import: `settings`, the base files, `files` and `simulate`.

pub(crate) mod confusion;
pub(crate) mod coverage;
pub(crate) mod deciding_offers;
pub(crate) mod generalised_scores;
pub(crate) mod learning_curve;
pub(crate) mod measure;
pub(crate) mod method_answers;
pub(crate) mod partition_scores;
pub(crate) mod rows;
pub(crate) mod score_matrix;
pub(crate) mod statistics;
pub(crate) mod two_level_answers;

pub use confusion::Confusion;
pub use coverage::{cases_per_m2, density, place_area_m2};
pub use deciding_offers::{PairRegistrations, deciding_offers};
pub use generalised_scores::{GeneralisedScores, ScoreKey};
pub use learning_curve::{
    Answer, HeadingLookup, LearningCurve, PointStats, RunAnswers, TestAnswers,
    angle_difference_deg, competing_cases, heading_error_deg, margins_among, partition,
    recognition_trace, recognition_trace_among, run_protocol, run_protocol_answers,
    run_protocol_with_heading, subsets,
};
pub use measure::{Measure, NEAREST_BIN_EDGES_M, NEAREST_BINS, nearest_bin};
pub use method_answers::MethodAnswers;
pub use partition_scores::{adjusted_rand_index, majority_places, purity};
pub use rows::{
    ConditionRows, CurvePoint, CurveRow, StudyTable, cases_to, curve, curve_rows, dataset_values,
    pooled_rows,
};
pub use score_matrix::ScoreMatrix;
pub use statistics::{Estimate, PairedDifference, RunningStats, crossover, t_quantile_975};
pub use two_level_answers::TwoLevelAnswers;
