//! The paper's method behind the common trait: [`PlaceLibrary`] (F or Moravec/Blackwell,
//! registered over the window) is a [`PlaceRecognizer`] like every baseline.
//!
//! `PlaceLibrary` keeps its own inherent `recognize(&EvidenceGrid)`, which method calls on a
//! `PlaceLibrary` value still find first; call the trait's as
//! `PlaceRecognizer::recognize(&library, &case)` or through a `Box<dyn PlaceRecognizer>`.

use crate::baselines::recognizer::{PairScore, PlaceGuess, PlaceRecognizer, SensedCase};
use crate::error::LearnerError;
use crate::library::PlaceLibrary;

impl PlaceRecognizer for PlaceLibrary {
    fn label(&self) -> String {
        format!("evidence-grid({})", self.metric().label())
    }

    /// Stores the case's grid at the case's position (the readings are not kept).
    fn store(&mut self, place: &str, case: &SensedCase) -> Result<(), LearnerError> {
        self.add(place, case.position(), case.grid().clone())
            .map(|_| ())
    }

    /// [`PlaceLibrary::recognize`]: score = the registered score, position = the case's
    /// position plus the registration shift.
    fn recognize(&self, case: &SensedCase) -> Result<PlaceGuess, LearnerError> {
        let found = PlaceLibrary::recognize(self, case.grid())?;
        Ok(PlaceGuess {
            place: found.place,
            score: found.score,
            case_index: Some(found.case_index),
            estimated_position: Some(found.estimated_position),
        })
    }

    fn stored_cases(&self) -> usize {
        self.len()
    }

    /// The registered score against every case, each with its position estimate.
    fn pair_scores(&self, case: &SensedCase) -> Option<Result<Vec<PairScore>, LearnerError>> {
        Some(self.register_all(case.grid()).map(|registrations| {
            registrations
                .iter()
                .zip(self.cases())
                .map(|(reg, stored)| PairScore {
                    score: reg.score,
                    estimated_position: Some(stored.position_at(reg)),
                })
                .collect()
        }))
    }
}
