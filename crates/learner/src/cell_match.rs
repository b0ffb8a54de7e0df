//! The per-cell match function `F` whose sum over overlapping cells is a grid-pair score.

/// A per-cell match function: how well one short-term cell agrees with one stored cell.
///
/// The score of a pair of grids at a given registration shift is the sum of `cell_score` over
/// the cells where the two grids overlap (docs/DECISIONS.md §4). Implementations must be pure functions of
/// their two arguments so that a fast path and the naive loop can agree exactly.
pub trait CellMatch: Send + Sync {
    /// A short name for reports and file names, e.g. `"ternary"`.
    fn name(&self) -> &'static str;

    /// The match of a short-term cell and a stored cell, each given by its log-odds.
    fn cell_score(&self, short_log_odds: f32, stored_log_odds: f32) -> f64;
}
