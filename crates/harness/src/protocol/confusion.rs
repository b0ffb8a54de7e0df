//! How alike a study's places are to the learner, from their grids alone: every grid of a
//! dataset recognised by leave-one-out against all the others (the nearest case by the one
//! recognition rule, [`recognition_trace_among`]), counted as a confusion matrix by place name, and each
//! place's separation — the best score among its own other grids minus the best among other
//! places' grids ([`margins_among`] after every other grid is stored), averaged over its grids (positive:
//! the place's grids find each other first).

use crate::protocol::deciding_offers::deciding_offers;
use crate::protocol::learning_curve::{margins_among, recognition_trace_among};
use crate::protocol::score_matrix::ScoreMatrix;
use crate::simulate::dataset::Dataset;
use rayon::prelude::*;

/// Leave-one-out recognition of every grid of one or more datasets, pooled by place name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Confusion {
    /// Place names, in order of first appearance.
    pub places: Vec<String>,
    /// `counts[t][r]`: grids of place `t` recognised as place `r`.
    pub counts: Vec<Vec<u64>>,
    /// Per place: (sum, count) of the separation of its grids.
    separation: Vec<(f64, u64)>,
}

impl Confusion {
    /// The index of `name`, added when new.
    fn index(&mut self, name: &str) -> usize {
        if let Some(i) = self.places.iter().position(|p| p == name) {
            return i;
        }
        self.places.push(name.to_string());
        for row in &mut self.counts {
            row.push(0);
        }
        self.counts.push(vec![0; self.places.len()]);
        self.separation.push((0.0, 0));
        self.places.len() - 1
    }

    /// Adds the leave-one-out recognition of every grid of `dataset`, whose registrations are
    /// `matrix`.
    ///
    /// # Panics
    ///
    /// When the matrix is not the dataset's (another number of grids).
    pub fn add_dataset(&mut self, dataset: &Dataset, matrix: &ScoreMatrix) {
        assert_eq!(matrix.len(), dataset.grids.len(), "the dataset's matrix");
        let ids: Vec<usize> = dataset.places.iter().map(|p| self.index(p)).collect();
        // Each grid's winner and margin, in parallel, then counted in the grids' order.
        let answers: Vec<_> = (0..dataset.grids.len())
            .into_par_iter()
            .map(|t| {
                let place = dataset.grids[t].place;
                let own = |s: usize| dataset.grids[s].place == place;
                let others = (0..dataset.grids.len()).filter(|&s| s != t).map(Some);
                let offers = deciding_offers(matrix, t, others, own, true);
                let winner = recognition_trace_among(offers.iter().copied())
                    .last()
                    .map(|w| w.0);
                let margin = margins_among(offers, own).last().copied().flatten();
                (winner, margin)
            })
            .collect();
        for (grid, (winner, margin)) in dataset.grids.iter().zip(answers) {
            let Some(winner) = winner else {
                continue;
            };
            let truth = ids[grid.place];
            self.counts[truth][ids[dataset.grids[winner].place]] += 1;
            if let Some(margin) = margin {
                let s = &mut self.separation[truth];
                *s = (s.0 + margin, s.1 + 1);
            }
        }
    }

    /// Grids of place `p` recognised as their own place, as a fraction of its grids.
    pub fn accuracy(&self, p: usize) -> f64 {
        let total: u64 = self.counts[p].iter().sum();
        self.counts[p][p] as f64 / total.max(1) as f64
    }

    /// The mean separation of place `p`'s grids (`NaN` when none has both kinds of neighbour).
    pub fn separation(&self, p: usize) -> f64 {
        let (sum, n) = self.separation[p];
        sum / n as f64
    }

    /// The matrix and each place's accuracy and separation as CSV:
    /// `true_place,recognised_place,count` rows, then one `place,…` summary row per place under
    /// the header `place,grids,loo_accuracy,separation`.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("true_place,recognised_place,count\n");
        for (t, row) in self.counts.iter().enumerate() {
            for (r, &n) in row.iter().enumerate() {
                out.push_str(&format!("{},{},{n}\n", self.places[t], self.places[r]));
            }
        }
        out.push_str("\nplace,grids,loo_accuracy,separation\n");
        for (p, name) in self.places.iter().enumerate() {
            let grids: u64 = self.counts[p].iter().sum();
            out.push_str(&format!(
                "{name},{grids},{},{}\n",
                self.accuracy(p),
                self.separation(p)
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::dataset::LabelledGrid;
    use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
    use placelearn_learner::Registration;

    fn dataset(places: &[usize]) -> Dataset {
        let g = GridGeometry {
            rows: 2,
            cols: 2,
            cell_m: 1.0,
        };
        Dataset {
            places: vec!["a".into(), "b".into()],
            grids: places
                .iter()
                .map(|&place| LabelledGrid {
                    place,
                    position: Point2::new(0.0, 0.0),
                    scan_positions: vec![],
                    grid: EvidenceGrid::new(g, Point2::new(0.0, 0.0)).unwrap(),
                    compass_error_deg: 0.0,
                })
                .collect(),
        }
    }

    #[test]
    fn leave_one_out_counts_and_separations() {
        // Grids 0, 1 of place a; 2, 3 of place b. Scores: a's grids find each other; grid 2
        // scores highest against grid 0 (a confusion); grid 3 finds grid 2.
        let d = dataset(&[0, 0, 1, 1]);
        let scores = [
            [0.0, 9.0, 1.0, 2.0],
            [9.0, 0.0, 3.0, 1.0],
            [8.0, 1.0, 0.0, 5.0],
            [1.0, 1.0, 6.0, 0.0],
        ];
        let m = ScoreMatrix::from_fn(4, |t, s| Registration {
            score: scores[t][s],
            shift_rows: 0,
            shift_cols: 0,
            overlap_cells: 4,
        });
        let mut c = Confusion::default();
        c.add_dataset(&d, &m);
        assert_eq!(c.counts, vec![vec![2, 0], vec![1, 1]]);
        assert_eq!((c.accuracy(0), c.accuracy(1)), (1.0, 0.5));
        // a: (9 − 2) and (9 − 3); b: (5 − 8) and (6 − 1).
        assert_eq!(c.separation(0), 6.5);
        assert_eq!(c.separation(1), 1.0);
        // A second dataset pools by name.
        c.add_dataset(&d, &m);
        assert_eq!(c.counts, vec![vec![4, 0], vec![2, 2]]);
        assert!(c.to_csv().contains("b,a,2\n") && c.to_csv().contains("a,4,1,6.5\n"));
    }
}
