//! Place-recognition baselines on the same data as the paper's case library (issue 16), all
//! behind one trait, [`PlaceRecognizer`]: store labelled [`SensedCase`]s (evidence grid plus the
//! raw world-frame readings it was built from), recognise a new one as a [`PlaceGuess`].
//!
//! | method | input | learns | recognises | position |
//! | --- | --- | --- | --- | --- |
//! | [`PlaceLibrary`](crate::PlaceLibrary) (`evidence-grid`) | grid | stores cases | best registered F (or M/B) | case + shift |
//! | [`RotatingLibrary`] (`evidence-grid` with `rotation_window_deg`) | grid | stores cases | best registered score over rotations and shifts | case + shift |
//! | [`EldenLibrary`] (`elden`) | readings | per-place mean/variance per bearing bin | highest sum of Gaussians | none |
//! | [`EldenNearestLibrary`] (`elden-nearest`) | readings | stores per-bin ranges | smallest RMS range difference | case |
//! | [`ScanContextLibrary`] (`scan-context`) | grid | stores polar descriptors | ring-key prefilter, then min cosine distance over rotations | case |
//! | [`FftCorrelationLibrary`] (`fft-correlation`) | grid | stores class-plane spectra | best F by FFT (equals `evidence-grid` with F) | case + shift |
//! | [`LogOddsCorrelationLibrary`] (`log-odds-correlation`) | grid | stores log-odds spectra | best plain log-odds correlation over the window | case + shift |
//! | [`DftMagnitudeLibrary`] (`dft-magnitude`) | grid | stores normalised \|2-D DFT\| | highest cosine similarity | case |
//! | [`ScanContextTranslationLibrary`] (`scan-context-translation`) | grid | stores polar descriptors | min cosine distance over query centres and rotations | case + centre shift |
//!
//! [`RecognizerSpec`] names a method and its parameters as configuration and builds it.
//!
//! ```
//! use placelearn_grid::{EvidenceGrid, GridGeometry, Point2, SonarReading};
//! use placelearn_learner::{RecognizerSpec, RegistrationWindow, SensedCase};
//!
//! // A case: a 16-sonar ring scan in the world frame (and an empty grid, unused by ELDEN).
//! let case = |x: f64, ranges: [f64; 16]| {
//!     let readings = (0..16)
//!         .map(|i| SonarReading {
//!             origin: Point2::new(x, 0.0),
//!             bearing_rad: (22.5 * i as f64).to_radians(),
//!             range_m: ranges[i],
//!             halfcone_rad: 12.5f64.to_radians(),
//!             max_range_m: 6.477,
//!         })
//!         .collect();
//!     let grid = EvidenceGrid::new(GridGeometry::default(), Point2::new(x, 0.0)).unwrap();
//!     SensedCase::new(grid, readings).unwrap()
//! };
//! let spec: RecognizerSpec = RecognizerSpec::Elden(Default::default());
//! let mut elden = spec.build(RegistrationWindow::new(32, 32)).unwrap();
//! elden.store("corridor", &case(0.0, [1.0; 16])).unwrap();
//! elden.store("hall", &case(10.0, [4.0; 16])).unwrap();
//! let guess = elden.recognize(&case(5.0, [3.6; 16])).unwrap();
//! assert_eq!(guess.place, "hall");
//! assert_eq!(guess.estimated_position, None);
//! ```

mod bearing_profile;
mod dft_magnitude;
mod elden;
mod elden_nearest;
mod evidence_grid_recognizer;
pub(crate) mod fft_correlation;
pub(crate) mod fft_kernels;
mod fft_library;
mod fft_plans;
mod log_odds_correlation;
mod log_odds_library;
mod recognizer;
mod rotating_library;
mod scan_context;
mod scan_context_library;
mod scan_context_translation;
mod spec;

pub use bearing_profile::{BearingProfile, MAX_BEARING_BINS, bearing_bin, validate_bearing_bins};
pub use dft_magnitude::{DftMagnitude, DftMagnitudeLibrary};
pub use elden::{DEFAULT_BEARING_BINS, DEFAULT_MIN_STD_M, EldenLibrary, EldenParams, PlaceModel};
pub use elden_nearest::{EldenNearestLibrary, EldenNearestParams};
pub use fft_correlation::{ScoreSurface, TernaryCorrelator, TernarySpectrum};
pub use fft_library::FftCorrelationLibrary;
pub use log_odds_correlation::{
    FFT_RELATIVE_TOLERANCE, LogOddsCorrelator, LogOddsProduct, LogOddsSpectrum, correlation_at,
};
pub use log_odds_library::LogOddsCorrelationLibrary;
pub use recognizer::{PairScore, PlaceGuess, PlaceRecognizer, SensedCase};
pub use rotating_library::RotatingLibrary;
pub use scan_context::{
    DEFAULT_CANDIDATES, DEFAULT_RINGS, DEFAULT_SECTORS, PolarLayout, ScanContext, ScanContextParams,
};
pub use scan_context_library::{ScanContextLibrary, ScanContextMatch};
pub use scan_context_translation::{
    CentredMatch, CentredQuery, DEFAULT_MAX_OFFSET_CELLS, DEFAULT_OFFSET_STEP_CELLS,
    ScanContextTranslationLibrary, ScanContextTranslationParams,
};
pub use spec::{RECOGNIZER_KINDS, RecognizerSpec};
