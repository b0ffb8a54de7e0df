//! The raw-readings variant of the ELDEN-style method: no averaging, every case is kept, and a
//! new case takes the place of the stored case nearest to it on the per-bin ranges.
//!
//! The distance is the root-mean-square difference of the two [`BearingProfile`]s over the bins
//! both have, metres; the score is its negative (higher is better, 0 is identical). Ties go to
//! the case stored first. The retrieved case's position is the position estimate (no
//! refinement: the readings are not registered).

use crate::baselines::bearing_profile::{BearingProfile, check_same_bins, validate_bearing_bins};
use crate::baselines::elden::DEFAULT_BEARING_BINS;
use crate::baselines::recognizer::{
    PairScore, PlaceGuess, PlaceRecognizer, SensedCase, best_index, check_place,
};
use crate::error::LearnerError;
use placelearn_grid::Point2;
use serde::{Deserialize, Serialize};

/// Parameters of the nearest-case variant. In files: `bearing_bins` (1 to 360).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EldenNearestParams {
    /// Compass bins over 360°, bin 0 centred on east.
    pub bearing_bins: usize,
}

impl Default for EldenNearestParams {
    fn default() -> Self {
        Self {
            bearing_bins: DEFAULT_BEARING_BINS,
        }
    }
}

impl EldenNearestParams {
    /// Checks `bearing_bins` (1 to 360).
    pub fn validate(&self) -> Result<(), LearnerError> {
        validate_bearing_bins(self.bearing_bins)
    }
}

/// Nearest stored case on raw per-bin ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct EldenNearestLibrary {
    params: EldenNearestParams,
    cases: Vec<(String, Point2, BearingProfile)>,
}

impl EldenNearestLibrary {
    /// An empty library. Errors when the parameters are out of range.
    pub fn new(params: EldenNearestParams) -> Result<Self, LearnerError> {
        params.validate()?;
        Ok(Self {
            params,
            cases: Vec::new(),
        })
    }

    /// Learns one case given as a profile, at `position`.
    pub fn store_profile(
        &mut self,
        place: &str,
        position: Point2,
        profile: BearingProfile,
    ) -> Result<(), LearnerError> {
        check_place(place)?;
        check_same_bins(profile.bins(), self.params.bearing_bins)?;
        self.cases.push((place.to_owned(), position, profile));
        Ok(())
    }

    /// The nearest stored case to a profile.
    ///
    /// Errors when the library is empty or no stored case shares a bin with the profile.
    pub fn recognize_profile(&self, profile: &BearingProfile) -> Result<PlaceGuess, LearnerError> {
        if self.cases.is_empty() {
            return Err(LearnerError::EmptyLibrary);
        }
        let scores = self.scores(profile)?;
        let best = best_index(scores.iter().copied()).ok_or(LearnerError::NoComparableCase)?;
        let (place, position, _) = &self.cases[best];
        Ok(PlaceGuess {
            place: place.clone(),
            score: scores[best],
            case_index: Some(best),
            estimated_position: Some(*position),
        })
    }
}

impl EldenNearestLibrary {
    /// `−RMS distance` of `profile` to every stored case, `NaN` where no bin is shared.
    fn scores(&self, profile: &BearingProfile) -> Result<Vec<f64>, LearnerError> {
        self.cases
            .iter()
            .map(|(_, _, stored)| {
                Ok(profile
                    .rms_distance_m(stored)?
                    .map_or(f64::NAN, |distance| -distance))
            })
            .collect()
    }
}

impl PlaceRecognizer for EldenNearestLibrary {
    fn label(&self) -> String {
        format!("elden-nearest(bearing_bins={})", self.params.bearing_bins)
    }

    fn store(&mut self, place: &str, case: &SensedCase) -> Result<(), LearnerError> {
        let profile = BearingProfile::from_readings(case.readings(), self.params.bearing_bins)?;
        self.store_profile(place, case.position(), profile)
    }

    fn recognize(&self, case: &SensedCase) -> Result<PlaceGuess, LearnerError> {
        if self.cases.is_empty() {
            return Err(LearnerError::EmptyLibrary);
        }
        let profile = BearingProfile::from_readings(case.readings(), self.params.bearing_bins)?;
        self.recognize_profile(&profile)
    }

    fn stored_cases(&self) -> usize {
        self.cases.len()
    }

    /// `−RMS distance` against every case (`NaN` where no bin is shared), with its position.
    fn pair_scores(&self, case: &SensedCase) -> Option<Result<Vec<PairScore>, LearnerError>> {
        let scores = || {
            let profile = BearingProfile::from_readings(case.readings(), self.params.bearing_bins)?;
            Ok(self
                .scores(&profile)?
                .into_iter()
                .zip(&self.cases)
                .map(|(score, (_, position, _))| PairScore {
                    score,
                    estimated_position: Some(*position),
                })
                .collect())
        };
        Some(scores())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_profile_wins_and_ties_go_to_the_first() {
        let p = |v: [Option<f64>; 3]| BearingProfile::from_ranges(v.to_vec()).unwrap();
        let mut lib = EldenNearestLibrary::new(EldenNearestParams { bearing_bins: 3 }).unwrap();
        let at = Point2::new(1.0, 2.0);
        lib.store_profile("a", at, p([Some(1.0), Some(1.0), Some(1.0)]))
            .unwrap();
        lib.store_profile("b", at, p([Some(3.0), Some(3.0), Some(3.0)]))
            .unwrap();
        lib.store_profile("c", at, p([Some(3.0), Some(3.0), Some(3.0)]))
            .unwrap();
        let guess = lib
            .recognize_profile(&p([Some(2.9), Some(3.0), None]))
            .unwrap();
        assert_eq!((guess.place.as_str(), guess.case_index), ("b", Some(1)));
        assert!((guess.score + (0.01f64 / 2.0).sqrt()).abs() < 1e-12);
        assert_eq!(guess.estimated_position, Some(at));
        let lone = EldenNearestLibrary {
            cases: vec![("a".into(), at, p([None, None, Some(1.0)]))],
            ..lib.clone()
        };
        assert_eq!(
            lone.recognize_profile(&p([Some(1.0), None, None]))
                .unwrap_err(),
            LearnerError::NoComparableCase
        );
    }
}
