//! Registration over rotation and translation: the result, its tie-break order, and the naive
//! reference (rotate the short-term grid, then [`register_naive`] at every rotation).
//!
//! Frames. The short-term grid is rotated by θ about its own centre, the short-term robot's
//! position, and then shifted as in translation-only registration. The shift is therefore in
//! the stored grid's frame: the short-term robot stands at the stored grid's centre plus
//! [`Registration::shift_m`], measured along the stored grid's axes, whatever θ is. If the
//! stored grid was built with compass error `e_stored` (its axes turned by `e_stored` against
//! the world), that displacement is `R(−e_stored)·shift` in the world; a library that does not
//! know `e_stored` takes its cases as world-aligned and adds the shift as it is. A short-term
//! grid built with compass error `e_short` matches at `θ = e_stored − e_short`: θ is the heading
//! correction, the robot's believed heading plus θ is its heading in the stored grid's frame.

use crate::cell_match::CellMatch;
use crate::error::LearnerError;
use crate::registration::{Registration, RegistrationWindow, register_naive, tie_key};
use crate::rotation_window::{RotationCandidate, RotationWindow};
use placelearn_grid::EvidenceGrid;

/// The best registration over rotations and translations of a short-term grid against a stored
/// grid: the short-term grid rotated by `rotation_deg` about its centre, then registered at
/// `registration`'s shift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotatedRegistration {
    /// The translation registration of the rotated short-term grid (score, shift in the stored
    /// grid's frame, overlap).
    pub registration: Registration,
    /// The rotation searched: θ = `rotation.index` · step.
    pub rotation: RotationCandidate,
}

impl RotatedRegistration {
    /// The heading correction θ, degrees counter-clockwise: the angle the short-term grid was
    /// rotated by. The robot's believed heading plus θ is its heading in the stored grid's frame.
    pub fn rotation_deg(&self) -> f64 {
        self.rotation.angle_deg
    }

    /// The match score.
    pub fn score(&self) -> f64 {
        self.registration.score
    }

    /// The deterministic order of rotated registrations: a higher score wins; among equal
    /// scores the smaller `|θ|`, then the clockwise (negative) θ of `±θ`, then the translation
    /// tie-break of [`Registration::is_better_than`] (smaller `d_row² + d_col²`, then `d_row`,
    /// then `d_col`).
    pub fn is_better_than(&self, other: &RotatedRegistration) -> bool {
        let key = |r: &RotatedRegistration| {
            (
                r.rotation.tie_key(),
                tie_key(r.registration.shift_rows, r.registration.shift_cols),
            )
        };
        self.score() > other.score() || (self.score() == other.score() && key(self) < key(other))
    }
}

/// Keeps the better of `best` and `candidate` under [`RotatedRegistration::is_better_than`].
pub(crate) fn keep_better(best: &mut Option<RotatedRegistration>, candidate: RotatedRegistration) {
    if best.is_none_or(|b| candidate.is_better_than(&b)) {
        *best = Some(candidate);
    }
}

/// The reference registration over rotation and translation: for every rotation of `rotations`
/// the short-term grid rotated about its centre ([`EvidenceGrid::rotated_about_centre`]) and
/// registered by [`register_naive`]; the best by [`RotatedRegistration::is_better_than`].
///
/// Errors when the rotation window is invalid or the grids differ in geometry.
pub fn register_rotated_naive(
    short: &EvidenceGrid,
    stored: &EvidenceGrid,
    metric: &dyn CellMatch,
    window: RegistrationWindow,
    rotations: &RotationWindow,
) -> Result<RotatedRegistration, LearnerError> {
    let mut best = None;
    for rotation in rotations.candidates()? {
        let rotated = short.rotated_about_centre(rotation.angle_deg.to_radians())?;
        let registration = register_naive(&rotated, stored, metric, window)?;
        keep_better(
            &mut best,
            RotatedRegistration {
                registration,
                rotation,
            },
        );
    }
    // The candidates always hold θ = 0.
    best.ok_or_else(|| LearnerError::GeometryMismatch("no rotation searched".into()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tie_break_order() {
        let r = |score, index: i32, dr, dc| RotatedRegistration {
            registration: Registration {
                score,
                shift_rows: dr,
                shift_cols: dc,
                overlap_cells: 1,
            },
            rotation: RotationCandidate {
                index,
                angle_deg: f64::from(index),
            },
        };
        assert!(r(2.0, 5, 5, 5).is_better_than(&r(1.0, 0, 0, 0)));
        // Rotation before translation.
        assert!(r(1.0, 0, 9, 9).is_better_than(&r(1.0, 1, 0, 0)));
        assert!(r(1.0, -1, 3, 3).is_better_than(&r(1.0, 1, 0, 0)));
        assert!(r(1.0, 1, 0, 0).is_better_than(&r(1.0, -2, 0, 0)));
        // Then the translation tie-break.
        assert!(r(1.0, 2, 0, 1).is_better_than(&r(1.0, 2, 1, 1)));
        assert!(!r(1.0, 2, 0, 1).is_better_than(&r(1.0, 2, 0, 1)));
    }
}
