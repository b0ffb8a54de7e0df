//! The ternary score `M = Σ F(s, l) = Σ s·l` at every shift at once, as a cross-correlation of
//! the two grids' class planes (`s, l ∈ {−1, 0, +1}`) computed by FFT.
//!
//! Both class planes are zero-padded to `P_r × P_c` with `P_r ≥ rows + m_r` and
//! `P_c ≥ cols + m_c` (`m` the largest shift of the window, clipped to the grid), rounded up to
//! a size with no prime factor above 5 so that `rustfft` runs its fast mixed-radix kernels.
//! That padding is exactly enough for the circular correlation
//! `IFFT(conj(FFT(s)) · FFT(l))[d] = Σ_x s[x]·l[x + d]` to equal the linear one at every shift
//! of the window: the stored cells a shifted short grid reaches beyond its edge are padding
//! zeros, never wrapped-around cells. The scores are integers; the transform computes them in
//! `f64` and each is rounded to the nearest integer, which is exact as long as the rounding
//! error stays below ½ — it is checked (below ¼) at every shift and an error is returned
//! otherwise. The best shift is chosen by [`Registration::is_better_than`], the tie-break of
//! every registration in this crate, so the result equals
//! [`register_ternary`](crate::register_ternary) and [`register_naive`](crate::register_naive)
//! with the [`TernaryMatch`](crate::TernaryMatch) of the same τ.
//!
//! `rustfft` is the well-kept pure-Rust FFT (SIMD kernels, any length, plans reusable across
//! threads); nothing here depends on how it factorises a length.

use crate::baselines::fft_plans::FftPlans;
use crate::error::LearnerError;
use crate::registration::{Registration, RegistrationWindow, check_same_geometry, overlap_cells};
use crate::ternary::{classify_with_threshold, log_odds_threshold, validate_tau};
use placelearn_grid::{EvidenceGrid, GridGeometry};
use rustfft::num_complex::Complex;
use std::ops::RangeInclusive;

/// The largest rounding error accepted before a score is rounded.
const MAX_ROUNDING_ERROR: f64 = 0.25;

/// One grid's class plane, padded and transformed for one [`TernaryCorrelator`].
#[derive(Debug, Clone, PartialEq)]
pub struct TernarySpectrum {
    geometry: GridGeometry,
    tau_bits: u32,
    padded: (usize, usize),
    /// The 2-D spectrum, column-major: frequency column `u`, row `v` at `u · P_r + v`.
    data: Vec<Complex<f64>>,
}

/// The ternary score at every shift of a window.
#[derive(Debug, Clone, PartialEq)]
pub struct ScoreSurface {
    geometry: GridGeometry,
    row_shifts: RangeInclusive<i32>,
    col_shifts: RangeInclusive<i32>,
    /// Row-major over (row shift, column shift).
    scores: Vec<i64>,
}

impl ScoreSurface {
    /// The row shifts covered.
    pub fn row_shifts(&self) -> RangeInclusive<i32> {
        self.row_shifts.clone()
    }

    /// The column shifts covered.
    pub fn col_shifts(&self) -> RangeInclusive<i32> {
        self.col_shifts.clone()
    }

    /// The score at shift (`d_row`, `d_col`), `None` outside the window.
    pub fn at(&self, d_row: i32, d_col: i32) -> Option<i64> {
        if !(self.row_shifts.contains(&d_row) && self.col_shifts.contains(&d_col)) {
            return None;
        }
        let width = self.col_shifts.clone().count();
        let i = (d_row - self.row_shifts.start()) as usize * width
            + (d_col - self.col_shifts.start()) as usize;
        Some(self.scores[i])
    }

    /// The best registration by [`Registration::is_better_than`].
    pub fn best(&self) -> Registration {
        let mut best: Option<Registration> = None;
        let mut scores = self.scores.iter();
        for d_row in self.row_shifts() {
            for d_col in self.col_shifts() {
                let score = *scores.next().expect("one score per shift");
                let candidate = Registration {
                    score: score as f64,
                    shift_rows: d_row,
                    shift_cols: d_col,
                    overlap_cells: overlap_cells(&self.geometry, d_row, d_col),
                };
                if best.is_none_or(|b| candidate.is_better_than(&b)) {
                    best = Some(candidate);
                }
            }
        }
        best.expect("the window always holds the shift (0, 0)")
    }
}

/// FFT plans and padding for one grid geometry, threshold τ and window.
#[derive(Clone)]
pub struct TernaryCorrelator {
    geometry: GridGeometry,
    tau: f32,
    threshold: f32,
    window: RegistrationWindow,
    plans: FftPlans,
}

impl std::fmt::Debug for TernaryCorrelator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TernaryCorrelator")
            .field("geometry", &self.geometry)
            .field("tau", &self.tau)
            .field("window", &self.window)
            .field("padded", &self.plans.padded)
            .finish_non_exhaustive()
    }
}

impl TernaryCorrelator {
    /// Plans the transforms for grids of `geometry`, threshold `tau` ∈ (0, 1) and `window`.
    pub fn new(
        geometry: GridGeometry,
        tau: f32,
        window: RegistrationWindow,
    ) -> Result<Self, LearnerError> {
        validate_tau(tau)?;
        geometry.validate()?;
        Ok(Self {
            geometry,
            tau,
            threshold: log_odds_threshold(tau),
            window,
            plans: FftPlans::new(&geometry, window),
        })
    }

    /// The padded transform size `(P_r, P_c)`.
    pub fn padded_size(&self) -> (usize, usize) {
        self.plans.padded
    }

    /// The threshold τ.
    pub fn tau(&self) -> f32 {
        self.tau
    }

    /// The registration window.
    pub fn window(&self) -> RegistrationWindow {
        self.window
    }

    /// The grid geometry.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// The spectrum of a grid's ternary class plane. Errors when its geometry differs.
    pub fn spectrum(&self, grid: &EvidenceGrid) -> Result<TernarySpectrum, LearnerError> {
        check_same_geometry(grid.geometry(), &self.geometry)?;
        let data = self.plans.spectrum(grid, |l| {
            f64::from(classify_with_threshold(l, self.threshold))
        });
        Ok(TernarySpectrum {
            geometry: self.geometry,
            tau_bits: self.tau.to_bits(),
            padded: self.plans.padded,
            data,
        })
    }

    /// The score of `short` against `stored` at every shift of the window.
    ///
    /// Errors when a spectrum was made by another correlator (geometry, τ or padding), or when
    /// a rounding error reaches ¼ (a guard: in `f64` the error is of order 10⁻¹² for the
    /// grids of this project).
    pub fn scores(
        &self,
        short: &TernarySpectrum,
        stored: &TernarySpectrum,
    ) -> Result<ScoreSurface, LearnerError> {
        self.check(short)?;
        self.check(stored)?;
        let values = self
            .plans
            .correlation(&self.geometry, self.window, &short.data, &stored.data);
        let mut scores = Vec::with_capacity(values.len());
        for (d_row, d_col, value) in values {
            let rounded = value.round();
            if (value - rounded).abs() >= MAX_ROUNDING_ERROR {
                return Err(LearnerError::Numerical(format!(
                    "FFT score {value} at shift ({d_row}, {d_col}) is not within \
                     {MAX_ROUNDING_ERROR} of an integer"
                )));
            }
            scores.push(rounded as i64);
        }
        Ok(ScoreSurface {
            geometry: self.geometry,
            row_shifts: self.window.row_shifts(&self.geometry),
            col_shifts: self.window.col_shifts(&self.geometry),
            scores,
        })
    }

    /// The best registration of `short` against `stored`: equal to
    /// [`register_ternary`](crate::register_ternary) on the same grids, τ and window.
    pub fn register(
        &self,
        short: &TernarySpectrum,
        stored: &TernarySpectrum,
    ) -> Result<Registration, LearnerError> {
        Ok(self.scores(short, stored)?.best())
    }

    /// Transforms and registers two grids (for one-off pairs).
    pub fn register_grids(
        &self,
        short: &EvidenceGrid,
        stored: &EvidenceGrid,
    ) -> Result<Registration, LearnerError> {
        self.register(&self.spectrum(short)?, &self.spectrum(stored)?)
    }

    fn check(&self, spectrum: &TernarySpectrum) -> Result<(), LearnerError> {
        check_same_geometry(&spectrum.geometry, &self.geometry)?;
        if spectrum.tau_bits != self.tau.to_bits() || spectrum.padded != self.plans.padded {
            return Err(LearnerError::MetricMismatch(format!(
                "spectrum of tau={} padded to {:?} used with tau={} padded to {:?}",
                f32::from_bits(spectrum.tau_bits),
                spectrum.padded,
                self.tau,
                self.plans.padded
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padded_sizes_are_5_smooth_and_large_enough() {
        use crate::baselines::fft_kernels::smooth_size;
        assert_eq!(smooth_size(96), 96);
        assert_eq!(smooth_size(97), 100);
        assert_eq!(smooth_size(127), 128);
        assert_eq!(smooth_size(1), 1);
        let g = GridGeometry::default();
        let c = TernaryCorrelator::new(g, 0.5, RegistrationWindow::half_grid(&g)).unwrap();
        assert_eq!(c.padded_size(), (96, 96));
        let whole = TernaryCorrelator::new(g, 0.5, RegistrationWindow::new(1000, 3)).unwrap();
        assert_eq!(whole.padded_size(), (128, 72));
    }

    #[test]
    fn spectra_of_another_correlator_are_refused() {
        let g = GridGeometry {
            rows: 6,
            cols: 5,
            cell_m: 0.1,
        };
        let grid = EvidenceGrid::new(g, placelearn_grid::Point2::new(0.0, 0.0)).unwrap();
        let a = TernaryCorrelator::new(g, 0.5, RegistrationWindow::new(2, 2)).unwrap();
        let b = TernaryCorrelator::new(g, 0.6, RegistrationWindow::new(2, 2)).unwrap();
        let c = TernaryCorrelator::new(g, 0.5, RegistrationWindow::new(5, 2)).unwrap();
        let sa = a.spectrum(&grid).unwrap();
        assert!(a.scores(&sa, &sa).is_ok());
        assert!(matches!(
            a.scores(&sa, &b.spectrum(&grid).unwrap()),
            Err(LearnerError::MetricMismatch(_))
        ));
        assert!(a.scores(&c.spectrum(&grid).unwrap(), &sa).is_err());
        let err = TernaryCorrelator::new(g, 1.5, RegistrationWindow::new(1, 1)).unwrap_err();
        assert!(err.to_string().contains("tau"), "{err}");
    }
}
