//! Timing helpers of `cargo xtask bench`, kept out of every CSV: durations, synthetic libraries,
//! the time per stop of unsupervised learning and per recognition of each method. May import:
//! `report` and below.

pub(crate) mod durations;
pub(crate) mod recognition_timing;
pub(crate) mod synthetic_library;
pub(crate) mod tour_timing;

pub use durations::{mean_duration, median_duration};
pub use recognition_timing::{RecognitionTiming, time_recognitions};
pub use synthetic_library::{PERTURBATION_SHIFT_CELLS, perturbed_copies};
pub use tour_timing::{TourTiming, time_tour_learning};
