//! Errors of the simulator crate.

use thiserror::Error;

/// What can go wrong when building an environment or simulating the robot.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// An environment description is malformed or inconsistent; `item` says where
    /// (e.g. `places[2] "upper-left-room"`).
    #[error("{item}: {problem}")]
    Environment {
        /// Which entry of the environment file is wrong.
        item: String,
        /// What is wrong with it.
        problem: String,
    },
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
    /// A place name that the environment does not define.
    #[error("unknown place {name:?}; the environment defines: {known}")]
    UnknownPlace {
        /// The name asked for.
        name: String,
        /// The names that exist, comma-separated.
        known: String,
    },
    /// Sampling found no collision-free robot position.
    #[error("no collision-free robot position found in place {place:?} after {attempts} attempts")]
    NoFreePosition {
        /// The place sampled.
        place: String,
        /// How many candidates were tried.
        attempts: usize,
    },
    /// An occupancy map image is too large to hold (the limit is [`crate::MAX_MAP_PIXELS`]).
    #[error(
        "the map image is {width} × {height} = {pixels} pixels (about {estimate_mib} MiB to load and segment): at most {max_pixels} pixels are allowed"
    )]
    MapTooLarge {
        /// Image width, pixels.
        width: usize,
        /// Image height, pixels.
        height: usize,
        /// `width × height`.
        pixels: u128,
        /// Estimated memory the map would take, MiB.
        estimate_mib: u128,
        /// The limit, pixels.
        max_pixels: usize,
    },
    /// A raster (label image, pixel data) does not have the size it must have.
    #[error("{what} is {width} × {height} pixels but must be {expected_width} × {expected_height}")]
    SizeMismatch {
        /// What has the wrong size, e.g. `the label image`.
        what: String,
        /// Its width, pixels.
        width: usize,
        /// Its height, pixels.
        height: usize,
        /// The width it must have.
        expected_width: usize,
        /// The height it must have.
        expected_height: usize,
    },
}

pub(crate) fn env_error(item: impl Into<String>, problem: impl Into<String>) -> SimError {
    SimError::Environment {
        item: item.into(),
        problem: problem.into(),
    }
}

pub(crate) fn invalid(key: &'static str, value: impl ToString, allowed: &'static str) -> SimError {
    SimError::InvalidParameter {
        key,
        value: value.to_string(),
        allowed,
    }
}
