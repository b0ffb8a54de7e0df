//! How much a study runner holds between conditions and studies: the counts a test reads to
//! see that what nothing still to run wants is forgotten.

/// The entries a [`StudyRunner`](crate::study::StudyRunner) holds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct HeldCounts {
    /// Environments (as written, or with their places shaped).
    pub environments: usize,
    /// Datasets of grids and of sensed cases (a prefix served from a bigger one is not held).
    pub datasets: usize,
    /// Score matrices.
    pub matrices: usize,
    /// Scan positions whose noise-free ranges the simulation cache holds.
    pub ranges: usize,
    /// Grids whose first-position evidence the simulation cache holds.
    pub first_evidence: usize,
}
