//! Case-based place learning (docs/DECISIONS.md §4): cell matches, registration by exhaustive translation
//! search, and a library of labelled evidence grids recognised by nearest neighbour.
//!
//! - [`CellMatch`] is the per-cell match `F`: the paper's ternary [`TernaryMatch`] and the
//!   [`MoravecBlackwellMatch`] it is compared with. [`Metric`] names one of them as
//!   configuration.
//! - [`register_naive`] is the obviously-right reference search. [`register_ternary`] (bit
//!   planes and popcount) and [`register_moravec_blackwell`] return exactly the same
//!   [`Registration`] much faster: both run an exact branch and bound over the window's shifts,
//!   bounding whole square sets of shifts at once from dilated and eroded copies of the stored
//!   grid (see those two functions). [`Metric::prepare`] and [`Metric::register`] dispatch to
//!   them so that each grid is prepared once. Both metrics are symmetric (the score of `(a, b)`
//!   at shift `t` is that of `(b, a)` at `−t`), so [`register_ternary_pair`],
//!   [`register_moravec_blackwell_pair`] and [`Metric::register_pair`] return both directions
//!   from one search.
//! - Under compass error, registration also searches rotations of the short-term grid about
//!   its centre ([`RotationWindow`]): [`register_rotated_naive`] is the reference,
//!   [`Metric::prepare_rotations`] and [`Metric::register_rotated`] the fast exact path (for the
//!   ternary match a branch and bound over rotations on top of the one over shifts), giving a
//!   [`RotatedRegistration`] whose rotation is the heading correction;
//!   [`PlaceLibrary::recognize_rotated`] adds position and heading estimates.
//! - Without labels: [`UnsupervisedLearner`] starts a new place when the best match's
//!   [normalised score](normalised_score) is below a threshold, links consecutive stops'
//!   places in a [`TopologicalMap`] and, with expectations, first registers the expected
//!   places' cases around their expected shift ([`register_ternary_around`]).
//! - Two levels of grid (docs/DECISIONS.md §14): a place's [`generalised_grid`] averages its
//!   cases registered into one frame; [`two_level_winner`] recognises with it as an extra case,
//!   as a prior over places, or as attention ([`attended_case`]), by [`TwoLevelMode`].
//! - Recent places as context (docs/DECISIONS.md §15): a [`PlaceFilter`] over places along a
//!   tour, its moves [`PlaceTransitions`] counted on a training tour, its likelihood a softmax
//!   of each place's best score ([`ScoreLikelihood`], temperature fitted on training grids).
//! - [`PlaceLibrary`] learns by storing cases and recognises by registered score; it saves to and
//!   loads from a versioned binary format ([`library_format`]).
//! - [`baselines`]: the methods it is compared with (ELDEN-style means and variances of raw
//!   readings, Scan Context-style polar descriptors, F by FFT correlation), and the library
//!   itself, behind one [`PlaceRecognizer`] trait over [`SensedCase`]s; [`RecognizerSpec`]
//!   names one as configuration.
//!
//! Shift `(d_row, d_col)` compares short-term cell `(r, c)` with stored cell
//! `(r + d_row, c + d_col)`; only overlapping cells count.
//!
//! ```
//! use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
//! use placelearn_learner::{Metric, PlaceLibrary, RegistrationWindow};
//!
//! let geometry = GridGeometry { rows: 16, cols: 16, cell_m: 0.5 };
//! // A room: occupied walls around an empty interior, unknown outside.
//! let room = |top: usize, left: usize, centre: Point2| {
//!     let mut cells = vec![0.0f32; 256];
//!     for r in top..top + 8 {
//!         for c in left..left + 6 {
//!             let wall = r == top || r == top + 7 || c == left || c == left + 5;
//!             cells[r * 16 + c] = if wall { 3.0 } else { -3.0 };
//!         }
//!     }
//!     EvidenceGrid::from_log_odds(geometry, centre, 4.0, cells).unwrap()
//! };
//! let mut library =
//!     PlaceLibrary::new(Metric::default(), RegistrationWindow::half_grid(&geometry)).unwrap();
//! library.add("office", Point2::new(0.0, 0.0), room(4, 5, Point2::new(0.0, 0.0))).unwrap();
//! // The robot stands 1 m further east: the room appears 2 cells further west.
//! let seen = room(4, 3, Point2::new(1.0, 0.0));
//! let found = library.recognize(&seen).unwrap();
//! assert_eq!(found.place, "office");
//! assert_eq!((found.registration.shift_rows, found.registration.shift_cols), (0, 2));
//! assert_eq!(found.estimated_position, Point2::new(1.0, 0.0));
//! ```
#![warn(missing_docs)]

pub mod baselines;
mod cell_match;
mod error;
mod fast_moravec_blackwell;
mod fast_ternary;
mod generalised_grid;
mod library;
pub mod library_format;
mod library_rotation;
mod library_search;
mod library_two_level;
pub mod mb_log_base;
mod metric;
mod moravec_blackwell;
mod nearest_case;
pub mod normalised_score;
mod place_filter;
mod place_positions;
mod place_transitions;
mod recognition_context;
mod registration;
mod rotated_grids;
mod rotated_registration;
mod rotation_search;
mod rotation_window;
mod score_likelihood;
mod shift_tree;
mod ternary;
mod ternary_search;
mod topological_map;
mod two_level;
mod unsupervised;
mod window_around;

pub use baselines::{PlaceGuess, PlaceRecognizer, RecognizerSpec, SensedCase};
pub use cell_match::CellMatch;
pub use error::LearnerError;
pub use fast_moravec_blackwell::{
    MbGrid, register_moravec_blackwell, register_moravec_blackwell_pair,
};
pub use fast_ternary::TernaryGrid;
pub use generalised_grid::{FramedCase, GeneralisedGrid, attended_case, generalised_grid};
pub use library::{Case, GeneralisedPlace, PlaceLibrary, Recognition};
pub use library_format::{LIBRARY_FORMAT_VERSION, LIBRARY_MAGIC};
pub use library_rotation::RotatedRecognition;
pub use library_search::{nearest_case, nearest_case_exhaustive};
pub use library_two_level::TwoLevelRecognition;
pub use mb_log_base::{
    MbLogBase, register_moravec_blackwell_base_naive, register_moravec_blackwell_base_pair,
};
pub use metric::{Metric, MetricKind, PreparedGrid};
pub use moravec_blackwell::{MB_MAX_CERTAINTY, MoravecBlackwellMatch, mb_certainty, mb_term};
pub use nearest_case::{NearestCase, estimated_position};
pub use place_filter::{PlaceBest, PlaceFilter};
pub use place_positions::dead_reckoned_places;
pub use place_transitions::{
    PSEUDO_COUNT_GRID, PlaceTransitions, fit_pseudo_count, pseudo_count_grid,
};
pub use recognition_context::RecognitionContext;
pub use registration::{Registration, RegistrationWindow, check_same_geometry, register_naive};
pub use rotated_grids::RotatedGrids;
pub use rotated_registration::{RotatedRegistration, register_rotated_naive};
pub use rotation_window::{MAX_ROTATION_STEPS, RotationCandidate, RotationWindow};
pub use score_likelihood::{LooExample, ScoreLikelihood};
pub use ternary::{
    DEFAULT_TAU, TernaryMatch, classify, classify_with_threshold, log_odds_threshold, validate_tau,
};
pub use ternary_search::{register_ternary, register_ternary_above, register_ternary_pair};
pub use topological_map::{
    GraphAttributes, MapEdge, NodeLink, NodeLinkLink, NodeLinkNode, TopologicalMap,
};
pub use two_level::{
    CaseOffer, DEFAULT_PRIOR_PLACES, Decider, PlaceOffer, TwoLevelMode, two_level_winner,
};
pub use unsupervised::{LearnedCase, StopOutcome, UnsupervisedLearner, UnsupervisedParams};
pub use window_around::{WindowAround, register_ternary_around};
