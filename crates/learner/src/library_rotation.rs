//! Recognition under compass error: the nearest case by registered score over rotations and
//! translations, with the position and heading estimates.

use crate::error::LearnerError;
use crate::library::PlaceLibrary;
use crate::rotated_grids::RotatedGrids;
use crate::rotated_registration::RotatedRegistration;
use crate::rotation_window::RotationWindow;
use placelearn_grid::{EvidenceGrid, Point2};

/// The answer of [`PlaceLibrary::recognize_rotated`].
#[derive(Debug, Clone, PartialEq)]
pub struct RotatedRecognition {
    /// The place of the best-matching case.
    pub place: String,
    /// Its registered score.
    pub score: f64,
    /// Index of the best-matching case in [`PlaceLibrary::cases`].
    pub case_index: usize,
    /// The best registration against that case, with its rotation.
    pub registration: RotatedRegistration,
    /// Position estimate: the case's position plus the registration shift in metres. The shift
    /// is along the stored grid's axes (the short-term grid turns about its own centre, so the
    /// rotation does not move it); the library takes its cases as world-aligned. A case built
    /// with compass error `e` would put the robot at `R(−e)·shift` from the case position.
    pub estimated_position: Point2,
    /// Heading correction θ, degrees counter-clockwise: the robot's believed heading plus θ is
    /// its heading in the case's frame (for a short-term compass error `e_short` and a case
    /// error `e_case`, the true θ is `e_case − e_short`).
    pub heading_correction_deg: f64,
}

impl PlaceLibrary {
    /// Recognises the place of a new grid searching rotations of it as well as translations:
    /// the nearest neighbour by the score of [`Metric::register_rotated`](crate::Metric::register_rotated)
    /// (ties go to the lowest case index), with position and heading estimates. With no rotation
    /// searched it gives exactly [`PlaceLibrary::recognize`]'s place, score and position.
    ///
    /// Errors when the rotation window is invalid, the library is empty, or the grid's geometry
    /// differs from the cases'.
    pub fn recognize_rotated(
        &self,
        grid: &EvidenceGrid,
        rotations: &RotationWindow,
    ) -> Result<RotatedRecognition, LearnerError> {
        if self.is_empty() {
            return Err(LearnerError::EmptyLibrary);
        }
        self.recognize_rotations(&self.metric().prepare_rotations(grid, rotations)?)
    }

    /// [`recognize_rotated`](Self::recognize_rotated) for a grid already rotated and prepared
    /// with this library's metric ([`Metric::prepare_rotations`](crate::Metric::prepare_rotations)).
    pub fn recognize_rotations(
        &self,
        short: &RotatedGrids,
    ) -> Result<RotatedRecognition, LearnerError> {
        let metric = self.metric();
        let mut best: Option<(usize, RotatedRegistration)> = None;
        for (index, stored) in self.prepared().iter().enumerate() {
            let reg = metric.register_rotated(short, stored, self.window())?;
            if best.is_none_or(|(_, b)| reg.score() > b.score()) {
                best = Some((index, reg));
            }
        }
        let (case_index, registration) = best.ok_or(LearnerError::EmptyLibrary)?;
        let case = &self.cases()[case_index];
        Ok(RotatedRecognition {
            place: case.place.clone(),
            score: registration.score(),
            case_index,
            registration,
            estimated_position: case.position_at(&registration.registration),
            heading_correction_deg: registration.rotation_deg(),
        })
    }
}
