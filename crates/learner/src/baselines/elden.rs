//! ELDEN-style place recognition (Yamauchi & Beer 1994, as Langley & Pfleger describe it):
//! "means and variances of direct sensor readings ... passing each attribute's value through
//! Gaussian functions associated with each place, then selecting the competitor with the
//! highest sum".
//!
//! The attributes are the per-bearing-bin ranges of a [`BearingProfile`] (compass bins in the
//! world frame, the median of a case's readings in each). Each place keeps, per bin, the count,
//! mean and variance of the values of its stored cases, updated one case at a time by Welford's
//! algorithm — instance averaging, as ELDEN learns (supervised here: the label names the place,
//! where ELDEN also decided when to open a new place). A new case's score against a place is
//!
//! `Σ_b exp(−(x_b − μ_b)² / (2 σ_b²))`, `σ_b² = max(s_b², min_std_m²)`,
//!
//! over the bins where both the case and the place have a value, with `s_b²` the place's sample
//! variance (`n − 1` in the denominator; taken as 0 for a single value). Each Gaussian peaks at
//! 1, so a score lies in `[0, bins]`; the highest-scoring place wins, ties to the place stored
//! first. The floor `min_std_m` keeps a place seen once (variance 0) or seen from one spot from
//! matching only its exact readings; its default, 0.25 m, is the spread of a single reading at
//! the paper's noise level 0.15 (uniform ±15 %, standard deviation 0.15/√3 ≈ 8.7 % of the range)
//! at about 3 m, a typical range in the office rooms. The method places the robot nowhere, so
//! its guesses carry no position estimate. ELDEN's other attributes — the dead-reckoned
//! position and the links to recently visited places — are left out: the study's cases come
//! without odometry or a route, for every method alike.

use crate::baselines::bearing_profile::{BearingProfile, check_same_bins, validate_bearing_bins};
use crate::baselines::recognizer::{
    PlaceGuess, PlaceRecognizer, SensedCase, best_index, check_place,
};
use crate::error::{LearnerError, invalid};
use serde::{Deserialize, Serialize};

/// Default bearing bins: the Nomad 200's 16 sonars, 22.5° each.
pub const DEFAULT_BEARING_BINS: usize = 16;

/// Default floor on a bin's standard deviation, metres.
pub const DEFAULT_MIN_STD_M: f64 = 0.25;

/// Parameters of the ELDEN-style method. In files: `bearing_bins` (1 to 360) and `min_std_m`
/// (0 < min_std_m ≤ 100).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EldenParams {
    /// Compass bins over 360°, bin 0 centred on east.
    pub bearing_bins: usize,
    /// Floor on each bin's standard deviation, metres.
    pub min_std_m: f64,
}

impl Default for EldenParams {
    fn default() -> Self {
        Self {
            bearing_bins: DEFAULT_BEARING_BINS,
            min_std_m: DEFAULT_MIN_STD_M,
        }
    }
}

impl EldenParams {
    /// Checks `bearing_bins` (1 to 360) and `min_std_m` (finite, 0 < min_std_m ≤ 100).
    pub fn validate(&self) -> Result<(), LearnerError> {
        validate_bearing_bins(self.bearing_bins)?;
        if !(self.min_std_m.is_finite() && self.min_std_m > 0.0 && self.min_std_m <= 100.0) {
            return Err(invalid(
                "min_std_m",
                self.min_std_m,
                "0 < min_std_m ≤ 100 (metres)",
            ));
        }
        Ok(())
    }
}

/// Running count, mean and sum of squared deviations of one bin (Welford).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct BinStats {
    count: u64,
    mean: f64,
    m2: f64,
}

impl BinStats {
    fn push(&mut self, x: f64) {
        self.count += 1;
        let delta = x - self.mean;
        self.mean += delta / self.count as f64;
        self.m2 += delta * (x - self.mean);
    }

    fn sample_variance(&self) -> f64 {
        if self.count < 2 {
            0.0
        } else {
            self.m2 / (self.count - 1) as f64
        }
    }
}

/// One place's learned description: per bin, the mean and variance of its cases' ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceModel {
    place: String,
    cases: usize,
    bins: Vec<BinStats>,
}

impl PlaceModel {
    fn new(place: &str, bins: usize) -> Self {
        Self {
            place: place.to_owned(),
            cases: 0,
            bins: vec![BinStats::default(); bins],
        }
    }

    /// Folds one case's profile in (bins without a value are left as they are).
    fn update(&mut self, profile: &BearingProfile) {
        self.cases += 1;
        for (stats, value) in self.bins.iter_mut().zip(profile.ranges_m()) {
            if let Some(x) = value {
                stats.push(*x);
            }
        }
    }

    /// The place's name.
    pub fn place(&self) -> &str {
        &self.place
    }

    /// Number of cases averaged into the model.
    pub fn cases(&self) -> usize {
        self.cases
    }

    /// Number of values seen in bin `bin` (0 when out of range).
    pub fn count(&self, bin: usize) -> u64 {
        self.bins.get(bin).map_or(0, |s| s.count)
    }

    /// Mean range of bin `bin`, metres; `None` when the bin has no value yet.
    pub fn mean_m(&self, bin: usize) -> Option<f64> {
        self.bins.get(bin).filter(|s| s.count > 0).map(|s| s.mean)
    }

    /// Sample variance of bin `bin`, m² (before the floor); `None` with fewer than two values.
    pub fn variance_m2(&self, bin: usize) -> Option<f64> {
        self.bins
            .get(bin)
            .filter(|s| s.count > 1)
            .map(BinStats::sample_variance)
    }

    /// The sum over shared bins of each bin's Gaussian (peak 1) at the profile's value.
    ///
    /// Errors when the profile has another number of bins than the model.
    pub fn match_score(
        &self,
        profile: &BearingProfile,
        min_std_m: f64,
    ) -> Result<f64, LearnerError> {
        check_same_bins(profile.bins(), self.bins.len())?;
        let floor = min_std_m * min_std_m;
        let mut score = 0.0;
        for (stats, value) in self.bins.iter().zip(profile.ranges_m()) {
            if let Some(x) = value
                && stats.count > 0
            {
                let variance = stats.sample_variance().max(floor);
                let d = x - stats.mean;
                score += (-d * d / (2.0 * variance)).exp();
            }
        }
        Ok(score)
    }
}

/// ELDEN-style recogniser: one averaged [`PlaceModel`] per place, Gaussian match.
#[derive(Debug, Clone, PartialEq)]
pub struct EldenLibrary {
    params: EldenParams,
    models: Vec<PlaceModel>,
    stored: usize,
}

impl EldenLibrary {
    /// An empty library. Errors when the parameters are out of range.
    pub fn new(params: EldenParams) -> Result<Self, LearnerError> {
        params.validate()?;
        Ok(Self {
            params,
            models: Vec::new(),
            stored: 0,
        })
    }

    /// The parameters.
    pub fn params(&self) -> EldenParams {
        self.params
    }

    /// The place models, in order of each place's first case.
    pub fn models(&self) -> &[PlaceModel] {
        &self.models
    }

    /// Learns one case given as a profile (what [`PlaceRecognizer::store`] does after reducing
    /// the readings).
    pub fn store_profile(
        &mut self,
        place: &str,
        profile: &BearingProfile,
    ) -> Result<(), LearnerError> {
        check_place(place)?;
        check_same_bins(profile.bins(), self.params.bearing_bins)?;
        let index = match self.models.iter().position(|m| m.place == place) {
            Some(i) => i,
            None => {
                self.models
                    .push(PlaceModel::new(place, self.params.bearing_bins));
                self.models.len() - 1
            }
        };
        self.models[index].update(profile);
        self.stored += 1;
        Ok(())
    }

    /// Recognises a profile: the place whose Gaussians sum highest.
    pub fn recognize_profile(&self, profile: &BearingProfile) -> Result<PlaceGuess, LearnerError> {
        let scores = self
            .models
            .iter()
            .map(|m| m.match_score(profile, self.params.min_std_m))
            .collect::<Result<Vec<_>, _>>()?;
        let best = best_index(scores.iter().copied()).ok_or(LearnerError::EmptyLibrary)?;
        Ok(PlaceGuess {
            place: self.models[best].place.clone(),
            score: scores[best],
            case_index: None,
            estimated_position: None,
        })
    }
}

impl PlaceRecognizer for EldenLibrary {
    fn label(&self) -> String {
        format!(
            "elden(bearing_bins={},min_std_m={})",
            self.params.bearing_bins, self.params.min_std_m
        )
    }

    fn store(&mut self, place: &str, case: &SensedCase) -> Result<(), LearnerError> {
        let profile = BearingProfile::from_readings(case.readings(), self.params.bearing_bins)?;
        self.store_profile(place, &profile)
    }

    fn recognize(&self, case: &SensedCase) -> Result<PlaceGuess, LearnerError> {
        if self.models.is_empty() {
            return Err(LearnerError::EmptyLibrary);
        }
        let profile = BearingProfile::from_readings(case.readings(), self.params.bearing_bins)?;
        self.recognize_profile(&profile)
    }

    fn stored_cases(&self) -> usize {
        self.stored
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welford_equals_the_two_pass_mean_and_variance() {
        let xs = [2.0, 2.5, 1.75, 3.25, 2.0, 2.125];
        let mut s = BinStats::default();
        for x in xs {
            s.push(x);
        }
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
        assert!((s.mean - mean).abs() < 1e-12);
        assert!((s.sample_variance() - var).abs() < 1e-12);
    }

    #[test]
    fn the_score_is_a_sum_of_unit_gaussians_with_a_floor() {
        let mut lib = EldenLibrary::new(EldenParams {
            bearing_bins: 2,
            min_std_m: 0.5,
        })
        .unwrap();
        let p = |a: f64, b: f64| BearingProfile::from_ranges(vec![Some(a), Some(b)]).unwrap();
        lib.store_profile("a", &p(1.0, 3.0)).unwrap();
        let model = &lib.models()[0];
        // One value: variance 0, so the floor 0.5 m sets the width.
        let expected = 1.0 + (-(0.5f64 * 0.5) / (2.0 * 0.25)).exp();
        assert!((model.match_score(&p(1.0, 3.5), 0.5).unwrap() - expected).abs() < 1e-15);
        lib.store_profile("a", &p(3.0, 3.0)).unwrap();
        let model = &lib.models()[0];
        assert_eq!(model.mean_m(0), Some(2.0));
        assert_eq!(model.variance_m2(0), Some(2.0));
        assert_eq!(model.variance_m2(1), Some(0.0));
        // Bin 0: variance 2 above the floor; bin 1: at the floor.
        let expected = (-1.0f64 / 4.0).exp() + 1.0;
        assert!((model.match_score(&p(3.0, 3.0), 0.5).unwrap() - expected).abs() < 1e-15);
        // A missing bin contributes nothing.
        let half = BearingProfile::from_ranges(vec![None, Some(3.0)]).unwrap();
        assert_eq!(model.match_score(&half, 0.5).unwrap(), 1.0);
    }

    #[test]
    fn parameters_and_profiles_are_checked() {
        for bad in [0.0, -1.0, f64::NAN, 101.0] {
            let err = EldenLibrary::new(EldenParams {
                min_std_m: bad,
                ..Default::default()
            })
            .unwrap_err()
            .to_string();
            assert!(err.contains("min_std_m") && err.contains("≤ 100"), "{err}");
        }
        let mut lib = EldenLibrary::new(EldenParams::default()).unwrap();
        let four = BearingProfile::from_ranges(vec![Some(1.0); 4]).unwrap();
        assert!(matches!(
            lib.store_profile("a", &four),
            Err(LearnerError::DescriptorMismatch(_))
        ));
        assert!(lib.store_profile("", &four).is_err());
        assert_eq!(
            lib.recognize_profile(&four).unwrap_err(),
            LearnerError::EmptyLibrary
        );
    }
}
