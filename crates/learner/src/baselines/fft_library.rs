//! The FFT-correlation recogniser: the evidence-grid case library with the ternary score
//! computed by FFT over every shift instead of the bit-plane branch and bound.
//!
//! It is a sanity baseline: for the same τ and window it must answer exactly as
//! [`PlaceLibrary`](crate::PlaceLibrary) with [`Metric::Ternary`](crate::Metric) (same place,
//! case, score and position), and it measures what the FFT costs. Recognition is the nearest
//! neighbour by registered score, ties to the case stored first; the position estimate is the
//! case's position plus the registration shift.

use crate::baselines::fft_correlation::{TernaryCorrelator, TernarySpectrum};
use crate::baselines::recognizer::{
    PairScore, PlaceGuess, PlaceRecognizer, SensedCase, best_pair_guess, check_place,
};
use crate::error::LearnerError;
use crate::registration::{Registration, RegistrationWindow};
use crate::ternary::validate_tau;
use placelearn_grid::{EvidenceGrid, Point2};

/// A case library whose registrations are FFT cross-correlations of ternary class planes.
#[derive(Debug, Clone)]
pub struct FftCorrelationLibrary {
    tau: f32,
    window: RegistrationWindow,
    /// Planned for the first stored grid's geometry.
    correlator: Option<TernaryCorrelator>,
    cases: Vec<(String, Point2, TernarySpectrum)>,
}

impl FftCorrelationLibrary {
    /// An empty library scoring with threshold `tau` ∈ (0, 1) over the shifts of `window`.
    pub fn new(tau: f32, window: RegistrationWindow) -> Result<Self, LearnerError> {
        validate_tau(tau)?;
        Ok(Self {
            tau,
            window,
            correlator: None,
            cases: Vec::new(),
        })
    }

    /// Stores a labelled grid at `position`.
    ///
    /// Errors when the place is empty or the geometry differs from the stored grids'.
    pub fn add(
        &mut self,
        place: &str,
        position: Point2,
        grid: &EvidenceGrid,
    ) -> Result<(), LearnerError> {
        check_place(place)?;
        if self.correlator.is_none() {
            self.correlator = Some(TernaryCorrelator::new(
                *grid.geometry(),
                self.tau,
                self.window,
            )?);
        }
        let spectrum = self.correlator()?.spectrum(grid)?;
        self.cases.push((place.to_owned(), position, spectrum));
        Ok(())
    }

    /// The registration of `grid` against every stored case, in storage order.
    pub fn register_all(&self, grid: &EvidenceGrid) -> Result<Vec<Registration>, LearnerError> {
        let correlator = self.correlator()?;
        let short = correlator.spectrum(grid)?;
        self.cases
            .iter()
            .map(|(_, _, stored)| correlator.register(&short, stored))
            .collect()
    }

    /// Registered score and position estimate against every stored case.
    fn pair_scores_of(&self, case: &SensedCase) -> Result<Vec<PairScore>, LearnerError> {
        let geometry = *self.correlator()?.geometry();
        Ok(self
            .register_all(case.grid())?
            .iter()
            .zip(&self.cases)
            .map(|(reg, (_, position, _))| {
                let (dx, dy) = reg.shift_m(&geometry);
                PairScore {
                    score: reg.score,
                    estimated_position: Some(Point2::new(position.x + dx, position.y + dy)),
                }
            })
            .collect())
    }

    fn correlator(&self) -> Result<&TernaryCorrelator, LearnerError> {
        self.correlator.as_ref().ok_or(LearnerError::EmptyLibrary)
    }
}

impl PlaceRecognizer for FftCorrelationLibrary {
    fn label(&self) -> String {
        format!("fft-correlation(tau={})", self.tau)
    }

    fn store(&mut self, place: &str, case: &SensedCase) -> Result<(), LearnerError> {
        self.add(place, case.position(), case.grid())
    }

    fn recognize(&self, case: &SensedCase) -> Result<PlaceGuess, LearnerError> {
        let scores = self.pair_scores_of(case)?;
        best_pair_guess(&scores, |i| &self.cases[i].0)
    }

    fn pair_scores(&self, case: &SensedCase) -> Option<Result<Vec<PairScore>, LearnerError>> {
        Some(self.pair_scores_of(case))
    }

    fn stored_cases(&self) -> usize {
        self.cases.len()
    }
}
