//! The metric choice as configuration, dispatching each registration to its fast path.

use crate::cell_match::CellMatch;
use crate::error::LearnerError;
use crate::fast_moravec_blackwell::{
    MbGrid, register_moravec_blackwell, register_moravec_blackwell_pair,
};
use crate::fast_ternary::TernaryGrid;
use crate::mb_log_base::{MbLogBase, register_moravec_blackwell_base_pair};
use crate::moravec_blackwell::MoravecBlackwellMatch;
use crate::registration::{Registration, RegistrationWindow};
use crate::ternary::{DEFAULT_TAU, TernaryMatch, validate_tau};
use crate::ternary_search::{register_ternary, register_ternary_above, register_ternary_pair};
use placelearn_grid::{EvidenceGrid, GridGeometry};

/// Which cell match scores a pair of grids: the paper's ternary F or, for comparison, the
/// Moravec/Blackwell match.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Metric {
    /// The paper's ternary match F with confidence threshold `tau` ∈ (0, 1).
    Ternary {
        /// Confidence threshold on the certainty `2p − 1`.
        tau: f32,
    },
    /// Moravec & Blackwell's match, for comparison (base-2 logarithm).
    MoravecBlackwell,
    /// Moravec & Blackwell's match with the logarithm in another base (see
    /// [`crate::mb_log_base`]); base 2 is [`Metric::MoravecBlackwell`].
    MoravecBlackwellBase {
        /// The base of the logarithm.
        base: MbLogBase,
    },
}

impl Default for Metric {
    /// The ternary match with τ = 2/3.
    fn default() -> Self {
        Metric::Ternary { tau: DEFAULT_TAU }
    }
}

/// Which cell match, without its parameters: in files `"ternary"` or `"moravec-blackwell"`
/// (the settings key `learner.metric`, a baseline method's `metric`).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum MetricKind {
    /// The paper's ternary F.
    #[default]
    Ternary,
    /// Moravec & Blackwell's log match.
    MoravecBlackwell,
}

/// A grid prepared once for registration under one [`Metric`].
#[derive(Debug, Clone, PartialEq)]
pub enum PreparedGrid {
    /// Bit planes for the ternary match.
    Ternary(TernaryGrid),
    /// Certainties for the Moravec/Blackwell match.
    MoravecBlackwell(MbGrid),
}

impl PreparedGrid {
    /// Bytes held on the heap by the prepared grid.
    pub fn heap_bytes(&self) -> usize {
        match self {
            PreparedGrid::Ternary(t) => t.heap_bytes(),
            PreparedGrid::MoravecBlackwell(m) => m.heap_bytes(),
        }
    }

    /// The geometry of the grid it was prepared from.
    pub fn geometry(&self) -> &GridGeometry {
        match self {
            PreparedGrid::Ternary(t) => t.geometry(),
            PreparedGrid::MoravecBlackwell(m) => m.geometry(),
        }
    }
}

impl Metric {
    /// The metric of `kind`; `tau` is the ternary match's threshold (ignored otherwise).
    pub fn new(kind: MetricKind, tau: f32) -> Self {
        Self::with_log_base(kind, tau, MbLogBase::Two)
    }

    /// [`Metric::new`] with the Moravec/Blackwell logarithm in `base` (ignored for the ternary
    /// match; base 2 gives [`Metric::MoravecBlackwell`]).
    pub fn with_log_base(kind: MetricKind, tau: f32, base: MbLogBase) -> Self {
        match (kind, base) {
            (MetricKind::Ternary, _) => Metric::Ternary { tau },
            (MetricKind::MoravecBlackwell, MbLogBase::Two) => Metric::MoravecBlackwell,
            (MetricKind::MoravecBlackwell, base) => Metric::MoravecBlackwellBase { base },
        }
    }

    /// Its kind.
    pub fn kind(&self) -> MetricKind {
        match self {
            Metric::Ternary { .. } => MetricKind::Ternary,
            Metric::MoravecBlackwell | Metric::MoravecBlackwellBase { .. } => {
                MetricKind::MoravecBlackwell
            }
        }
    }

    /// Checks the parameters (`learner.tau` in (0, 1)).
    pub fn validate(&self) -> Result<(), LearnerError> {
        match self {
            Metric::Ternary { tau } => validate_tau(*tau),
            Metric::MoravecBlackwell | Metric::MoravecBlackwellBase { .. } => Ok(()),
        }
    }

    /// The cell match itself, for [`register_naive`](crate::register_naive).
    pub fn cell_match(&self) -> Box<dyn CellMatch> {
        match *self {
            Metric::Ternary { tau } => Box::new(TernaryMatch { tau }),
            Metric::MoravecBlackwell => Box::new(MoravecBlackwellMatch),
            Metric::MoravecBlackwellBase { base } => Box::new(LiteralBase(base)),
        }
    }

    /// Prepares a grid once so that it can be registered against many others.
    ///
    /// Never fails; an out-of-range `tau` is reported by [`Metric::validate`] and by
    /// [`Metric::register`].
    pub fn prepare(&self, grid: &EvidenceGrid) -> PreparedGrid {
        match *self {
            Metric::Ternary { tau } => PreparedGrid::Ternary(TernaryGrid::build(grid, tau)),
            Metric::MoravecBlackwell | Metric::MoravecBlackwellBase { .. } => {
                PreparedGrid::MoravecBlackwell(MbGrid::new(grid))
            }
        }
    }

    /// Registers two grids prepared by this metric with its fast path: the same result as
    /// [`register_naive`](crate::register_naive) with this metric's cell match.
    ///
    /// Errors when the metric is invalid, when the grids were prepared for another metric (or
    /// another `tau`), or when their geometries differ.
    pub fn register(
        &self,
        short: &PreparedGrid,
        stored: &PreparedGrid,
        window: RegistrationWindow,
    ) -> Result<Registration, LearnerError> {
        self.validate()?;
        match (self, short, stored) {
            (Metric::Ternary { tau }, PreparedGrid::Ternary(a), PreparedGrid::Ternary(b))
                if a.tau().to_bits() == tau.to_bits() && b.tau().to_bits() == tau.to_bits() =>
            {
                register_ternary(a, b, window)
            }
            (
                Metric::MoravecBlackwell,
                PreparedGrid::MoravecBlackwell(a),
                PreparedGrid::MoravecBlackwell(b),
            ) => register_moravec_blackwell(a, b, window),
            (
                Metric::MoravecBlackwellBase { base },
                PreparedGrid::MoravecBlackwell(a),
                PreparedGrid::MoravecBlackwell(b),
            ) => register_moravec_blackwell_base_pair(a, b, window, *base).map(|(ab, _)| ab),
            _ => Err(self.mismatch(short, stored)),
        }
    }

    /// Registers two grids prepared by this metric both ways with one search:
    /// `(self.register(a, b, window), self.register(b, a, window))`, exactly, for about the cost
    /// of one (see [`register_ternary_pair`] and [`register_moravec_blackwell_pair`]).
    ///
    /// Errors as [`Metric::register`].
    pub fn register_pair(
        &self,
        a: &PreparedGrid,
        b: &PreparedGrid,
        window: RegistrationWindow,
    ) -> Result<(Registration, Registration), LearnerError> {
        self.validate()?;
        match (self, a, b) {
            (Metric::Ternary { tau }, PreparedGrid::Ternary(x), PreparedGrid::Ternary(y))
                if x.tau().to_bits() == tau.to_bits() && y.tau().to_bits() == tau.to_bits() =>
            {
                register_ternary_pair(x, y, window)
            }
            (
                Metric::MoravecBlackwell,
                PreparedGrid::MoravecBlackwell(x),
                PreparedGrid::MoravecBlackwell(y),
            ) => register_moravec_blackwell_pair(x, y, window),
            (
                Metric::MoravecBlackwellBase { base },
                PreparedGrid::MoravecBlackwell(x),
                PreparedGrid::MoravecBlackwell(y),
            ) => register_moravec_blackwell_base_pair(x, y, window, *base),
            _ => Err(self.mismatch(a, b)),
        }
    }

    /// Whether [`Metric::register_above`] stops early when a registration cannot beat its floor
    /// (the ternary match); otherwise it registers in full and compares.
    pub fn stops_early_below_a_floor(&self) -> bool {
        matches!(self, Metric::Ternary { .. })
    }

    /// [`Metric::register`] of `(short, stored)` when its score is more than `floor`, and
    /// `None` when it is at most `floor`: exactly the registration whenever it is returned.
    /// Under the ternary match a search that cannot beat the floor stops early
    /// ([`register_ternary_above`](crate::register_ternary_above)), most often after the
    /// top-level sets of shifts ([`Metric::stops_early_below_a_floor`]); under Moravec/Blackwell
    /// the full registration is compared.
    ///
    /// Errors as [`Metric::register`].
    pub fn register_above(
        &self,
        short: &PreparedGrid,
        stored: &PreparedGrid,
        window: RegistrationWindow,
        floor: f64,
    ) -> Result<Option<Registration>, LearnerError> {
        self.validate()?;
        match (self, short, stored) {
            (Metric::Ternary { tau }, PreparedGrid::Ternary(a), PreparedGrid::Ternary(b))
                if a.tau().to_bits() == tau.to_bits() && b.tau().to_bits() == tau.to_bits() =>
            {
                register_ternary_above(a, b, window, floor)
            }
            _ => Ok(self
                .register(short, stored, window)?
                .into_option_above(floor)),
        }
    }

    /// True when `grid` was prepared by this metric (the right kind, and the same `tau`).
    pub(crate) fn prepared_for(&self, grid: &PreparedGrid) -> bool {
        match (self, grid) {
            (Metric::Ternary { tau }, PreparedGrid::Ternary(t)) => {
                t.tau().to_bits() == tau.to_bits()
            }
            (
                Metric::MoravecBlackwell | Metric::MoravecBlackwellBase { .. },
                PreparedGrid::MoravecBlackwell(_),
            ) => true,
            _ => false,
        }
    }

    /// The error for grids prepared otherwise than this metric prepares them.
    pub(crate) fn mismatch(&self, short: &PreparedGrid, stored: &PreparedGrid) -> LearnerError {
        LearnerError::MetricMismatch(format!(
            "grids prepared as {} and {} registered with {}",
            describe(short),
            describe(stored),
            self.label()
        ))
    }

    /// Prepares both grids and registers them (for one-off pairs).
    pub fn register_grids(
        &self,
        short: &EvidenceGrid,
        stored: &EvidenceGrid,
        window: RegistrationWindow,
    ) -> Result<Registration, LearnerError> {
        self.register(&self.prepare(short), &self.prepare(stored), window)
    }

    /// A label for reports: `ternary(tau=0.667)` or `moravec-blackwell`.
    pub fn label(&self) -> String {
        match self {
            Metric::Ternary { tau } => format!("ternary(tau={tau})"),
            Metric::MoravecBlackwell => "moravec-blackwell".into(),
            Metric::MoravecBlackwellBase { base } => {
                format!("moravec-blackwell(log base {})", base.label())
            }
        }
    }
}

/// The literal per-cell term `log_b[S·L + (1−S)(1−L)] + 1` (the naive loop's cell match; the
/// registrations use [`MbLogBase::score`], equal to rounding).
#[derive(Debug, Clone, Copy)]
struct LiteralBase(MbLogBase);

impl CellMatch for LiteralBase {
    fn name(&self) -> &'static str {
        "moravec-blackwell"
    }

    fn cell_score(&self, short_log_odds: f32, stored_log_odds: f32) -> f64 {
        let s2 = MoravecBlackwellMatch.cell_score(short_log_odds, stored_log_odds);
        self.0.score(s2, 1)
    }
}

fn describe(p: &PreparedGrid) -> String {
    match p {
        PreparedGrid::Ternary(t) => format!("ternary(tau={})", t.tau()),
        PreparedGrid::MoravecBlackwell(_) => "moravec-blackwell".into(),
    }
}

impl CellMatch for Metric {
    fn name(&self) -> &'static str {
        match self {
            Metric::Ternary { .. } => "ternary",
            Metric::MoravecBlackwell | Metric::MoravecBlackwellBase { .. } => "moravec-blackwell",
        }
    }

    fn cell_score(&self, short_log_odds: f32, stored_log_odds: f32) -> f64 {
        match *self {
            Metric::Ternary { tau } => {
                TernaryMatch { tau }.cell_score(short_log_odds, stored_log_odds)
            }
            Metric::MoravecBlackwell => {
                MoravecBlackwellMatch.cell_score(short_log_odds, stored_log_odds)
            }
            Metric::MoravecBlackwellBase { base } => {
                LiteralBase(base).cell_score(short_log_odds, stored_log_odds)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use placelearn_grid::Point2;

    #[test]
    fn mismatched_preparations_are_refused() {
        let g = EvidenceGrid::new(GridGeometry::default(), Point2::new(0.0, 0.0)).unwrap();
        let w = RegistrationWindow::new(1, 1);
        let t = Metric::default();
        let mb = Metric::MoravecBlackwell;
        let err = t.register(&t.prepare(&g), &mb.prepare(&g), w).unwrap_err();
        assert!(matches!(err, LearnerError::MetricMismatch(_)), "{err}");
        let err = mb
            .register_pair(&t.prepare(&g), &t.prepare(&g), w)
            .unwrap_err();
        assert!(matches!(err, LearnerError::MetricMismatch(_)), "{err}");
        assert!(t.register_pair(&t.prepare(&g), &t.prepare(&g), w).is_ok());
        let other = Metric::Ternary { tau: 0.5 };
        assert!(
            t.register(&other.prepare(&g), &other.prepare(&g), w)
                .is_err()
        );
        let bad = Metric::Ternary { tau: 1.5 };
        let err = bad
            .register(&bad.prepare(&g), &bad.prepare(&g), w)
            .unwrap_err();
        assert!(err.to_string().contains("invalid tau"), "{err}");
        assert!(t.register(&t.prepare(&g), &t.prepare(&g), w).is_ok());
    }
}
