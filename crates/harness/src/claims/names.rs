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
    /// The physical robot's learning curves (Figure 3): accuracy rises and has not levelled off
    /// at 17 cases; position error falls.
    #[serde(rename = "P1")]
    PhysicalRobotCurves,
    /// The simulated robot learns somewhat faster than the physical one (Figure 3).
    #[serde(rename = "P2")]
    SimulatorLearnsFaster,
}

impl Claim {
    /// Every claim, in the report's order.
    pub const ALL: [Claim; 12] = [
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
        Claim::PhysicalRobotCurves,
        Claim::SimulatorLearnsFaster,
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
            Claim::PhysicalRobotCurves => "P1",
            Claim::SimulatorLearnsFaster => "P2",
        }
    }

    /// What the paper reports for the claim, in its own words or numbers, with the figure or
    /// page: the report's "paper" column. The paper prints its curves without numbers, so most
    /// entries are its words.
    pub fn paper(self) -> &'static str {
        match self {
            Claim::AccuracyRises => {
                "\"multiple cases for each place are needed to achieve even 70%\" (Fig. 3a)"
            }
            Claim::ErrorsRemain => {
                "\"a few errors\" remain; \"generally assigns the correct place\" (Fig. 3a, p. 349)"
            }
            Claim::PositionErrorFalls => {
                "error \"start[s] high and gradually decrease[s]\" (Fig. 3b)"
            }
            Claim::TwoPositionFaster => {
                "two positions \"clearly fares better\", even without noise (Fig. 4)"
            }
            Claim::NoiseSlowsLearning => {
                "noise \"clearly affects both strategies\" (Fig. 4, error 0 vs 0.45)"
            }
            Claim::NoiseLowersAsymptote => {
                "noise \"appears to reduce the asymptotic accuracy\" for one position (Fig. 4a)"
            }
            Claim::MorePlacesSlower => {
                "more places \"decreases the speed of learning\" (Fig. 5a, 2–6 places)"
            }
            Claim::CrossoverLinear => {
                "cases to 90% \"linear or quadratic\"; two positions \"definitely … linear\" (Fig. 5b)"
            }
            Claim::CasesPerPlaceConstant => {
                "\"a fixed number of training cases per place\" (prediction, p. 351)"
            }
            Claim::TernaryBeatsMoravecBlackwell => {
                "F \"fares much better than the Moravec/Blackwell measure\" (§3)"
            }
            Claim::PhysicalRobotCurves => {
                "physical Nomad: rises, \"not yet leveled off at 17 instances\" (Fig. 3)"
            }
            Claim::SimulatorLearnsFaster => {
                "simulator's \"rate of learning is somewhat higher\" (Fig. 3)"
            }
        }
    }

    /// The paper's figure the claim belongs to, which orders the report's sections.
    pub fn section(self) -> PaperSection {
        match self {
            Claim::AccuracyRises
            | Claim::ErrorsRemain
            | Claim::PositionErrorFalls
            | Claim::PhysicalRobotCurves
            | Claim::SimulatorLearnsFaster => PaperSection::Figure3,
            Claim::TwoPositionFaster | Claim::NoiseSlowsLearning | Claim::NoiseLowersAsymptote => {
                PaperSection::Figure4
            }
            Claim::MorePlacesSlower | Claim::CrossoverLinear => PaperSection::Figure5,
            Claim::TernaryBeatsMoravecBlackwell => PaperSection::Metric,
            Claim::CasesPerPlaceConstant => PaperSection::Scaling,
        }
    }

    /// For a claim no study here can test, why not and what would test it; `None` for a claim
    /// the simulator tests.
    pub fn untestable(self) -> Option<&'static str> {
        let recorded = "what would test it: a physical robot's readings in the recorded-readings format (docs/recorded-readings.md), 3 grids per place of 6 places, learned with 17 training and 1 test case over 400 partitions";
        match self {
            Claim::PhysicalRobotCurves => Some(recorded),
            Claim::SimulatorLearnsFaster => Some(
                "what would test it: the same recorded readings (docs/recorded-readings.md) beside the simulated small library (3 grids per place, 17 train / 1 test), compared case by case on their curves",
            ),
            _ => None,
        }
    }
}

/// The parts of the paper's results, in the paper's order: the report's sections by figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PaperSection {
    /// Learning curves of the simulated (and physical) robot.
    Figure3,
    /// Sensor noise and sensing strategy.
    Figure4,
    /// The number of places.
    Figure5,
    /// The cell match F against Moravec/Blackwell.
    Metric,
    /// The paper's prediction on larger environments.
    Scaling,
}

impl PaperSection {
    /// Every section, in the paper's order.
    pub const ALL: [PaperSection; 5] = [
        PaperSection::Figure3,
        PaperSection::Figure4,
        PaperSection::Figure5,
        PaperSection::Metric,
        PaperSection::Scaling,
    ];

    /// The section's heading.
    pub fn title(self) -> &'static str {
        match self {
            PaperSection::Figure3 => "Figure 3: learning curves",
            PaperSection::Figure4 => "Figure 4: sensor noise and sensing strategy",
            PaperSection::Figure5 => "Figure 5: the number of places",
            PaperSection::Metric => "The cell match: F against Moravec/Blackwell",
            PaperSection::Scaling => "Scaling: the prediction on larger buildings",
        }
    }
}

impl Claim {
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
            Claim::PhysicalRobotCurves => {
                "The physical robot's accuracy rises (not levelled off at 17 cases) and its position error falls."
            }
            Claim::SimulatorLearnsFaster => {
                "The simulated robot learns somewhat faster than the physical one."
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
    /// The test cannot decide the claim; the judgement says what would decide it.
    Inconclusive,
    /// The claim holds at some settings the paper leaves open and fails at others; the
    /// judgement names the setting and the values on each side.
    DependsOnSettings,
    /// The project cannot test the claim; the judgement says why and what would test it.
    Untestable,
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
            Verdict::Inconclusive => "**inconclusive**",
            Verdict::DependsOnSettings => "**depends on settings**",
            Verdict::Untestable => "not testable here",
            Verdict::NotRun => "not run",
        }
    }

    /// Every verdict, in the order the report counts them.
    pub const ALL: [Verdict; 7] = [
        Verdict::Reproduced,
        Verdict::Partly,
        Verdict::NotReproduced,
        Verdict::Inconclusive,
        Verdict::DependsOnSettings,
        Verdict::Untestable,
        Verdict::NotRun,
    ];

    /// The verdict in plain words, for counts (`partly reproduced`).
    pub fn words(self) -> &'static str {
        self.text().trim_matches('*')
    }
}

/// A verdict with the measured numbers and the rule that led to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Judgement {
    /// The verdict.
    pub verdict: Verdict,
    /// The headline number, short: the report's "ours" column (`87.7% ± 3.1% after 33 cases`).
    pub ours: String,
    /// The numbers and the rule, in words.
    pub evidence: String,
}

impl Judgement {
    /// A claim without evidence, and why.
    pub fn not_run(why: impl Into<String>) -> Self {
        Self {
            verdict: Verdict::NotRun,
            ours: "not measured in this run".into(),
            evidence: why.into(),
        }
    }

    /// A claim the project cannot test: why, and what would test it.
    pub fn untestable(why: impl Into<String>) -> Self {
        Self {
            verdict: Verdict::Untestable,
            ours: "no physical robot here".into(),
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
