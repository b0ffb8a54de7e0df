//! A translation-invariant global descriptor (`dft-magnitude`, issue 28 part 6): the magnitude
//! of the 2-D discrete Fourier transform of the log-odds grid (unknown = 0), normalised to unit
//! length, matched by cosine similarity; nearest stored case wins.
//!
//! By the shift theorem a circular shift of the grid multiplies each Fourier coefficient by a
//! phase, so `|DFT|` is exactly invariant under circular shifts, and approximately under a
//! translation of the robot (the content that leaves one edge is not the content that enters
//! the other). This is the Fourier–Mellin family's translation-invariant stage (Casasent &
//! Psaltis 1976; Chen, Defrise & Deconinck 1994, "Symmetric phase-only matched filtering of
//! Fourier–Mellin transforms for image registration and recognition", IEEE PAMI), used as a
//! place signature; `|DFT|²` is the DFT of the grid's circular autocorrelation, so the
//! autocorrelation signature carries the same information.
//!
//! **Definition.** `X(u, v) = Σ_{r,c} l[r, c] · e^{−2πi (u r / rows + v c / cols)}` over the
//! unpadded `rows × cols` grid; the descriptor is `m = |X| / ‖|X|‖₂` over every `(u, v)` (the
//! all-unknown grid's is all zeros). Score of a pair: the cosine `m_query · m_stored` in [0, 1]
//! (0 against an all-zero descriptor); the ranking equals the L2 distance of the normalised
//! magnitudes, `‖m_q − m_s‖² = 2 − 2 · cos`. Ties go to the case stored first; the position
//! estimate is the retrieved case's position (a magnitude has no phase, so no shift).

use crate::baselines::fft_kernels::{process, transpose};
use crate::baselines::recognizer::{
    PairScore, PlaceGuess, PlaceRecognizer, SensedCase, best_pair_guess, check_place,
};
use crate::error::LearnerError;
use crate::registration::check_same_geometry;
use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// The normalised `|DFT|` of one grid, column-major: frequency `u` of the rows and `v` of the
/// columns at `v · rows + u`.
#[derive(Debug, Clone, PartialEq)]
pub struct DftMagnitude {
    geometry: GridGeometry,
    magnitudes: Vec<f64>,
}

impl DftMagnitude {
    /// The descriptor of a grid, by FFT.
    pub fn of(grid: &EvidenceGrid) -> Self {
        let geometry = *grid.geometry();
        let (rows, cols) = (geometry.rows, geometry.cols);
        let mut planner = FftPlanner::new();
        let mut data: Vec<Complex<f64>> = grid
            .log_odds()
            .iter()
            .map(|&l| Complex::new(f64::from(l), 0.0))
            .collect();
        process(&*planner.plan_fft_forward(cols), &mut data);
        let mut data = transpose(&data, rows, cols);
        process(&*planner.plan_fft_forward(rows), &mut data);
        Self::from_magnitudes(geometry, data.iter().map(|x| x.norm()).collect())
    }

    /// The descriptor from raw magnitudes (column-major), normalised to unit length.
    fn from_magnitudes(geometry: GridGeometry, mut magnitudes: Vec<f64>) -> Self {
        let norm = magnitudes.iter().map(|m| m * m).sum::<f64>().sqrt();
        if norm > 0.0 {
            magnitudes.iter_mut().for_each(|m| *m /= norm);
        }
        Self {
            geometry,
            magnitudes,
        }
    }

    /// The normalised magnitude at frequency (`u` of the rows, `v` of the columns).
    pub fn at(&self, u: usize, v: usize) -> f64 {
        self.magnitudes[v * self.geometry.rows + u]
    }

    /// The cosine similarity `m · m'` of two descriptors, in [0, 1].
    ///
    /// Errors when they were made from grids of different geometry.
    pub fn similarity(&self, other: &DftMagnitude) -> Result<f64, LearnerError> {
        check_same_geometry(&self.geometry, &other.geometry)?;
        Ok(self
            .magnitudes
            .iter()
            .zip(&other.magnitudes)
            .map(|(a, b)| a * b)
            .sum())
    }
}

/// A library of `|DFT|` descriptors, nearest case by cosine similarity.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DftMagnitudeLibrary {
    cases: Vec<(String, Point2, DftMagnitude)>,
}

impl DftMagnitudeLibrary {
    /// An empty library.
    pub fn new() -> Self {
        Self::default()
    }

    fn pair_scores_of(&self, case: &SensedCase) -> Result<Vec<PairScore>, LearnerError> {
        let query = DftMagnitude::of(case.grid());
        self.cases
            .iter()
            .map(|(_, position, stored)| {
                Ok(PairScore {
                    score: query.similarity(stored)?,
                    estimated_position: Some(*position),
                })
            })
            .collect()
    }
}

impl PlaceRecognizer for DftMagnitudeLibrary {
    fn label(&self) -> String {
        "dft-magnitude(cosine)".into()
    }

    fn store(&mut self, place: &str, case: &SensedCase) -> Result<(), LearnerError> {
        check_place(place)?;
        if let Some((_, _, first)) = self.cases.first() {
            check_same_geometry(case.grid().geometry(), &first.geometry)?;
        }
        self.cases.push((
            place.to_owned(),
            case.position(),
            DftMagnitude::of(case.grid()),
        ));
        Ok(())
    }

    fn recognize(&self, case: &SensedCase) -> Result<PlaceGuess, LearnerError> {
        let scores = self.pair_scores_of(case)?;
        best_pair_guess(&scores, |i| &self.cases[i].0)
    }

    fn pair_scores(&self, case: &SensedCase) -> Option<Result<Vec<PairScore>, LearnerError>> {
        Some(self.pair_scores_of(case))
    }

    fn stored_cases(&self) -> usize {
        self.cases.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(rows: usize, cols: usize, f: impl Fn(usize, usize) -> f32) -> EvidenceGrid {
        let geometry = GridGeometry {
            rows,
            cols,
            cell_m: 0.15,
        };
        let values = (0..rows * cols).map(|i| f(i / cols, i % cols)).collect();
        EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 10.0, values).unwrap()
    }

    fn pattern(r: usize, c: usize) -> f32 {
        (((r * 7 + c * 13 + r * c) % 11) as f32 - 5.0) / 2.0
    }

    /// The obviously-right DFT: the double sum, per frequency.
    fn naive(grid: &EvidenceGrid) -> DftMagnitude {
        let g = *grid.geometry();
        let mut magnitudes = vec![0.0; g.rows * g.cols];
        for v in 0..g.cols {
            for u in 0..g.rows {
                let mut x = Complex::new(0.0, 0.0);
                for r in 0..g.rows {
                    for c in 0..g.cols {
                        let phase = -2.0
                            * std::f64::consts::PI
                            * ((u * r) as f64 / g.rows as f64 + (v * c) as f64 / g.cols as f64);
                        x += Complex::from_polar(f64::from(grid.log_odds_at(r, c)), phase);
                    }
                }
                magnitudes[v * g.rows + u] = x.norm();
            }
        }
        DftMagnitude::from_magnitudes(g, magnitudes)
    }

    #[test]
    fn the_fft_equals_the_double_sum() {
        for (rows, cols) in [(1, 1), (3, 5), (8, 6), (7, 7)] {
            let g = grid(rows, cols, pattern);
            let (fast, slow) = (DftMagnitude::of(&g), naive(&g));
            for u in 0..rows {
                for v in 0..cols {
                    assert!(
                        (fast.at(u, v) - slow.at(u, v)).abs() < 1e-12,
                        "{rows}×{cols}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_magnitude_is_invariant_under_a_circular_shift() {
        let (rows, cols) = (12, 10);
        let g = grid(rows, cols, pattern);
        let shifted = grid(rows, cols, |r, c| pattern((r + 5) % rows, (c + 3) % cols));
        let (a, b) = (DftMagnitude::of(&g), DftMagnitude::of(&shifted));
        for u in 0..rows {
            for v in 0..cols {
                assert!((a.at(u, v) - b.at(u, v)).abs() < 1e-12);
            }
        }
        assert!((a.similarity(&b).unwrap() - 1.0).abs() < 1e-12);
        // A transposed-like pattern is not the same signature.
        let other = grid(rows, cols, |r, c| pattern(c % rows, r % cols) * 0.5 + 1.0);
        assert!(a.similarity(&DftMagnitude::of(&other)).unwrap() < 0.99);
        // The all-unknown grid has the zero descriptor and similarity 0.
        let empty = DftMagnitude::of(&grid(rows, cols, |_, _| 0.0));
        assert_eq!(empty.similarity(&a).unwrap(), 0.0);
        assert!(
            a.similarity(&DftMagnitude::of(&grid(3, 3, pattern)))
                .is_err()
        );
    }

    #[test]
    fn a_circularly_shifted_case_is_recognised() {
        let (rows, cols) = (12, 10);
        let case = |f: &dyn Fn(usize, usize) -> f32| {
            SensedCase::new(grid(rows, cols, f), Vec::new()).unwrap()
        };
        let mut library = DftMagnitudeLibrary::new();
        assert!(library.recognize(&case(&pattern)).is_err());
        library
            .store("a", &case(&|r, c| pattern(c % rows, r % cols)))
            .unwrap();
        library.store("b", &case(&pattern)).unwrap();
        let guess = library
            .recognize(&case(&|r, c| pattern((r + 7) % rows, (c + 1) % cols)))
            .unwrap();
        assert_eq!((guess.place.as_str(), guess.case_index), ("b", Some(1)));
        assert!((guess.score - 1.0).abs() < 1e-12);
        let wrong = SensedCase::new(grid(3, 3, pattern), Vec::new()).unwrap();
        assert!(library.store("c", &wrong).is_err());
        assert!(library.recognize(&wrong).is_err());
    }
}
