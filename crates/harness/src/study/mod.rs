//! Running studies: the runner with its typed caches and resumable partial results (`runner`),
//! the results of a study (`results`), the cache keys, what the runner holds (`held_counts`),
//! freed memory handed back to the system (`freed_memory`), the order a reproduction runs its
//! studies in (`run_order`), the units of work (one dataset of one condition) the runner and the
//! shards walk (`units`), unsupervised studies, tours recognised with and without the recent
//! places as context (`tour_context`), and shards with their merge. May import: `experiment` and
//! below.

pub(crate) mod cache_keys;
pub(crate) mod freed_memory;
pub(crate) mod held_counts;
pub(crate) mod results;
pub(crate) mod run_order;
pub(crate) mod runner;
pub(crate) mod shards;
pub(crate) mod tour_context;
pub(crate) mod units;
pub(crate) mod unsupervised;
pub(crate) mod wanted;

pub use cache_keys::{DatasetKey, MatrixKey, MetricKey, condition_fingerprint};
pub use held_counts::HeldCounts;
pub use results::{StudyOutcome, StudyResults};
pub use run_order::run_order;
pub use runner::{
    RunOptions, StudyRunner, condition_fingerprints, partial_dir, study_csv, with_pooled_rows,
};
pub use shards::{Shard, ShardOutcome, merge_parts, part_count, part_files, study_fingerprint};
pub use tour_context::{filtered_places, fitted_filter, moves_seen, tour_context_rows};
pub use units::{Unit, study_units};
pub use unsupervised::{
    LEARNING_TOUR, TEST_TOUR, learn_stops, learn_tour, second_tour_accuracy, unsupervised_learner,
    unsupervised_rows,
};
pub use wanted::Wanted;
