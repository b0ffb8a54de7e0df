//! Large case libraries for benchmarks: perturbed copies of simulated grids.
//!
//! Simulating 10 000 grids costs about a minute on two cores; a benchmark of recognition against
//! 10 000 cases instead simulates a few hundred and stores perturbed copies of them: each copy is
//! its source grid translated by up to ±4 cells each way (what the robot would see from up to
//! 0.6 m away, cells entering at the border at the prior), with 2% of its cells reset to the prior
//! (evidence lost) and 1% of them negated (evidence wrong).

use crate::seeds::rng_for;
use placelearn_grid::EvidenceGrid;
use rand::RngExt;

/// Largest translation of a copy, in cells each way.
pub const PERTURBATION_SHIFT_CELLS: i64 = 4;

/// `count` perturbed copies of `sources` (copy `k` of source `k mod sources.len()`), a pure
/// function of `seed`. Empty when `sources` is.
pub fn perturbed_copies(sources: &[EvidenceGrid], count: usize, seed: u64) -> Vec<EvidenceGrid> {
    if sources.is_empty() {
        return Vec::new();
    }
    (0..count)
        .map(|k| {
            let source = &sources[k % sources.len()];
            let mut rng = rng_for(seed, &[k as u64]);
            let g = *source.geometry();
            let dr = rng.random_range(-PERTURBATION_SHIFT_CELLS..=PERTURBATION_SHIFT_CELLS);
            let dc = rng.random_range(-PERTURBATION_SHIFT_CELLS..=PERTURBATION_SHIFT_CELLS);
            let (rows, cols) = (g.rows as i64, g.cols as i64);
            let values = (0..rows * cols)
                .map(|i| {
                    let (r, c) = (i / cols - dr, i % cols - dc);
                    let l = if (0..rows).contains(&r) && (0..cols).contains(&c) {
                        source.log_odds_at(r as usize, c as usize)
                    } else {
                        0.0
                    };
                    match rng.random_range(0..100) {
                        0 | 1 => 0.0,
                        2 => -l,
                        _ => l,
                    }
                })
                .collect();
            EvidenceGrid::from_log_odds(g, source.centre(), source.clamp_log_odds(), values)
                .expect("a copy has its source's geometry and clamp")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use placelearn_grid::{GridGeometry, Point2};

    #[test]
    fn copies_are_translated_and_perturbed_deterministically() {
        let g = GridGeometry {
            rows: 20,
            cols: 20,
            cell_m: 0.1,
        };
        let values = (0..400).map(|i| (i % 7) as f32 - 3.0).collect();
        let source = EvidenceGrid::from_log_odds(g, Point2::new(0.0, 0.0), 4.0, values).unwrap();
        let a = perturbed_copies(std::slice::from_ref(&source), 5, 9);
        assert_eq!(a.len(), 5);
        assert_eq!(a, perturbed_copies(std::slice::from_ref(&source), 5, 9));
        assert_ne!(a, perturbed_copies(std::slice::from_ref(&source), 5, 10));
        for copy in &a {
            assert_eq!(copy.geometry(), source.geometry());
            assert_ne!(copy.log_odds(), source.log_odds());
        }
        assert!(perturbed_copies(&[], 3, 1).is_empty());
    }
}
