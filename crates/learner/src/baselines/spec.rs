//! A place-recognition method as configuration: which method, with which parameters, checked
//! before any work and built into a [`PlaceRecognizer`].
//!
//! In a TOML study file, one table per method, tagged by `kind`:
//!
//! ```toml
//! [[methods]]
//! kind = "evidence-grid"                        # the paper's case library
//! metric = "ternary"                           # or "moravec-blackwell"
//! tau = 0.6667                                  # the ternary threshold, 0 < tau < 1
//! # rotation_window_deg = 10                    # 0 to 180; absent: the study's learner.rotation_window_deg
//! # rotation_step_deg = 1                       # > 0, ≤ the window; absent: 1
//! [[methods]]
//! kind = "elden"                                # ELDEN-style means and variances
//! bearing_bins = 16                             # 1 to 360
//! min_std_m = 0.25                              # 0 < min_std_m ≤ 100
//! [[methods]]
//! kind = "elden-nearest"                        # nearest case on raw per-bin ranges
//! bearing_bins = 16
//! [[methods]]
//! kind = "scan-context"
//! rings = 20                                    # 1 to 256
//! sectors = 60                                  # 4 to 720, a multiple of 4
//! # max_radius_m = 4.8                          # absent: the largest disc inside the grid
//! candidates = 10                               # 1 to 1000000; absent: no prefilter
//! # max_turn_sectors = 2                        # 0 to sectors/2; absent: every rotation
//! [[methods]]
//! kind = "fft-correlation"                      # F by FFT: must equal evidence-grid/ternary
//! tau = 0.6667                                  # 0 < tau < 1
//! [[methods]]
//! kind = "log-odds-correlation"                 # Σ s·l of the log-odds over F's window
//! [[methods]]
//! kind = "dft-magnitude"                        # cosine of normalised |2-D DFT|
//! [[methods]]
//! kind = "scan-context-translation"             # Scan Context++-style centre search
//! rings = 20                                    # as scan-context (no candidates)
//! sectors = 60
//! # max_turn_sectors = 2
//! max_offset_cells = 8                          # 0 to 64
//! offset_step_cells = 2                         # 1 to max_offset_cells
//! ```
//!
//! Every parameter has a default, so `kind` alone is a complete method.

use crate::baselines::dft_magnitude::DftMagnitudeLibrary;
use crate::baselines::elden::{EldenLibrary, EldenParams};
use crate::baselines::elden_nearest::{EldenNearestLibrary, EldenNearestParams};
use crate::baselines::fft_library::FftCorrelationLibrary;
use crate::baselines::log_odds_library::LogOddsCorrelationLibrary;
use crate::baselines::recognizer::PlaceRecognizer;
use crate::baselines::rotating_library::RotatingLibrary;
use crate::baselines::scan_context::ScanContextParams;
use crate::baselines::scan_context_library::ScanContextLibrary;
use crate::baselines::scan_context_translation::{
    ScanContextTranslationLibrary, ScanContextTranslationParams,
};
use crate::error::{LearnerError, invalid};
use crate::library::PlaceLibrary;
use crate::metric::{Metric, MetricKind};
use crate::registration::RegistrationWindow;
use crate::rotation_window::RotationWindow;
use crate::ternary::{DEFAULT_TAU, validate_tau};
use serde::{Deserialize, Serialize};

/// The `kind` of every method, in the order of [`RecognizerSpec`]'s variants.
pub const RECOGNIZER_KINDS: [&str; 8] = [
    "evidence-grid",
    "elden",
    "elden-nearest",
    "scan-context",
    "fft-correlation",
    "log-odds-correlation",
    "dft-magnitude",
    "scan-context-translation",
];

/// One place-recognition method and its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind", deny_unknown_fields)]
pub enum RecognizerSpec {
    /// The paper's evidence-grid case library ([`PlaceLibrary`]) with its cell match.
    EvidenceGrid {
        /// The cell match: F (`ternary`) or `moravec-blackwell`, as the settings' `learner.metric`.
        #[serde(default)]
        metric: MetricKind,
        /// The ternary match's threshold, 0 < tau < 1 (ignored by Moravec/Blackwell).
        #[serde(default = "default_tau")]
        tau: f32,
        /// Rotations searched around every registration, ±degrees (registration over rotation
        /// and translation, [`RotatingLibrary`]); absent: the study's
        /// `learner.rotation_window_deg` (a recogniser built on its own searches none).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rotation_window_deg: Option<f64>,
        /// Spacing of the rotations searched, degrees; absent: 1.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rotation_step_deg: Option<f64>,
    },
    /// ELDEN-style means and variances per place ([`EldenLibrary`]).
    Elden(EldenParams),
    /// Nearest case on raw per-bin ranges ([`EldenNearestLibrary`]).
    EldenNearest(EldenNearestParams),
    /// Scan Context-style descriptor with ring-key prefilter ([`ScanContextLibrary`]).
    ScanContext(ScanContextParams),
    /// F computed by FFT correlation ([`FftCorrelationLibrary`]).
    FftCorrelation {
        /// Confidence threshold of the ternary classes, 0 < tau < 1.
        #[serde(default = "default_tau")]
        tau: f32,
    },
    /// Plain correlation of the log-odds grids over the registration window
    /// ([`LogOddsCorrelationLibrary`]).
    LogOddsCorrelation {},
    /// Cosine of normalised 2-D DFT magnitudes ([`DftMagnitudeLibrary`]).
    DftMagnitude {},
    /// Scan Context with a search over its centre ([`ScanContextTranslationLibrary`]).
    ScanContextTranslation(ScanContextTranslationParams),
}

fn default_tau() -> f32 {
    DEFAULT_TAU
}

impl RecognizerSpec {
    /// The method's `kind`, one of [`RECOGNIZER_KINDS`].
    pub fn kind(&self) -> &'static str {
        match self {
            RecognizerSpec::EvidenceGrid { .. } => RECOGNIZER_KINDS[0],
            RecognizerSpec::Elden(_) => RECOGNIZER_KINDS[1],
            RecognizerSpec::EldenNearest(_) => RECOGNIZER_KINDS[2],
            RecognizerSpec::ScanContext(_) => RECOGNIZER_KINDS[3],
            RecognizerSpec::FftCorrelation { .. } => RECOGNIZER_KINDS[4],
            RecognizerSpec::LogOddsCorrelation {} => RECOGNIZER_KINDS[5],
            RecognizerSpec::DftMagnitude {} => RECOGNIZER_KINDS[6],
            RecognizerSpec::ScanContextTranslation(_) => RECOGNIZER_KINDS[7],
        }
    }

    /// The rotation window of an evidence-grid method that names one (`rotation_window_deg`,
    /// step `rotation_step_deg` or 1°); `None` for every other method and for an evidence-grid
    /// method that leaves it to the study.
    pub fn rotations(&self) -> Option<RotationWindow> {
        match *self {
            RecognizerSpec::EvidenceGrid {
                rotation_window_deg: Some(window),
                rotation_step_deg,
                ..
            } => Some(RotationWindow::new(
                window,
                rotation_step_deg.unwrap_or(1.0),
            )),
            _ => None,
        }
    }

    /// Whether the method reads the cases' raw sonar readings (otherwise only their grids).
    pub fn needs_readings(&self) -> bool {
        matches!(
            self,
            RecognizerSpec::Elden(_) | RecognizerSpec::EldenNearest(_)
        )
    }

    /// Checks every parameter; the error names the parameter by its field name and gives the
    /// allowed range.
    pub fn validate(&self) -> Result<(), LearnerError> {
        match self {
            RecognizerSpec::EvidenceGrid {
                metric,
                tau,
                rotation_window_deg,
                rotation_step_deg,
            } => {
                Metric::new(*metric, *tau).validate()?;
                match (rotation_window_deg, rotation_step_deg, self.rotations()) {
                    (None, Some(step), _) => Err(invalid(
                        "rotation_step_deg",
                        step,
                        "absent unless rotation_window_deg is given",
                    )),
                    (_, _, Some(rotations)) => rotations.validate(),
                    _ => Ok(()),
                }
            }
            RecognizerSpec::Elden(p) => p.validate(),
            RecognizerSpec::EldenNearest(p) => p.validate(),
            RecognizerSpec::ScanContext(p) => p.validate(),
            RecognizerSpec::FftCorrelation { tau } => validate_tau(*tau),
            RecognizerSpec::LogOddsCorrelation {} | RecognizerSpec::DftMagnitude {} => Ok(()),
            RecognizerSpec::ScanContextTranslation(p) => p.validate(),
        }
    }

    /// An empty recogniser of this method. `window` is the registration window of the
    /// grid-registration methods (`evidence-grid`, `fft-correlation`,
    /// `log-odds-correlation`); the others ignore it.
    ///
    /// Errors when a parameter is out of range.
    pub fn build(
        &self,
        window: RegistrationWindow,
    ) -> Result<Box<dyn PlaceRecognizer>, LearnerError> {
        self.validate()?;
        Ok(match *self {
            RecognizerSpec::EvidenceGrid { metric, tau, .. } => {
                let library = PlaceLibrary::new(Metric::new(metric, tau), window)?;
                match self.rotations() {
                    Some(rotations) if !rotations.is_off() => {
                        Box::new(RotatingLibrary::new(library, rotations)?)
                    }
                    _ => Box::new(library),
                }
            }
            RecognizerSpec::Elden(p) => Box::new(EldenLibrary::new(p)?),
            RecognizerSpec::EldenNearest(p) => Box::new(EldenNearestLibrary::new(p)?),
            RecognizerSpec::ScanContext(p) => Box::new(ScanContextLibrary::new(p)?),
            RecognizerSpec::FftCorrelation { tau } => {
                Box::new(FftCorrelationLibrary::new(tau, window)?)
            }
            RecognizerSpec::LogOddsCorrelation {} => {
                Box::new(LogOddsCorrelationLibrary::new(window))
            }
            RecognizerSpec::DftMagnitude {} => Box::new(DftMagnitudeLibrary::new()),
            RecognizerSpec::ScanContextTranslation(p) => {
                Box::new(ScanContextTranslationLibrary::new(p)?)
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<RecognizerSpec, String> {
        toml::from_str(text).map_err(|e| e.to_string())
    }

    #[test]
    fn every_kind_parses_with_defaults_and_builds() {
        let window = RegistrationWindow::new(4, 4);
        for kind in RECOGNIZER_KINDS {
            let spec = parse(&format!("kind = {kind:?}")).unwrap();
            assert_eq!(spec.kind(), kind);
            spec.validate().unwrap();
            let built = spec.build(window).unwrap();
            assert_eq!(built.stored_cases(), 0);
            assert!(built.label().starts_with(kind), "{}", built.label());
        }
        assert_eq!(
            parse("kind = \"scan-context\"\nrings = 10\nsectors = 36").unwrap(),
            RecognizerSpec::ScanContext(ScanContextParams {
                rings: 10,
                sectors: 36,
                candidates: None,
                ..Default::default()
            })
        );
        // An absent `candidates` is no prefilter, so the method has pair scores.
        let spec = parse("kind = \"scan-context\"").unwrap();
        assert!(matches!(
            spec,
            RecognizerSpec::ScanContext(ScanContextParams {
                candidates: None,
                ..
            })
        ));
        let case = crate::baselines::SensedCase::new(
            placelearn_grid::EvidenceGrid::new(
                placelearn_grid::GridGeometry::default(),
                placelearn_grid::Point2::new(0.0, 0.0),
            )
            .unwrap(),
            Vec::new(),
        )
        .unwrap();
        let mut built = spec.build(window).unwrap();
        built.store("a", &case).unwrap();
        assert!(built.pair_scores(&case).is_some());
        let prefiltered = parse("kind = \"scan-context\"\ncandidates = 10").unwrap();
        let mut built = prefiltered.build(window).unwrap();
        built.store("a", &case).unwrap();
        assert!(built.pair_scores(&case).is_none());
        assert_eq!(
            parse("kind = \"evidence-grid\"\nmetric = \"moravec-blackwell\"").unwrap(),
            RecognizerSpec::EvidenceGrid {
                metric: MetricKind::MoravecBlackwell,
                tau: DEFAULT_TAU,
                rotation_window_deg: None,
                rotation_step_deg: None,
            }
        );
        let rotating = parse("kind = \"evidence-grid\"\nrotation_window_deg = 10").unwrap();
        assert_eq!(rotating.rotations(), Some(RotationWindow::new(10.0, 1.0)));
        rotating.validate().unwrap();
        assert!(rotating.build(window).unwrap().label().contains("rotation"));
        let off = parse("kind = \"evidence-grid\"\nrotation_window_deg = 0").unwrap();
        assert!(!off.build(window).unwrap().label().contains("rotation"));
    }

    #[test]
    fn unknown_kinds_and_fields_and_bad_values_are_refused() {
        let err = parse("kind = \"sift\"").unwrap_err();
        assert!(
            err.contains("sift") && err.contains("scan-context"),
            "{err}"
        );
        let err = parse("kind = \"elden\"\nbins = 16").unwrap_err();
        assert!(err.contains("bins"), "{err}");
        let err = parse("kind = \"fft-correlation\"\nsectors = 4").unwrap_err();
        assert!(err.contains("sectors"), "{err}");
        let err = parse("kind = \"log-odds-correlation\"\ntau = 0.5").unwrap_err();
        assert!(err.contains("tau"), "{err}");
        let err = parse("kind = \"scan-context-translation\"\ncandidates = 10").unwrap_err();
        assert!(err.contains("candidates"), "{err}");
        let bad = [
            ("kind = \"scan-context\"\nsectors = 30", "sectors"),
            ("kind = \"elden\"\nbearing_bins = 0", "bearing_bins"),
            (
                "kind = \"elden-nearest\"\nbearing_bins = 400",
                "bearing_bins",
            ),
            ("kind = \"fft-correlation\"\ntau = 1.0", "tau"),
            (
                "kind = \"scan-context-translation\"\nmax_offset_cells = 100",
                "max_offset_cells",
            ),
            (
                "kind = \"scan-context-translation\"\noffset_step_cells = 0",
                "offset_step_cells",
            ),
            (
                "kind = \"evidence-grid\"\nrotation_window_deg = 200",
                "rotation_window_deg",
            ),
            (
                "kind = \"evidence-grid\"\nrotation_window_deg = 5\nrotation_step_deg = 0",
                "rotation_step_deg",
            ),
            (
                "kind = \"evidence-grid\"\nrotation_step_deg = 2",
                "rotation_step_deg",
            ),
        ];
        for (text, key) in bad {
            let spec = parse(text).unwrap();
            let err = spec.validate().unwrap_err().to_string();
            assert!(err.contains(key), "{text}: {err}");
            assert!(spec.build(RegistrationWindow::new(1, 1)).is_err());
        }
    }
}
