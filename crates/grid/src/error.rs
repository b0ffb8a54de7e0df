//! Errors of the grid crate.

use thiserror::Error;

/// What can go wrong when building, fusing or decoding evidence grids.
#[derive(Debug, Error, PartialEq)]
pub enum GridError {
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
    /// A sonar reading cannot be used (NaN, negative range, ...).
    #[error("invalid sonar reading: {0}")]
    InvalidReading(String),
    /// Two grids that must share a geometry do not.
    #[error("grid geometry mismatch: {0}")]
    GeometryMismatch(String),
    /// An image or map file could not be decoded.
    #[error("cannot decode grid image: {0}")]
    Decode(String),
}

/// Shorthand for an `InvalidParameter` error.
pub(crate) fn invalid(key: &'static str, value: impl ToString, allowed: &'static str) -> GridError {
    GridError::InvalidParameter {
        key,
        value: value.to_string(),
        allowed,
    }
}
