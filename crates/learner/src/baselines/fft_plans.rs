//! The FFT plans of a correlation of two grids of one geometry over one registration window,
//! shared by the ternary correlator (F by FFT) and the log-odds correlator: the padded size,
//! a grid's padded spectrum, and the inverse transform of a pair's cross spectrum read at every
//! shift of the window.

use crate::baselines::fft_kernels::{process, smooth_size, transpose};
use crate::registration::RegistrationWindow;
use placelearn_grid::{EvidenceGrid, GridGeometry};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

/// The padded transform size `(P_r, P_c)` for grids of `geometry` and shifts of `window`: the
/// smallest 5-smooth sizes with `P ≥ len + m` (`m` the window's largest shift, clipped to the
/// grid), enough for the circular correlation to equal the linear one at every shift.
pub(crate) fn padded_for(geometry: &GridGeometry, window: RegistrationWindow) -> (usize, usize) {
    let m_r = *window.row_shifts(geometry).end() as usize;
    let m_c = *window.col_shifts(geometry).end() as usize;
    (
        smooth_size(geometry.rows + m_r),
        smooth_size(geometry.cols + m_c),
    )
}

/// Forward and inverse plans of one padded size.
#[derive(Clone)]
pub(crate) struct FftPlans {
    /// The padded transform size `(P_r, P_c)`.
    pub(crate) padded: (usize, usize),
    forward_rows: Arc<dyn Fft<f64>>,
    forward_cols: Arc<dyn Fft<f64>>,
    inverse_rows: Arc<dyn Fft<f64>>,
    inverse_cols: Arc<dyn Fft<f64>>,
}

impl FftPlans {
    /// Plans the transforms for grids of `geometry` and the shifts of `window`.
    pub(crate) fn new(geometry: &GridGeometry, window: RegistrationWindow) -> Self {
        let padded = padded_for(geometry, window);
        let mut planner = FftPlanner::new();
        Self {
            padded,
            forward_rows: planner.plan_fft_forward(padded.1),
            forward_cols: planner.plan_fft_forward(padded.0),
            inverse_rows: planner.plan_fft_inverse(padded.1),
            inverse_cols: planner.plan_fft_inverse(padded.0),
        }
    }

    /// The padded spectrum of `value` of each cell of `grid` (the transpose of the 2-D DFT, as
    /// [`FftPlans::correlation`] takes it): row transforms of the grid's rows (rows past the
    /// grid stay zero), then column transforms on the transpose.
    pub(crate) fn spectrum(
        &self,
        grid: &EvidenceGrid,
        value: impl Fn(f32) -> f64,
    ) -> Vec<Complex<f64>> {
        let (pr, pc) = self.padded;
        let geometry = grid.geometry();
        let mut rows = vec![Complex::new(0.0, 0.0); pr * pc];
        for (r, row) in grid.log_odds().chunks_exact(geometry.cols).enumerate() {
            for (c, &l) in row.iter().enumerate() {
                rows[r * pc + c].re = value(l);
            }
        }
        process(&*self.forward_rows, &mut rows[..geometry.rows * pc]);
        let mut data = transpose(&rows, pr, pc);
        process(&*self.forward_cols, &mut data);
        data
    }

    /// The correlation `Σ short · stored` at every shift of `window`, `(d_row, d_col, value)`
    /// in row-major order of the shifts, from the two grids' padded spectra: the inverse
    /// transform of `conj(short) · stored`, scaled by `1 / (P_r P_c)`.
    pub(crate) fn correlation(
        &self,
        geometry: &GridGeometry,
        window: RegistrationWindow,
        short: &[Complex<f64>],
        stored: &[Complex<f64>],
    ) -> Vec<(i32, i32, f64)> {
        let (pr, pc) = self.padded;
        let mut product: Vec<Complex<f64>> = short
            .iter()
            .zip(stored)
            .map(|(s, l)| s.conj() * l)
            .collect();
        process(&*self.inverse_cols, &mut product);
        let mut rows = transpose(&product, pc, pr);
        let row_shifts = window.row_shifts(geometry);
        let col_shifts = window.col_shifts(geometry);
        let wrap = |d: i32, p: usize| {
            if d < 0 {
                p - d.unsigned_abs() as usize
            } else {
                d as usize
            }
        };
        let scale = 1.0 / (pr * pc) as f64;
        let mut values =
            Vec::with_capacity(row_shifts.clone().count() * col_shifts.clone().count());
        for d_row in row_shifts {
            let at = wrap(d_row, pr) * pc;
            process(&*self.inverse_rows, &mut rows[at..at + pc]);
            for d_col in col_shifts.clone() {
                values.push((d_row, d_col, rows[at + wrap(d_col, pc)].re * scale));
            }
        }
        values
    }
}
