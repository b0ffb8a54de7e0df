//! Moves between places learned from a labelled tour (docs/DECISIONS.md §15): the count of each
//! move `j → k` between consecutive stops, smoothed by an additive pseudo-count `α`,
//! `T(j → k) = (c_jk + α) / (n_j + α·N)` with `n_j` the moves out of `j` and `N` the places.
//! `α` is fitted on the tour itself by leave-one-out: each move is predicted from the counts of
//! every other move, and the `α` of [`PSEUDO_COUNT_GRID`] with the highest total log-probability
//! wins (ties to the larger `α`, the weaker context).

use crate::error::LearnerError;

/// The pseudo-counts the fit chooses from: `10^(k/4)` for `k = −12 … 8` (0.001 to 100).
pub fn pseudo_count_grid() -> impl Iterator<Item = f64> {
    (-12..=8).map(|k| 10f64.powf(f64::from(k) / 4.0))
}

/// Name of the pseudo-count grid in the docs (its values are [`pseudo_count_grid`]).
pub const PSEUDO_COUNT_GRID: &str = "10^(k/4), k = -12 to 8";

/// Smoothed counts of the moves between consecutive stops of a tour.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceTransitions {
    places: usize,
    /// `counts[j · places + k]`: moves from place `j` to place `k`.
    counts: Vec<f64>,
    /// Moves out of each place.
    totals: Vec<f64>,
    pseudo_count: f64,
}

/// The tour's moves `(from, to)`, checked against the number of places.
fn moves(labels: &[usize], places: usize) -> Result<Vec<(usize, usize)>, LearnerError> {
    if let Some(&bad) = labels.iter().find(|&&l| l >= places) {
        return Err(LearnerError::InvalidParameter {
            key: "tour place",
            value: bad.to_string(),
            allowed: "a place index below the number of places",
        });
    }
    Ok(labels.windows(2).map(|w| (w[0], w[1])).collect())
}

impl PlaceTransitions {
    /// The moves of a tour whose stops are at places `labels` (each below `places`), smoothed
    /// by `pseudo_count` (finite, > 0).
    pub fn from_tour(
        labels: &[usize],
        places: usize,
        pseudo_count: f64,
    ) -> Result<Self, LearnerError> {
        if !(pseudo_count.is_finite() && pseudo_count > 0.0) {
            return Err(LearnerError::InvalidParameter {
                key: "pseudo_count",
                value: pseudo_count.to_string(),
                allowed: "finite and > 0",
            });
        }
        if places == 0 {
            return Err(LearnerError::InvalidParameter {
                key: "places",
                value: "0".into(),
                allowed: "at least 1",
            });
        }
        let mut counts = vec![0.0; places * places];
        let mut totals = vec![0.0; places];
        for (j, k) in moves(labels, places)? {
            counts[j * places + k] += 1.0;
            totals[j] += 1.0;
        }
        Ok(Self {
            places,
            counts,
            totals,
            pseudo_count,
        })
    }

    /// The moves of a tour with the pseudo-count fitted by leave-one-out on the tour itself.
    pub fn fitted(labels: &[usize], places: usize) -> Result<Self, LearnerError> {
        let alpha = fit_pseudo_count(labels, places)?;
        Self::from_tour(labels, places, alpha)
    }

    /// Every move equally likely (no tour): the context that changes nothing.
    pub fn uniform(places: usize) -> Result<Self, LearnerError> {
        Self::from_tour(&[], places, 1.0)
    }

    /// The number of places.
    pub fn places(&self) -> usize {
        self.places
    }

    /// The pseudo-count `α`.
    pub fn pseudo_count(&self) -> f64 {
        self.pseudo_count
    }

    /// `T(from → to)`; every row sums to 1.
    pub fn probability(&self, from: usize, to: usize) -> f64 {
        let n = self.places as f64;
        (self.counts[from * self.places + to] + self.pseudo_count)
            / (self.totals[from] + self.pseudo_count * n)
    }
}

/// The pseudo-count of [`pseudo_count_grid`] that best predicts each move of the tour from all
/// its other moves (leave-one-out log-probability; ties to the larger). A tour of fewer than
/// two moves gives the largest.
pub fn fit_pseudo_count(labels: &[usize], places: usize) -> Result<f64, LearnerError> {
    let all = PlaceTransitions::from_tour(labels, places, 1.0)?;
    let moves = moves(labels, places)?;
    let n = places as f64;
    let mut best = (f64::NEG_INFINITY, f64::NAN);
    for alpha in pseudo_count_grid() {
        let log_p: f64 = moves
            .iter()
            .map(|&(j, k)| {
                let c = all.counts[j * places + k] - 1.0;
                let t = all.totals[j] - 1.0;
                ((c + alpha) / (t + alpha * n)).ln()
            })
            .sum();
        if log_p >= best.0 {
            best = (log_p, alpha);
        }
    }
    Ok(best.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_sum_to_one_and_seen_moves_are_likelier() {
        let t = PlaceTransitions::from_tour(&[0, 1, 2, 1, 0, 1], 3, 0.5).unwrap();
        for j in 0..3 {
            let sum: f64 = (0..3).map(|k| t.probability(j, k)).sum();
            assert!((sum - 1.0).abs() < 1e-12);
        }
        // From 0 the tour went to 1 twice, never to 2.
        assert!(t.probability(0, 1) > t.probability(0, 2));
        assert_eq!(t.probability(0, 1), (2.0 + 0.5) / (2.0 + 1.5));
    }

    #[test]
    fn uniform_is_uniform() {
        let t = PlaceTransitions::uniform(4).unwrap();
        assert!((0..4).all(|k| t.probability(2, k) == 0.25));
    }

    #[test]
    fn a_repeating_tour_fits_a_small_pseudo_count_and_a_random_one_a_large() {
        let cycle: Vec<usize> = (0..40).map(|i| i % 4).collect();
        assert_eq!(fit_pseudo_count(&cycle, 4).unwrap(), 0.001);
        // Every move once: nothing but the pseudo-count predicts a held-out move.
        let once = [0, 1, 2, 3, 0, 2, 1, 3, 2, 0, 3, 1, 0];
        assert_eq!(fit_pseudo_count(&once, 4).unwrap(), 100.0);
        assert_eq!(fit_pseudo_count(&[2], 4).unwrap(), 100.0);
    }

    #[test]
    fn bad_input_is_refused() {
        assert!(PlaceTransitions::from_tour(&[0, 5], 3, 1.0).is_err());
        assert!(PlaceTransitions::from_tour(&[0, 1], 3, 0.0).is_err());
        assert!(PlaceTransitions::from_tour(&[0, 1], 3, f64::NAN).is_err());
        assert!(PlaceTransitions::from_tour(&[], 0, 1.0).is_err());
    }
}
