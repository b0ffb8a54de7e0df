//! A short-term grid prepared once at every rotation of a [`RotationWindow`], and the metric's
//! fast registration over rotation and translation: the exact branch and bound over rotations
//! for the ternary match (`rotation_search.rs`), every rotation through the fast translation
//! path for the Moravec/Blackwell match.

use crate::error::LearnerError;
use crate::metric::{Metric, PreparedGrid};
use crate::registration::RegistrationWindow;
use crate::rotated_registration::{RotatedRegistration, keep_better};
use crate::rotation_search::register_rotated_ternary;
use crate::rotation_window::{RotationCandidate, RotationWindow};
use placelearn_grid::EvidenceGrid;

/// A short-term grid rotated about its centre by every rotation of a [`RotationWindow`] and
/// prepared for one [`Metric`], built once and registered against many stored grids.
///
/// Memory: one prepared grid per rotation (55 KB each for a 64 × 64 ternary grid).
#[derive(Debug, Clone, PartialEq)]
pub struct RotatedGrids {
    window: RotationWindow,
    /// Rotation `i` and the grid rotated by it, in index order (θ from −K·step to +K·step).
    grids: Vec<(RotationCandidate, PreparedGrid)>,
}

impl RotatedGrids {
    /// The rotation window the grid was prepared for.
    pub fn window(&self) -> RotationWindow {
        self.window
    }

    /// The rotations and their prepared grids, in index order.
    pub fn grids(&self) -> &[(RotationCandidate, PreparedGrid)] {
        &self.grids
    }
}

impl Metric {
    /// Rotates `grid` about its centre by every rotation of `rotations` (the rule of
    /// [`EvidenceGrid::rotated_about_centre`]; θ = 0 is the grid itself) and prepares each.
    ///
    /// Errors when the rotation window is invalid.
    pub fn prepare_rotations(
        &self,
        grid: &EvidenceGrid,
        rotations: &RotationWindow,
    ) -> Result<RotatedGrids, LearnerError> {
        let grids = rotations
            .candidates()?
            .into_iter()
            .map(|rotation| {
                let rotated = grid.rotated_about_centre(rotation.angle_deg.to_radians())?;
                Ok((rotation, self.prepare(&rotated)))
            })
            .collect::<Result<Vec<_>, LearnerError>>()?;
        Ok(RotatedGrids {
            window: *rotations,
            grids,
        })
    }

    /// Registers the rotations of a short-term grid against a stored grid, both prepared by this
    /// metric: exactly [`register_rotated_naive`](crate::register_rotated_naive) with this
    /// metric's cell match, and for a window of no rotation exactly [`Metric::register`].
    ///
    /// The ternary match searches all rotations by one exact branch and bound
    /// (`rotation_search.rs`): one tree over the window's sets of shifts carries the rotations
    /// still alive at each set, bounded together by batched kernels, and a rotation is dropped
    /// from a set as soon as it cannot beat the best so far. The Moravec/Blackwell match
    /// registers every rotation with its fast translation path.
    ///
    /// Errors as [`Metric::register`].
    pub fn register_rotated(
        &self,
        short: &RotatedGrids,
        stored: &PreparedGrid,
        window: RegistrationWindow,
    ) -> Result<RotatedRegistration, LearnerError> {
        if let (Metric::Ternary { tau }, PreparedGrid::Ternary(b)) = (self, stored) {
            self.validate()?;
            let same_tau = |t: f32| t.to_bits() == tau.to_bits();
            let ternary = short
                .grids
                .iter()
                .map(|(rotation, grid)| match grid {
                    PreparedGrid::Ternary(a) if same_tau(a.tau()) && same_tau(b.tau()) => {
                        Some((*rotation, a))
                    }
                    _ => None,
                })
                .collect::<Option<Vec<_>>>();
            if let Some(ternary) = ternary
                && ternary.len() > 1
            {
                return register_rotated_ternary(&ternary, b, window);
            }
        }
        // Another metric, a single rotation, or mismatched preparations (reported by `register`).
        self.register_rotated_exhaustive(short, stored, window)
    }

    /// [`Metric::register_rotated`] without pruning over rotations: every rotation registered
    /// by [`Metric::register`], the best by [`RotatedRegistration::is_better_than`]. The
    /// reference the pruned search is held equal to, and the cost it is measured against.
    ///
    /// Errors as [`Metric::register`].
    pub fn register_rotated_exhaustive(
        &self,
        short: &RotatedGrids,
        stored: &PreparedGrid,
        window: RegistrationWindow,
    ) -> Result<RotatedRegistration, LearnerError> {
        let mut best = None;
        for (rotation, grid) in &short.grids {
            let registration = self.register(grid, stored, window)?;
            keep_better(
                &mut best,
                RotatedRegistration {
                    registration,
                    rotation: *rotation,
                },
            );
        }
        best.ok_or_else(|| LearnerError::GeometryMismatch("no rotation searched".into()))
    }
}
