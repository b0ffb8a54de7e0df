//! Why a set of settings was refused: typed, with the dotted key and the allowed range.

use thiserror::Error;

/// A setting that is out of range or inconsistent with the others.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SettingsError {
    /// One value outside its allowed range.
    #[error("invalid {key} = {value}: allowed range is {allowed}")]
    Invalid {
        /// Dotted key, e.g. `sonar.error`.
        key: String,
        /// The value, printed.
        value: String,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A settings table refused by the library that owns it for a reason other than a range.
    #[error("{table}: {message}")]
    Table {
        /// The table, e.g. `learner`.
        table: &'static str,
        /// The library's message.
        message: String,
    },
    /// `protocol.places` is empty.
    #[error("protocol.places is empty: name at least one place")]
    NoPlaces,
    /// A place the environment does not define.
    #[error(
        "protocol.places[{index}] = {name:?} is not a place of the environment; known places: {known}"
    )]
    UnknownPlace {
        /// Position in `protocol.places`.
        index: usize,
        /// The name given.
        name: String,
        /// The environment's places, comma-separated.
        known: String,
    },
    /// A place listed twice.
    #[error("protocol.places[{index}] = {name:?} is listed twice")]
    DuplicatePlace {
        /// Position of the second mention.
        index: usize,
        /// The name.
        name: String,
    },
    /// The pool of grids cannot supply the training and test cases of one run.
    #[error(
        "protocol.n_train + n_test = {needed} exceeds the pool of {pool} grids ({places} places × {grids_per_place} grids_per_place)"
    )]
    PoolTooSmall {
        /// `n_train + n_test`.
        needed: usize,
        /// Grids in one run's pool.
        pool: usize,
        /// Places in one run's pool.
        places: usize,
        /// Grids per place.
        grids_per_place: usize,
    },
    /// The dataset and its score matrix would not fit in memory.
    #[error(
        "the dataset would need about {mib} MiB ({grids} grids of {cells} cells and their score matrix): allowed at most {limit_mib} MiB"
    )]
    TooLarge {
        /// Estimated need.
        mib: u128,
        /// Grids of one dataset.
        grids: u128,
        /// Cells per grid.
        cells: u128,
        /// The limit.
        limit_mib: u128,
    },
}

impl SettingsError {
    /// An out-of-range value.
    pub fn invalid(
        key: impl Into<String>,
        value: impl ToString,
        allowed: impl Into<String>,
    ) -> Self {
        SettingsError::Invalid {
            key: key.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// A library error for the settings table `table`: an out-of-range parameter keeps its field
/// name under the table's prefix (`error` in table `sonar` → `sonar.error`); any other error
/// keeps its message.
pub(crate) trait InTable {
    /// The error as a [`SettingsError`] of table `table`.
    fn in_table(self, table: &'static str) -> SettingsError;
}

macro_rules! in_table_for {
    ($($error:ident)::+) => {
        impl InTable for $($error)::+ {
            fn in_table(self, table: &'static str) -> SettingsError {
                use $($error)::+ as E;
                match self {
                    E::InvalidParameter {
                        key,
                        value,
                        allowed,
                    } => SettingsError::invalid(format!("{table}.{key}"), value, allowed),
                    other => SettingsError::Table {
                        table,
                        message: other.to_string(),
                    },
                }
            }
        }
    };
}

in_table_for!(placelearn_grid::GridError);
in_table_for!(placelearn_sim::SimError);
in_table_for!(placelearn_learner::LearnerError);
