//! The paper's case library registering over rotation as well as translation, behind the
//! common trait: the evidence-grid method of a baseline study with a rotation window
//! (`rotation_window_deg > 0`), so that its robustness to compass error can be compared with
//! the methods that are rotation-invariant by construction (Scan Context over every sector
//! shift) on the same cases.

use crate::baselines::recognizer::{PairScore, PlaceGuess, PlaceRecognizer, SensedCase};
use crate::error::LearnerError;
use crate::library::PlaceLibrary;
use crate::rotation_window::RotationWindow;

/// A [`PlaceLibrary`] that recognises by [`PlaceLibrary::recognize_rotated`] over a fixed
/// rotation window: the nearest case by the best score over every rotation of the window and
/// every shift of the registration window (ties to the smaller |θ|, then to the case stored
/// first).
#[derive(Debug, Clone)]
pub struct RotatingLibrary {
    library: PlaceLibrary,
    rotations: RotationWindow,
}

impl RotatingLibrary {
    /// An empty library searching `rotations` around every registration.
    ///
    /// Errors when the rotation window is invalid.
    pub fn new(library: PlaceLibrary, rotations: RotationWindow) -> Result<Self, LearnerError> {
        rotations.validate()?;
        Ok(Self { library, rotations })
    }

    /// The rotations searched.
    pub fn rotations(&self) -> RotationWindow {
        self.rotations
    }
}

impl PlaceRecognizer for RotatingLibrary {
    fn label(&self) -> String {
        format!(
            "evidence-grid({},rotation=±{}°/{}°)",
            self.library.metric().label(),
            self.rotations.rotation_window_deg,
            self.rotations.rotation_step_deg
        )
    }

    /// Stores the case's grid at the case's position, as [`PlaceLibrary`] does.
    fn store(&mut self, place: &str, case: &SensedCase) -> Result<(), LearnerError> {
        PlaceRecognizer::store(&mut self.library, place, case)
    }

    /// [`PlaceLibrary::recognize_rotated`]: score = the best registered score over the
    /// rotations, position = the case's position plus the registration shift.
    fn recognize(&self, case: &SensedCase) -> Result<PlaceGuess, LearnerError> {
        let found = self
            .library
            .recognize_rotated(case.grid(), &self.rotations)?;
        Ok(PlaceGuess {
            place: found.place,
            score: found.score,
            case_index: Some(found.case_index),
            estimated_position: Some(found.estimated_position),
        })
    }

    fn stored_cases(&self) -> usize {
        self.library.len()
    }

    /// The best score over rotations against every stored case, each with its position
    /// estimate; the new grid is rotated and prepared once for all of them.
    fn pair_scores(&self, case: &SensedCase) -> Option<Result<Vec<PairScore>, LearnerError>> {
        let metric = self.library.metric();
        let scores = metric
            .prepare_rotations(case.grid(), &self.rotations)
            .and_then(|short| {
                self.library
                    .prepared()
                    .iter()
                    .zip(self.library.cases())
                    .map(|(stored, stored_case)| {
                        let reg = metric.register_rotated(&short, stored, self.library.window())?;
                        Ok(PairScore {
                            score: reg.score(),
                            estimated_position: Some(stored_case.position_at(&reg.registration)),
                        })
                    })
                    .collect()
            });
        Some(scores)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metric::Metric;
    use crate::registration::RegistrationWindow;
    use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};

    /// A grid with an L-shaped wall of occupied cells and free cells in front of it.
    fn wall_grid(centre: Point2) -> EvidenceGrid {
        let geometry = GridGeometry {
            rows: 32,
            cols: 32,
            ..GridGeometry::default()
        };
        let mut log_odds = vec![0.0f32; 32 * 32];
        for i in 4..28 {
            log_odds[4 * 32 + i] = 3.0;
            log_odds[i * 32 + 4] = 3.0;
            log_odds[6 * 32 + i] = -2.0;
        }
        log_odds[20 * 32 + 20] = 3.0;
        EvidenceGrid::from_log_odds(geometry, centre, 4.0, log_odds).unwrap()
    }

    fn case(grid: EvidenceGrid) -> SensedCase {
        SensedCase::new(grid, Vec::new()).unwrap()
    }

    #[test]
    fn recognize_is_the_first_highest_pair_score_and_finds_a_turned_grid() {
        let window = RegistrationWindow::new(6, 6);
        let library = PlaceLibrary::new(Metric::default(), window).unwrap();
        let mut rotating = RotatingLibrary::new(library, RotationWindow::new(10.0, 1.0)).unwrap();
        let upright = wall_grid(Point2::new(0.0, 0.0));
        let other = EvidenceGrid::new(*upright.geometry(), Point2::new(9.0, 9.0)).unwrap();
        rotating.store("empty", &case(other)).unwrap();
        rotating.store("walls", &case(upright.clone())).unwrap();
        let turned = upright.rotated_about_centre(7f64.to_radians()).unwrap();
        let guess = PlaceRecognizer::recognize(&rotating, &case(turned.clone())).unwrap();
        assert_eq!(guess.place, "walls");
        assert_eq!(guess.case_index, Some(1));
        let pairs = rotating
            .pair_scores(&case(turned.clone()))
            .unwrap()
            .unwrap();
        assert_eq!(pairs.len(), 2);
        assert_eq!(pairs[1].score, guess.score);
        assert!(pairs[1].score > pairs[0].score);
        assert_eq!(pairs[1].estimated_position, guess.estimated_position);
        // The rotation search matches the turned grid better than translation alone does.
        let plain = rotating.library.recognize(&turned).unwrap();
        assert!(
            guess.score > plain.score,
            "{} vs {}",
            guess.score,
            plain.score
        );
        assert!(rotating.label().contains("rotation=±10°"));
    }

    #[test]
    fn an_invalid_rotation_window_is_refused() {
        let library = PlaceLibrary::new(Metric::default(), RegistrationWindow::new(2, 2)).unwrap();
        let err = RotatingLibrary::new(library, RotationWindow::new(10.0, 0.0)).unwrap_err();
        assert!(err.to_string().contains("rotation_step_deg"), "{err}");
    }
}
