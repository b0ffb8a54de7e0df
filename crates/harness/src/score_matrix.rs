//! The pairwise registered-score matrix of a dataset: a registration depends only on the pair
//! of grids, so it is computed once per dataset and metric and the runs index it.

use crate::dataset::Dataset;
use crate::error::Result;
use crate::progress::Progress;
use placelearn_learner::{Metric, Registration, RegistrationWindow};
use rayon::prelude::*;

/// `registration(test, stored)` for every ordered pair of distinct grids.
#[derive(Debug, Clone)]
pub struct ScoreMatrix {
    n: usize,
    cells: Vec<Registration>,
}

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
        let diagonal = Registration {
            score: f64::NAN,
            shift_rows: 0,
            shift_cols: 0,
            overlap_cells: 0,
        };
        let mut cells = vec![diagonal; n * n];
        for (i, row) in rows.into_iter().enumerate() {
            for (k, (forward, backward)) in row.into_iter().enumerate() {
                let j = i + 1 + k;
                cells[i * n + j] = forward;
                cells[j * n + i] = backward;
            }
        }
        Ok(Self { n, cells })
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

    /// The matrix of the first `n` grids only (the dataset of a prefix of the places).
    ///
    /// # Panics
    ///
    /// When `n` exceeds the number of grids.
    pub fn prefix(&self, n: usize) -> Self {
        assert!(n <= self.n, "a prefix of {n} of {} grids", self.n);
        Self {
            n,
            cells: (0..n)
                .flat_map(|i| self.cells[i * self.n..i * self.n + n].iter().copied())
                .collect(),
        }
    }
}
