//! Recent places as context (docs/DECISIONS.md §15): a forward filter (hidden Markov model)
//! over places along a tour,
//! `P(place_t = k | grids ≤ t) ∝ L_t(k) · Σ_j T(j → k) · P(place_{t−1} = j | grids ≤ t − 1)`,
//! the likelihood `L_t` from each place's best registration score ([`ScoreLikelihood`]) and the
//! moves `T` from a training tour ([`PlaceTransitions`]); the first stop's prior is uniform. The
//! recognised place is the one of highest posterior, ties to the place whose best case was
//! stored first, so that with uniform moves the filter answers exactly as [`NearestCase`]
//! (crate::NearestCase) over all cases (tested).

use crate::error::LearnerError;
use crate::place_transitions::PlaceTransitions;
use crate::score_likelihood::{ScoreLikelihood, log_sum_exp};

/// A place's nearest case for one grid: the case's identifier (its storage position) and its
/// registered score.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaceBest {
    /// The case, by storage position (ties between places go to the smaller).
    pub case: usize,
    /// Its registered score against the grid.
    pub score: f64,
}

/// A forward filter over places.
#[derive(Debug, Clone)]
pub struct PlaceFilter {
    transitions: PlaceTransitions,
    likelihood: ScoreLikelihood,
    /// `ln P(place_{t−1} | grids ≤ t − 1)`, `None` before the first stop.
    log_posterior: Option<Vec<f64>>,
}

impl PlaceFilter {
    /// A filter with moves `transitions` and likelihood `likelihood`, before the first stop.
    pub fn new(transitions: PlaceTransitions, likelihood: ScoreLikelihood) -> Self {
        Self {
            transitions,
            likelihood,
            log_posterior: None,
        }
    }

    /// The number of places.
    pub fn places(&self) -> usize {
        self.transitions.places()
    }

    /// The moves between places.
    pub fn transitions(&self) -> &PlaceTransitions {
        &self.transitions
    }

    /// The likelihood of a stop's scores.
    pub fn likelihood(&self) -> &ScoreLikelihood {
        &self.likelihood
    }

    /// `ln` of the predicted distribution of the next place (uniform before the first stop).
    fn log_prediction(&self) -> Vec<f64> {
        let n = self.transitions.places();
        match &self.log_posterior {
            None => vec![-(n as f64).ln(); n],
            Some(post) => (0..n)
                .map(|k| {
                    log_sum_exp((0..n).map(|j| self.transitions.probability(j, k).ln() + post[j]))
                })
                .collect(),
        }
    }

    /// Observes the next stop: per place its nearest case (`None` for a place without a stored
    /// case). Returns the recognised place, `None` when no place has a case (the posterior is
    /// then the prediction).
    pub fn observe(&mut self, best: &[Option<PlaceBest>]) -> Result<Option<usize>, LearnerError> {
        let n = self.transitions.places();
        if best.len() != n {
            return Err(LearnerError::InvalidParameter {
                key: "places observed",
                value: best.len().to_string(),
                allowed: "the number of places of the transitions",
            });
        }
        let prediction = self.log_prediction();
        let scores: Vec<Option<f64>> = best.iter().map(|b| b.map(|b| b.score)).collect();
        let joint: Vec<f64> = self
            .likelihood
            .log_likelihoods(&scores)
            .iter()
            .zip(&prediction)
            .map(|(l, p)| l + p)
            .collect();
        let total = log_sum_exp(joint.iter().copied());
        if total == f64::NEG_INFINITY {
            self.log_posterior = Some(prediction);
            return Ok(None);
        }
        let mut winner: Option<(usize, f64, usize)> = None;
        for (k, (&j, b)) in joint.iter().zip(best).enumerate() {
            let Some(b) = b else { continue };
            let better = winner.is_none_or(|(_, wj, wcase)| j > wj || (j == wj && b.case < wcase));
            if better {
                winner = Some((k, j, b.case));
            }
        }
        self.log_posterior = Some(joint.iter().map(|j| j - total).collect());
        Ok(winner.map(|(k, _, _)| k))
    }

    /// The posterior over places after the last stop (`None` before the first).
    pub fn posterior(&self) -> Option<Vec<f64>> {
        self.log_posterior
            .as_ref()
            .map(|l| l.iter().map(|v| v.exp()).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn best(scores: &[f64]) -> Vec<Option<PlaceBest>> {
        scores
            .iter()
            .enumerate()
            .map(|(case, &score)| Some(PlaceBest { case, score }))
            .collect()
    }

    #[test]
    fn a_likely_move_overrules_a_slightly_better_score() {
        // Tour 0 → 1 → 0 → 1 …: after place 0, place 1 is expected.
        let tour: Vec<usize> = (0..20).map(|i| i % 2).chain([2, 0, 2]).collect();
        let moves = PlaceTransitions::from_tour(&tour, 3, 0.1).unwrap();
        let mut filter = PlaceFilter::new(moves, ScoreLikelihood::new(1.0).unwrap());
        assert_eq!(filter.observe(&best(&[10.0, 0.0, 0.0])).unwrap(), Some(0));
        // Place 2 scores a little better than place 1, but 0 → 1 is the usual move.
        assert_eq!(filter.observe(&best(&[0.0, 9.5, 10.0])).unwrap(), Some(1));
        let p = filter.posterior().unwrap();
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        // Without context the better score wins.
        let mut plain = PlaceFilter::new(
            PlaceTransitions::uniform(3).unwrap(),
            ScoreLikelihood::new(1.0).unwrap(),
        );
        plain.observe(&best(&[10.0, 0.0, 0.0])).unwrap();
        assert_eq!(plain.observe(&best(&[0.0, 9.5, 10.0])).unwrap(), Some(2));
    }

    #[test]
    fn ties_go_to_the_place_whose_case_was_stored_first_and_no_case_is_no_answer() {
        let mut f = PlaceFilter::new(
            PlaceTransitions::uniform(2).unwrap(),
            ScoreLikelihood::new(1.0).unwrap(),
        );
        let tied = [
            Some(PlaceBest {
                case: 7,
                score: 3.0,
            }),
            Some(PlaceBest {
                case: 4,
                score: 3.0,
            }),
        ];
        assert_eq!(f.observe(&tied).unwrap(), Some(1));
        assert_eq!(f.observe(&[None, None]).unwrap(), None);
        assert!(f.observe(&[None]).is_err());
    }
}
