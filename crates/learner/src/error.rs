//! Errors of the learner crate.

use placelearn_grid::GridError;
use thiserror::Error;

/// What can go wrong when registering grids, recognising places or loading a case library.
#[derive(Debug, Error, PartialEq)]
pub enum LearnerError {
    /// A parameter is outside its allowed range.
    #[error("invalid {key} = {value}: allowed range is {allowed}")]
    InvalidParameter {
        /// The parameter's field name (the harness prefixes its settings table, e.g. `sonar.`).
        key: &'static str,
        /// The offending value, printed.
        value: String,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// Two grids that must share a geometry (rows, columns, cell size) do not.
    #[error("grid geometry mismatch: {0}")]
    GeometryMismatch(String),
    /// Two prepared grids were prepared for different metrics (or thresholds).
    #[error("metric mismatch: {0}")]
    MetricMismatch(String),
    /// A reading-based method was given a case without sonar readings.
    #[error("the case has no sonar readings: a reading-based method needs the raw readings")]
    MissingReadings,
    /// Two descriptors (or a descriptor and a stored model) differ in size, e.g. in bearing
    /// bins, rings or sectors.
    #[error("descriptor mismatch: {0}")]
    DescriptorMismatch(String),
    /// No stored case shares a bearing bin with the case to recognise, so none can be compared.
    #[error("no stored case shares a bearing bin with the case to recognise")]
    NoComparableCase,
    /// A numerical method lost the exactness it promises (e.g. an FFT score too far from an
    /// integer to round safely).
    #[error("numerical error: {0}")]
    Numerical(String),
    /// Two-level recognition was asked of a library that holds cases only.
    #[error(
        "the place library holds no generalised grids (written by a format version before 2, or trained without --two-level): retrain it with `placelearn train … --two-level`, or recognise without --two-level"
    )]
    NoGeneralisedGrids,
    /// Recognition was asked of a library without cases.
    #[error("the place library is empty: add at least one case before recognising")]
    EmptyLibrary,
    /// The bytes are not a place library at all (wrong magic header).
    #[error("not a place library: the file does not start with the PLACELIB header")]
    NotALibrary,
    /// The library was written in a format version this build cannot read.
    #[error(
        "library format version {found}, this build reads versions 1 to {supported} (a later version was written by a newer placelearn: use that one)"
    )]
    UnsupportedVersion {
        /// The version found in the file.
        found: u32,
        /// The version this build reads.
        supported: u32,
    },
    /// The library file ends before its content does.
    #[error(
        "truncated place library: {what} needs {needed} bytes at offset {offset}, {available} left"
    )]
    Truncated {
        /// The field being read.
        what: &'static str,
        /// Byte offset of the field.
        offset: usize,
        /// Bytes the field needs.
        needed: usize,
        /// Bytes left in the file.
        available: usize,
    },
    /// The library file is damaged or inconsistent (bad length, NaN value, checksum, ...).
    #[error("corrupt place library at offset {offset}: {reason}")]
    Corrupt {
        /// Byte offset where the problem was found.
        offset: usize,
        /// What is wrong, in words.
        reason: String,
    },
    /// An error of the grid crate (e.g. a grid rebuilt from a library file is invalid).
    #[error(transparent)]
    Grid(#[from] GridError),
}

/// Shorthand for an `InvalidParameter` error.
pub(crate) fn invalid(
    key: &'static str,
    value: impl ToString,
    allowed: &'static str,
) -> LearnerError {
    LearnerError::InvalidParameter {
        key,
        value: value.to_string(),
        allowed,
    }
}
