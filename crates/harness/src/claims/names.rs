//! The paper's claims and their verdicts. Each claim has one pure rule over typed evidence
//! ([`rules`](super::rules)); the evidence is taken from a study's results by the conditions' checked settings
//! (`report::evidence`), never by file names or the order of values in a file. A study says which
//! claims it checks (`claims = ["4a", "4b", "4c"]` in its experiment file).
//!
//! Every rule decides on the variation between independently drawn datasets: a difference is
//! "clear" when the 95% t-interval of the paired per-dataset differences excludes 0.

use serde::{Deserialize, Serialize};

/// A claim of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Claim {
    /// Accuracy rises with stored cases; several cases per place are needed.
    #[serde(rename = "1")]
    AccuracyRises,
    /// A few errors remain after the last training case (near but below 100%).
    #[serde(rename = "2")]
    ErrorsRemain,
    /// Position error falls with experience.
    #[serde(rename = "3")]
    PositionErrorFalls,
    /// Two-position grids learn faster than one-position grids at every noise level.
    #[serde(rename = "4a")]
    TwoPositionFaster,
    /// Noise slows learning, for both strategies.
    #[serde(rename = "4b")]
    NoiseSlowsLearning,
    /// For one-position grids high noise lowers the asymptote.
    #[serde(rename = "4c")]
    NoiseLowersAsymptote,
    /// More places slow learning.
    #[serde(rename = "5a")]
    MorePlacesSlower,
    /// The cases needed for 90% grow roughly linearly with the places.
    #[serde(rename = "5b")]
    CrossoverLinear,
    /// The prediction: a fixed number of training cases per place, independent of the number
    /// of places (to be tested on larger environments).
    #[serde(rename = "5c")]
    CasesPerPlaceConstant,
    /// The ternary match F fares much better than the Moravec/Blackwell match.
    #[serde(rename = "6")]
    TernaryBeatsMoravecBlackwell,
}

impl Claim {
    /// Every claim, in the report's order.
    pub const ALL: [Claim; 10] = [
        Claim::AccuracyRises,
        Claim::ErrorsRemain,
        Claim::PositionErrorFalls,
        Claim::TwoPositionFaster,
        Claim::NoiseSlowsLearning,
        Claim::NoiseLowersAsymptote,
        Claim::MorePlacesSlower,
        Claim::CrossoverLinear,
        Claim::CasesPerPlaceConstant,
        Claim::TernaryBeatsMoravecBlackwell,
    ];

    /// The claim's number in the report (`4a`).
    pub fn id(self) -> &'static str {
        match self {
            Claim::AccuracyRises => "1",
            Claim::ErrorsRemain => "2",
            Claim::PositionErrorFalls => "3",
            Claim::TwoPositionFaster => "4a",
            Claim::NoiseSlowsLearning => "4b",
            Claim::NoiseLowersAsymptote => "4c",
            Claim::MorePlacesSlower => "5a",
            Claim::CrossoverLinear => "5b",
            Claim::CasesPerPlaceConstant => "5c",
            Claim::TernaryBeatsMoravecBlackwell => "6",
        }
    }

    /// The claim as the paper makes it, paraphrased.
    pub fn statement(self) -> &'static str {
        match self {
            Claim::AccuracyRises => {
                "Accuracy rises with the number of stored cases; several cases per place are needed to reach even 70%."
            }
            Claim::ErrorsRemain => {
                "In simulation a few errors remain even after the last training case (near but below 100%)."
            }
            Claim::PositionErrorFalls => "Position error falls with experience.",
            Claim::TwoPositionFaster => {
                "Two-position grids learn faster than one-position grids at every noise level."
            }
            Claim::NoiseSlowsLearning => "Noise slows learning (for both strategies).",
            Claim::NoiseLowersAsymptote => {
                "For one-position grids, high noise lowers the asymptote."
            }
            Claim::MorePlacesSlower => "More places slow learning.",
            Claim::CrossoverLinear => {
                "The cases needed for 90% accuracy grow roughly linearly with the number of places (clearly linear for two-position)."
            }
            Claim::CasesPerPlaceConstant => {
                "Prediction: a fixed number of training cases per place is needed, independent of the number of places (to be tested on larger environments)."
            }
            Claim::TernaryBeatsMoravecBlackwell => {
                "The ternary match F fares much better than the Moravec/Blackwell match."
            }
        }
    }
}

/// The verdict on a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The measurement agrees with the claim.
    Reproduced,
    /// Part of the claim holds.
    Partly,
    /// The measurement does not support the claim.
    NotReproduced,
    /// No study provided the evidence.
    NotRun,
}

impl Verdict {
    /// The verdict as the report prints it.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Reproduced => "**reproduced**",
            Verdict::Partly => "**partly reproduced**",
            Verdict::NotReproduced => "**not reproduced**",
            Verdict::NotRun => "not run",
        }
    }
}

/// A verdict with the measured numbers and the rule that led to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Judgement {
    /// The verdict.
    pub verdict: Verdict,
    /// The numbers and the rule, in words.
    pub evidence: String,
}

impl Judgement {
    /// A claim without evidence, and why.
    pub fn not_run(why: impl Into<String>) -> Self {
        Self {
            verdict: Verdict::NotRun,
            evidence: why.into(),
        }
    }
}

/// A claim with its judgement and the study it was judged on.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimCheck {
    /// The claim.
    pub claim: Claim,
    /// The study that provided the evidence, if any.
    pub study: Option<String>,
    /// The verdict and evidence.
    pub judgement: Judgement,
}
