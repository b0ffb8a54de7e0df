//! Plain correlation of two log-odds evidence grids, `C(d) = Σ_x s[x] · l[x + d]` over the
//! overlapping cells (unknown cells are log-odds 0 and add nothing), maximised over the shifts
//! of a [`RegistrationWindow`]: registration without the ternary classes (issue 28, part 6).
//!
//! This is the classic template-matching score of occupancy grids — Moravec & Elfes (1985) and
//! Elfes (1987) match sonar maps by summing products of occupancy values over a search of
//! translations — written on log-odds so that free and occupied evidence count with opposite
//! signs and the prior counts nothing. The reference is the crate's own exhaustive loop,
//! [`register_naive`](crate::register_naive) with [`LogOddsProduct`] as the cell match.
//!
//! **FFT path.** Both grids are zero-padded to the size of F's FFT path
//! ([`TernaryCorrelator`](crate::baselines::TernaryCorrelator)), enough for the circular
//! correlation to equal the linear one at every shift of the window, and `C` is computed at
//! every shift by `IFFT(conj(FFT(s)) · FFT(l))`. The scores are real numbers, so the transform's
//! rounding could reorder near-equal shifts; the FFT therefore only *nominates*: every shift whose
//! FFT score is within `2 · tol` of the FFT maximum is rescored by the direct sum (in
//! `register_naive`'s order, so bit for bit its score), and the best of those by
//! [`Registration::is_better_than`] is the answer. With `tol` a bound on the FFT's error at
//! each shift, the true best shift (and every shift tied with it) is always nominated, so the
//! answer equals `register_naive`'s exactly (held by a property test). `tol` is
//! [`FFT_RELATIVE_TOLERANCE`] `· ‖s‖₂ · ‖l‖₂`: by Cauchy–Schwarz every score is at most
//! `‖s‖₂‖l‖₂` in size, and an FFT correlation of length `N` errs by about
//! `log₂ N · ε · ‖s‖₂‖l‖₂` (Higham, *Accuracy and Stability of Numerical Algorithms*, §24.1),
//! about `10⁻¹⁴ ‖s‖‖l‖` for the padded 96 × 96 transform, five orders of magnitude inside the
//! tolerance.

use crate::baselines::fft_plans::FftPlans;
use crate::cell_match::CellMatch;
use crate::error::LearnerError;
use crate::registration::{
    Registration, RegistrationWindow, check_same_geometry, overlap, overlap_cells,
};
use placelearn_grid::{EvidenceGrid, GridGeometry};
use rustfft::num_complex::Complex;

/// The FFT's error bound at a shift, relative to `‖s‖₂ · ‖l‖₂` (see the module docs).
pub const FFT_RELATIVE_TOLERANCE: f64 = 1e-9;

/// The cell match of plain correlation: the product of the two log-odds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LogOddsProduct;

impl CellMatch for LogOddsProduct {
    fn name(&self) -> &'static str {
        "log-odds-product"
    }

    fn cell_score(&self, short_log_odds: f32, stored_log_odds: f32) -> f64 {
        f64::from(short_log_odds) * f64::from(stored_log_odds)
    }
}

/// The correlation at one shift by the direct sum, in [`register_naive`](crate::register_naive)'s
/// order (rows, then columns, of the overlap), so bit for bit its score. Requires the same
/// geometry and `|d| < len` on each axis.
pub fn correlation_at(short: &EvidenceGrid, stored: &EvidenceGrid, d_row: i32, d_col: i32) -> f64 {
    let geometry = short.geometry();
    let (r0, r1) = overlap(d_row, geometry.rows);
    let (c0, c1) = overlap(d_col, geometry.cols);
    let mut score = 0.0;
    for r in r0..r1 {
        let rs = (r as i64 + i64::from(d_row)) as usize;
        for c in c0..c1 {
            let cs = (c as i64 + i64::from(d_col)) as usize;
            score += LogOddsProduct.cell_score(short.log_odds_at(r, c), stored.log_odds_at(rs, cs));
        }
    }
    score
}

/// One grid prepared for a [`LogOddsCorrelator`]: its log-odds, their norm and their padded
/// spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct LogOddsSpectrum {
    grid: EvidenceGrid,
    padded: (usize, usize),
    norm: f64,
    /// The 2-D spectrum, column-major: frequency column `u`, row `v` at `u · P_r + v`.
    data: Vec<Complex<f64>>,
}

impl LogOddsSpectrum {
    /// The grid it was made from.
    pub fn grid(&self) -> &EvidenceGrid {
        &self.grid
    }
}

/// FFT plans and padding for the correlation of log-odds grids of one geometry over one window.
#[derive(Clone)]
pub struct LogOddsCorrelator {
    geometry: GridGeometry,
    window: RegistrationWindow,
    plans: FftPlans,
}

impl std::fmt::Debug for LogOddsCorrelator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LogOddsCorrelator")
            .field("geometry", &self.geometry)
            .field("window", &self.window)
            .field("padded", &self.plans.padded)
            .finish_non_exhaustive()
    }
}

impl LogOddsCorrelator {
    /// Plans the transforms for grids of `geometry` and the shifts of `window`.
    pub fn new(geometry: GridGeometry, window: RegistrationWindow) -> Result<Self, LearnerError> {
        geometry.validate()?;
        Ok(Self {
            geometry,
            window,
            plans: FftPlans::new(&geometry, window),
        })
    }

    /// The grid geometry.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// The registration window.
    pub fn window(&self) -> RegistrationWindow {
        self.window
    }

    /// A grid's padded spectrum. Errors when its geometry differs.
    pub fn spectrum(&self, grid: &EvidenceGrid) -> Result<LogOddsSpectrum, LearnerError> {
        check_same_geometry(grid.geometry(), &self.geometry)?;
        let norm_sq: f64 = grid
            .log_odds()
            .iter()
            .map(|&l| f64::from(l) * f64::from(l))
            .sum();
        let data = self.plans.spectrum(grid, f64::from);
        Ok(LogOddsSpectrum {
            grid: grid.clone(),
            padded: self.plans.padded,
            norm: norm_sq.sqrt(),
            data,
        })
    }

    /// The FFT's correlation at every shift of the window, `(d_row, d_col, score)` in row-major
    /// order of the shifts; each within `tol` of the direct sum (module docs).
    ///
    /// Errors when a spectrum was made for another geometry or padding.
    pub fn fft_scores(
        &self,
        short: &LogOddsSpectrum,
        stored: &LogOddsSpectrum,
    ) -> Result<Vec<(i32, i32, f64)>, LearnerError> {
        self.check(short)?;
        self.check(stored)?;
        let scores = self
            .plans
            .correlation(&self.geometry, self.window, &short.data, &stored.data);
        Ok(scores)
    }

    /// The FFT's error bound for this pair, `FFT_RELATIVE_TOLERANCE · ‖s‖₂ · ‖l‖₂`.
    pub fn tolerance(&self, short: &LogOddsSpectrum, stored: &LogOddsSpectrum) -> f64 {
        FFT_RELATIVE_TOLERANCE * short.norm * stored.norm
    }

    /// The best registration of `short` against `stored`: the FFT nominates, the direct sum
    /// decides; equal to `register_naive` with [`LogOddsProduct`] (score, shift, overlap).
    pub fn register(
        &self,
        short: &LogOddsSpectrum,
        stored: &LogOddsSpectrum,
    ) -> Result<Registration, LearnerError> {
        let scores = self.fft_scores(short, stored)?;
        let tol = self.tolerance(short, stored);
        let top = scores.iter().map(|s| s.2).fold(f64::NEG_INFINITY, f64::max);
        let mut best: Option<Registration> = None;
        for &(d_row, d_col, _) in scores.iter().filter(|s| s.2 >= top - 2.0 * tol) {
            let candidate = Registration {
                score: correlation_at(&short.grid, &stored.grid, d_row, d_col),
                shift_rows: d_row,
                shift_cols: d_col,
                overlap_cells: overlap_cells(&self.geometry, d_row, d_col),
            };
            if best.is_none_or(|b| candidate.is_better_than(&b)) {
                best = Some(candidate);
            }
        }
        best.ok_or_else(|| {
            LearnerError::Numerical(format!("no FFT correlation score is a number (top {top})"))
        })
    }

    fn check(&self, spectrum: &LogOddsSpectrum) -> Result<(), LearnerError> {
        check_same_geometry(spectrum.grid.geometry(), &self.geometry)?;
        if spectrum.padded != self.plans.padded {
            return Err(LearnerError::MetricMismatch(format!(
                "log-odds spectrum padded to {:?} used with a correlator padded to {:?}",
                spectrum.padded, self.plans.padded
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registration::register_naive;
    use placelearn_grid::Point2;

    fn grid(geometry: GridGeometry, f: impl Fn(usize, usize) -> f32) -> EvidenceGrid {
        let values = (0..geometry.rows * geometry.cols)
            .map(|i| f(i / geometry.cols, i % geometry.cols))
            .collect();
        EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 10.0, values).unwrap()
    }

    #[test]
    fn a_shifted_copy_registers_at_its_shift() {
        let geometry = GridGeometry {
            rows: 24,
            cols: 20,
            cell_m: 0.15,
        };
        // An irregular room: walls (+2) around free space (−1), unknown beyond.
        let room = |r: i64, c: i64| -> f32 {
            let inside = (3..=17).contains(&r) && (2..=14).contains(&c) && !(r > 12 && c > 9);
            let wall = (2..=18).contains(&r) && (1..=15).contains(&c) && !inside;
            match (inside, wall) {
                (true, _) => -1.0,
                (_, true) if !(r > 13 && c > 10) => 2.0,
                _ => 0.0,
            }
        };
        let stored = grid(geometry, |r, c| room(r as i64, c as i64));
        // The short-term grid sees the room from 3 rows up and 2 columns right: short cell
        // (r, c) is stored cell (r + 3, c − 2).
        let short = grid(geometry, |r, c| room(r as i64 + 3, c as i64 - 2));
        let window = RegistrationWindow::new(6, 6);
        let correlator = LogOddsCorrelator::new(geometry, window).unwrap();
        let (s, l) = (
            correlator.spectrum(&short).unwrap(),
            correlator.spectrum(&stored).unwrap(),
        );
        let reg = correlator.register(&s, &l).unwrap();
        assert_eq!((reg.shift_rows, reg.shift_cols), (3, -2));
        assert_eq!(
            reg,
            register_naive(&short, &stored, &LogOddsProduct, window).unwrap()
        );
        // Every FFT score is within the tolerance of the direct sum.
        let tol = correlator.tolerance(&s, &l);
        for (dr, dc, score) in correlator.fft_scores(&s, &l).unwrap() {
            let direct = correlation_at(&short, &stored, dr, dc);
            assert!(
                (score - direct).abs() <= tol,
                "({dr}, {dc}): {score} vs {direct}"
            );
        }
        // Without the shift in the window the answer is another shift.
        let narrow = LogOddsCorrelator::new(geometry, RegistrationWindow::new(1, 1)).unwrap();
        let (s, l) = (
            narrow.spectrum(&short).unwrap(),
            narrow.spectrum(&stored).unwrap(),
        );
        assert_ne!(narrow.register(&s, &l).unwrap().shift_rows, 3);
    }

    #[test]
    fn spectra_of_another_geometry_or_padding_are_refused() {
        let g = GridGeometry {
            rows: 6,
            cols: 5,
            cell_m: 0.1,
        };
        let a = LogOddsCorrelator::new(g, RegistrationWindow::new(2, 2)).unwrap();
        let b = LogOddsCorrelator::new(g, RegistrationWindow::new(5, 4)).unwrap();
        let empty = grid(g, |_, _| 0.0);
        let (sa, sb) = (a.spectrum(&empty).unwrap(), b.spectrum(&empty).unwrap());
        assert!(matches!(
            a.register(&sa, &sb),
            Err(LearnerError::MetricMismatch(_))
        ));
        // All unknown: every shift scores 0 and the tie-break keeps (0, 0).
        let reg = a.register(&sa, &sa).unwrap();
        assert_eq!((reg.score, reg.shift_rows, reg.shift_cols), (0.0, 0, 0));
        let other = grid(GridGeometry { rows: 5, ..g }, |_, _| 1.0);
        assert!(a.spectrum(&other).is_err());
    }
}
