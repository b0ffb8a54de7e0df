//! The pairwise registered-score matrix of a dataset: a registration depends only on the pair
//! of grids, so it is computed once per dataset and metric and the runs index it. Under a
//! rotation search (`learner.rotation_window_deg > 0`) each cell is the best registration over
//! rotations of the test grid and translations, and the matrix also holds its rotation, the
//! heading correction.

use crate::error::Result;
use crate::progress::Progress;
use crate::simulate::dataset::Dataset;
use placelearn_learner::{Metric, Registration, RegistrationWindow, RotationWindow};
use rayon::prelude::*;

/// `registration(test, stored)` for every ordered pair of distinct grids.
#[derive(Debug, Clone)]
pub struct ScoreMatrix {
    n: usize,
    cells: Vec<Registration>,
    /// The rotation of each cell's registration, degrees; `None` when no rotation was searched.
    headings: Option<Vec<f64>>,
}

/// The registration of the diagonal (a grid against itself is never asked for).
const DIAGONAL: Registration = Registration {
    score: f64::NAN,
    shift_rows: 0,
    shift_cols: 0,
    overlap_cells: 0,
};

impl ScoreMatrix {
    /// Registers every ordered pair (test grid `i` against stored grid `j`, `i ≠ j`), rows in
    /// parallel. Each grid is prepared for the metric once, and each unordered pair is searched
    /// once for both directions ([`Metric::register_pair`], exactly the two registrations).
    pub fn compute(
        dataset: &Dataset,
        metric: Metric,
        window: RegistrationWindow,
        progress: &dyn Progress,
    ) -> Result<Self> {
        metric.validate()?;
        let prepared: Vec<_> = dataset
            .grids
            .par_iter()
            .map(|g| metric.prepare(&g.grid))
            .collect();
        let n = prepared.len();
        progress.begin("registering pairs", (n * n.saturating_sub(1)) as u64);
        // Row i holds the pairs (i, j) for j > i, both directions each.
        let rows = (0..n)
            .into_par_iter()
            .map(|i| {
                let row = (i + 1..n)
                    .map(|j| metric.register_pair(&prepared[i], &prepared[j], window))
                    .collect::<std::result::Result<Vec<_>, _>>();
                progress.advance(2 * (n - i - 1) as u64);
                row
            })
            .collect::<std::result::Result<Vec<_>, _>>()?;
        progress.end();
        let mut cells = vec![DIAGONAL; n * n];
        for (i, row) in rows.into_iter().enumerate() {
            for (k, (forward, backward)) in row.into_iter().enumerate() {
                let j = i + 1 + k;
                cells[i * n + j] = forward;
                cells[j * n + i] = backward;
            }
        }
        Ok(Self {
            n,
            cells,
            headings: None,
        })
    }

    /// [`ScoreMatrix::compute`] searching the rotations of `rotations` as well: cell `(i, j)` is
    /// [`Metric::register_rotated`] of test grid `i` (rotated about its centre) against stored
    /// grid `j`, the best (θ, shift) with ties to the smaller `|θ|` (the learner's rule), and
    /// [`ScoreMatrix::heading_correction_deg`] its θ. A window of no rotation is exactly
    /// [`ScoreMatrix::compute`]. Rows in parallel; each test grid's rotations are prepared once,
    /// in its row (memory: one row's rotations per thread).
    pub fn compute_rotated(
        dataset: &Dataset,
        metric: Metric,
        window: RegistrationWindow,
        rotations: RotationWindow,
        progress: &dyn Progress,
    ) -> Result<Self> {
        rotations.validate()?;
        if rotations.is_off() {
            return Self::compute(dataset, metric, window, progress);
        }
        metric.validate()?;
        let prepared: Vec<_> = dataset
            .grids
            .par_iter()
            .map(|g| metric.prepare(&g.grid))
            .collect();
        let n = prepared.len();
        progress.begin(
            "registering pairs over rotations",
            (n * n.saturating_sub(1)) as u64,
        );
        let rows = (0..n)
            .into_par_iter()
            .map(|i| {
                let short = metric.prepare_rotations(&dataset.grids[i].grid, &rotations)?;
                let row = (0..n)
                    .map(|j| {
                        if j == i {
                            return Ok((DIAGONAL, 0.0));
                        }
                        let r = metric.register_rotated(&short, &prepared[j], window)?;
                        Ok((r.registration, r.rotation_deg()))
                    })
                    .collect::<std::result::Result<Vec<_>, placelearn_learner::LearnerError>>();
                progress.advance(n.saturating_sub(1) as u64);
                row
            })
            .collect::<std::result::Result<Vec<_>, _>>()?;
        progress.end();
        let (cells, headings) = rows.into_iter().flatten().unzip();
        Ok(Self {
            n,
            cells,
            headings: Some(headings),
        })
    }

    /// The matrix of `registration(test, stored)` for every ordered pair of `n` grids, without
    /// rotations (unit tests of what reads a matrix).
    #[cfg(test)]
    pub(crate) fn from_fn(n: usize, registration: impl Fn(usize, usize) -> Registration) -> Self {
        Self {
            n,
            cells: (0..n * n)
                .map(|i| match (i / n, i % n) {
                    (t, s) if t == s => DIAGONAL,
                    (t, s) => registration(t, s),
                })
                .collect(),
            headings: None,
        }
    }

    /// Number of grids.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True for a matrix of no grids.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The registration of test grid `test` against stored grid `stored` (`test ≠ stored`).
    pub fn get(&self, test: usize, stored: usize) -> &Registration {
        debug_assert_ne!(test, stored);
        &self.cells[test * self.n + stored]
    }

    /// The heading correction of [`ScoreMatrix::get`]`(test, stored)`: the rotation of the test
    /// grid, degrees counter-clockwise (0 when no rotation was searched).
    pub fn heading_correction_deg(&self, test: usize, stored: usize) -> f64 {
        debug_assert_ne!(test, stored);
        self.headings
            .as_ref()
            .map_or(0.0, |h| h[test * self.n + stored])
    }

    /// The matrix of the first `n` grids only (the dataset of a prefix of the places).
    ///
    /// # Panics
    ///
    /// When `n` exceeds the number of grids.
    pub fn prefix(&self, n: usize) -> Self {
        assert!(n <= self.n, "a prefix of {n} of {} grids", self.n);
        Self {
            n,
            cells: leading_block(&self.cells, self.n, n),
            headings: self.headings.as_ref().map(|h| leading_block(h, self.n, n)),
        }
    }
}

/// The leading `n × n` block of a row-major `size × size` matrix.
fn leading_block<T: Copy>(cells: &[T], size: usize, n: usize) -> Vec<T> {
    (0..n)
        .flat_map(|i| cells[i * size..i * size + n].iter().copied())
        .collect()
}
