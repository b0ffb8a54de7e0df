//! What a row of a study's results measures, with its name in CSV files and in words.

use serde::{Deserialize, Serialize};

/// Upper edges of the bins of the distance from a test grid's position to the nearest stored case
/// of its own place, metres; the last bin is open.
pub const NEAREST_BIN_EDGES_M: [f64; 4] = [0.5, 1.0, 1.5, 2.0];

/// Number of distance bins.
pub const NEAREST_BINS: usize = NEAREST_BIN_EDGES_M.len() + 1;

/// Name prefix of [`Measure::AccuracyPlace`].
const ACCURACY_PLACE: &str = "accuracy_place_";
/// Name prefix of [`Measure::LooAccuracyPlace`].
const LOO_ACCURACY_PLACE: &str = "loo_accuracy_place_";

/// The measure of a result row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum Measure {
    /// Fraction of test grids recognised as their true place.
    Accuracy,
    /// Distance between the true and the estimated position, metres, over every test grid.
    PositionErrorM,
    /// The same over the test grids recognised as their true place only.
    PositionErrorCorrectM,
    /// The same over the test grids recognised as another place only.
    PositionErrorWrongM,
    /// Position error when the test grid is registered against its true place's stored cases
    /// only (defined once one of them is stored).
    PositionErrorTruePlaceM,
    /// Error of the estimated heading correction, degrees, over the test grids recognised as
    /// their true place: `|θ̂ − (e_case − e_test)|` (wrapped to `[0, 180]`), where θ̂ is the
    /// rotation of the winning registration (0 when no rotation is searched) and `e_case`,
    /// `e_test` are the compass errors the winning case's and the test grid's grids were built
    /// with. Recorded only in studies where some condition has a heading to estimate (compass
    /// error or a rotation search); elsewhere it is exactly 0 and the CSV has no rows of it.
    HeadingErrorDeg,
    /// Coverage (studies with `protocol.coverage`): the distance from a test grid's position to
    /// the nearest stored case of its own place, metres, averaged over the test grids whose
    /// place has a stored case.
    CoverageM,
    /// Confusers (studies with `protocol.coverage`): the registration score of the best stored
    /// case of the test grid's own place minus that of the best case of any other place (the
    /// match score M; positive: recognised), averaged over the test grids with both.
    Margin,
    /// Per-run accuracy averaged over the whole curve (1 … n_train stored cases): the normalised
    /// area under the learning curve. One row per condition, at the largest n_train.
    AccuracyArea,
    /// Accuracy after the last stored case of the test grids whose nearest stored case of their
    /// own place lies in distance bin `b` (see [`NEAREST_BIN_EDGES_M`]).
    AccuracyNearest(u8),
    /// Mean area of the places of a dataset's runs, square metres (studies with
    /// `protocol.coverage`): with the cases per place, the coverage density. One row per
    /// condition and dataset, at the largest n_train; `n` is the number of places.
    PlaceAreaM2,
    /// How distinct a dataset's places are, from its grids alone (studies with
    /// `protocol.coverage`): every grid of the dataset recognised among all its other grids by
    /// the one recognition rule (leave-one-out nearest neighbour), the fraction recognised as
    /// their own place averaged over the places. One row per condition and dataset, at the
    /// largest n_train; `n` is the number of places.
    LooAccuracy,
    /// Accuracy after the last stored case of the test grids of one place (studies with
    /// `protocol.coverage`): the place's index among the dataset's places, from 0. Per dataset
    /// only (never pooled: the index names different places in different datasets).
    AccuracyPlace(u16),
    /// [`Measure::LooAccuracy`] of one place: the fraction of its grids recognised as their own
    /// place among all the dataset's other grids. Per dataset only, like
    /// [`Measure::AccuracyPlace`].
    LooAccuracyPlace(u16),
    /// Unsupervised learning: number of places learned on the first tour.
    PlacesFound,
    /// Unsupervised learning: number of true places the first tour visited.
    TruePlaces,
    /// Unsupervised learning: purity of the learned places against the true ones.
    Purity,
    /// Unsupervised learning: adjusted Rand index of the learned places against the true ones.
    AdjustedRand,
    /// Unsupervised learning: the same with expectations.
    AdjustedRandExpected,
    /// Unsupervised learning: accuracy on a second tour, each learned place read as its
    /// majority true place.
    SecondTourAccuracy,
    /// Unsupervised learning: registrations per stop without expectations.
    RegistrationsPerStop,
    /// Unsupervised learning: registrations per stop with expectations.
    RegistrationsPerStopExpected,
    /// Unsupervised learning: shifts searched per stop without expectations.
    ShiftsPerStop,
    /// Unsupervised learning: shifts searched per stop with expectations.
    ShiftsPerStopExpected,
    /// Recent places as context (`kind = "tour-context"`, with context): the pseudo-count of
    /// the moves between places, fitted on the first tour (docs/DECISIONS.md §15).
    ContextPseudoCount,
    /// Recent places as context: the temperature of the softmax of the places' best scores,
    /// fitted on the first tour, in score units.
    ContextTemperature,
    /// Recent places as context: the fraction of the second tour's moves between places that
    /// the first tour made too (how much of the test tour the learned moves can predict).
    ContextMovesSeen,
}

impl Measure {
    /// The measures of every training count of a learning curve, in CSV order.
    pub const CURVE: [Measure; 8] = [
        Measure::Accuracy,
        Measure::PositionErrorM,
        Measure::PositionErrorCorrectM,
        Measure::PositionErrorWrongM,
        Measure::PositionErrorTruePlaceM,
        Measure::HeadingErrorDeg,
        Measure::CoverageM,
        Measure::Margin,
    ];

    /// The measures of a study of `kind = "unsupervised"`, in CSV order.
    pub const UNSUPERVISED: [Measure; 10] = [
        Measure::PlacesFound,
        Measure::TruePlaces,
        Measure::Purity,
        Measure::AdjustedRand,
        Measure::AdjustedRandExpected,
        Measure::SecondTourAccuracy,
        Measure::RegistrationsPerStop,
        Measure::RegistrationsPerStopExpected,
        Measure::ShiftsPerStop,
        Measure::ShiftsPerStopExpected,
    ];

    /// The measures of a study of `kind = "tour-context"`, in CSV order: accuracy on the second
    /// tour, then (with context only) the fitted pseudo-count and temperature, and the fraction
    /// of the second tour's moves the first made.
    pub const TOUR_CONTEXT: [Measure; 4] = [
        Measure::Accuracy,
        Measure::ContextPseudoCount,
        Measure::ContextTemperature,
        Measure::ContextMovesSeen,
    ];

    /// Every measure but the per-place ones ([`Measure::AccuracyPlace`],
    /// [`Measure::LooAccuracyPlace`]), which [`Measure::from_name`] reads by their prefix.
    pub fn all() -> impl Iterator<Item = Measure> {
        Self::CURVE
            .into_iter()
            .chain([Measure::AccuracyArea])
            .chain((0..NEAREST_BINS as u8).map(Measure::AccuracyNearest))
            .chain(Self::UNSUPERVISED)
            .chain([Measure::PlaceAreaM2, Measure::LooAccuracy])
            .chain([
                Measure::ContextPseudoCount,
                Measure::ContextTemperature,
                Measure::ContextMovesSeen,
            ])
    }

    /// The name used in CSV and experiment files.
    pub fn name(self) -> String {
        match self {
            Measure::Accuracy => "accuracy".into(),
            Measure::PositionErrorM => "position_error_m".into(),
            Measure::PositionErrorCorrectM => "position_error_correct_m".into(),
            Measure::PositionErrorWrongM => "position_error_wrong_m".into(),
            Measure::PositionErrorTruePlaceM => "position_error_true_place_m".into(),
            Measure::HeadingErrorDeg => "heading_error_deg".into(),
            Measure::AccuracyArea => "accuracy_area".into(),
            Measure::CoverageM => "coverage_m".into(),
            Measure::Margin => "margin".into(),
            Measure::PlaceAreaM2 => "place_area_m2".into(),
            Measure::LooAccuracy => "loo_accuracy".into(),
            Measure::AccuracyPlace(p) => format!("{ACCURACY_PLACE}{p}"),
            Measure::LooAccuracyPlace(p) => format!("{LOO_ACCURACY_PLACE}{p}"),
            Measure::AccuracyNearest(b) => {
                let (lo, hi) = nearest_bin(b as usize);
                match hi {
                    Some(hi) => format!("accuracy_nearest_{lo:.1}_{hi:.1}m"),
                    None => format!("accuracy_nearest_{lo:.1}m_up"),
                }
            }
            Measure::PlacesFound => "places_found".into(),
            Measure::TruePlaces => "true_places".into(),
            Measure::Purity => "purity".into(),
            Measure::AdjustedRand => "ari".into(),
            Measure::AdjustedRandExpected => "ari_expected".into(),
            Measure::SecondTourAccuracy => "second_tour_accuracy".into(),
            Measure::RegistrationsPerStop => "registrations_per_stop".into(),
            Measure::RegistrationsPerStopExpected => "registrations_per_stop_expected".into(),
            Measure::ShiftsPerStop => "shifts_per_stop".into(),
            Measure::ShiftsPerStopExpected => "shifts_per_stop_expected".into(),
            Measure::ContextPseudoCount => "context_pseudo_count".into(),
            Measure::ContextTemperature => "context_temperature".into(),
            Measure::ContextMovesSeen => "context_moves_seen".into(),
        }
    }

    /// The measure called `name` in CSV and experiment files.
    pub fn from_name(name: &str) -> Option<Self> {
        let place = |prefix: &str| {
            let index = name.strip_prefix(prefix)?;
            // Only the canonical spelling, so that names round-trip.
            let p: u16 = index.parse().ok()?;
            (p.to_string() == index).then_some(p)
        };
        if let Some(p) = place(LOO_ACCURACY_PLACE) {
            return Some(Measure::LooAccuracyPlace(p));
        }
        if let Some(p) = place(ACCURACY_PLACE) {
            return Some(Measure::AccuracyPlace(p));
        }
        Self::all().find(|m| m.name() == name)
    }

    /// True for the measures of one place of a dataset, which are never pooled over datasets.
    pub fn is_per_place(self) -> bool {
        matches!(
            self,
            Measure::AccuracyPlace(_) | Measure::LooAccuracyPlace(_)
        )
    }

    /// True for the position-error measures (metres).
    pub fn is_position_error(self) -> bool {
        matches!(
            self,
            Measure::PositionErrorM
                | Measure::PositionErrorCorrectM
                | Measure::PositionErrorWrongM
                | Measure::PositionErrorTruePlaceM
        )
    }

    /// True for the measures drawn on a 0–1 axis (accuracies, purity, the adjusted Rand index);
    /// false for distances, angles and counts, whose axis fits the data.
    pub fn is_fraction(self) -> bool {
        matches!(
            self,
            Measure::Accuracy
                | Measure::AccuracyArea
                | Measure::AccuracyNearest(_)
                | Measure::LooAccuracy
                | Measure::AccuracyPlace(_)
                | Measure::LooAccuracyPlace(_)
                | Measure::Purity
                | Measure::AdjustedRand
                | Measure::AdjustedRandExpected
                | Measure::SecondTourAccuracy
                | Measure::ContextMovesSeen
        )
    }

    /// A legend entry for the measure among others of its kind.
    pub fn words(self) -> String {
        match self {
            Measure::Accuracy => "recognition accuracy".into(),
            Measure::PositionErrorM => "all test grids".into(),
            Measure::PositionErrorCorrectM => "correctly recognised".into(),
            Measure::PositionErrorWrongM => "wrongly recognised".into(),
            Measure::PositionErrorTruePlaceM => "registered against the true place only".into(),
            Measure::HeadingErrorDeg => "heading error of correct recognitions".into(),
            Measure::AccuracyArea => "mean accuracy over the curve".into(),
            Measure::CoverageM => "distance to the nearest same-place case".into(),
            Measure::Margin => "score margin of the true place over the best other".into(),
            Measure::PlaceAreaM2 => "mean area of a place".into(),
            Measure::LooAccuracy => "leave-one-out accuracy of the grids (distinctiveness)".into(),
            Measure::AccuracyPlace(p) => format!("accuracy of place {p} after the last case"),
            Measure::LooAccuracyPlace(p) => format!("leave-one-out accuracy of place {p}"),
            Measure::AccuracyNearest(b) => match nearest_bin(b as usize) {
                (lo, Some(hi)) => format!("nearest same-place case {lo}–{hi} m away"),
                (lo, None) => format!("nearest same-place case ≥ {lo} m away"),
            },
            Measure::PlacesFound => "places found".into(),
            Measure::TruePlaces => "true places".into(),
            Measure::Purity => "purity".into(),
            Measure::AdjustedRand => "adjusted Rand index".into(),
            Measure::AdjustedRandExpected => "adjusted Rand index, with expectations".into(),
            Measure::SecondTourAccuracy => "accuracy on a second tour".into(),
            Measure::RegistrationsPerStop => "registrations per stop".into(),
            Measure::RegistrationsPerStopExpected => {
                "registrations per stop, with expectations".into()
            }
            Measure::ShiftsPerStop => "shifts searched per stop".into(),
            Measure::ShiftsPerStopExpected => "shifts searched per stop, with expectations".into(),
            Measure::ContextPseudoCount => "fitted pseudo-count of the moves".into(),
            Measure::ContextTemperature => "fitted temperature of the scores".into(),
            Measure::ContextMovesSeen => "second tour's moves the first made".into(),
        }
    }
}

/// The distance range `[lo, hi)` of bin `b`, metres (`hi = None` for the last, open bin).
pub fn nearest_bin(b: usize) -> (f64, Option<f64>) {
    let lo = if b == 0 {
        0.0
    } else {
        NEAREST_BIN_EDGES_M[b - 1]
    };
    (lo, NEAREST_BIN_EDGES_M.get(b).copied())
}

/// The bin of a distance in metres.
pub fn nearest_bin_of(distance_m: f64) -> usize {
    NEAREST_BIN_EDGES_M
        .iter()
        .position(|&edge| distance_m < edge)
        .unwrap_or(NEAREST_BIN_EDGES_M.len())
}

impl TryFrom<String> for Measure {
    type Error = String;
    fn try_from(name: String) -> Result<Self, String> {
        Measure::from_name(&name).ok_or_else(|| {
            format!(
                "unknown measure {name:?}; known measures: {}",
                Measure::all()
                    .map(Measure::name)
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
    }
}

impl From<Measure> for String {
    fn from(m: Measure) -> String {
        m.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_bins_cover_the_line() {
        for m in Measure::all() {
            assert_eq!(Measure::from_name(&m.name()), Some(m), "{}", m.name());
        }
        assert_eq!(
            Measure::AccuracyNearest(0).name(),
            "accuracy_nearest_0.0_0.5m"
        );
        assert_eq!(
            Measure::AccuracyNearest(4).name(),
            "accuracy_nearest_2.0m_up"
        );
        assert_eq!(nearest_bin_of(0.0), 0);
        assert_eq!(nearest_bin_of(0.5), 1);
        assert_eq!(nearest_bin_of(7.0), 4);
        assert!(Measure::try_from("speed".to_string()).is_err());
        for m in [Measure::AccuracyPlace(0), Measure::LooAccuracyPlace(63)] {
            assert_eq!(Measure::from_name(&m.name()), Some(m));
            assert!(m.is_per_place() && m.is_fraction());
        }
        assert_eq!(Measure::LooAccuracyPlace(7).name(), "loo_accuracy_place_7");
        for bad in [
            "accuracy_place_",
            "accuracy_place_07",
            "accuracy_place_-1",
            "accuracy_place_x",
        ] {
            assert_eq!(Measure::from_name(bad), None, "{bad}");
        }
    }
}
