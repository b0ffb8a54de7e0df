//! Gaussian smoothing of an evidence grid's log-odds: the blur applied, when asked for, after
//! fusion and before a grid is prepared for matching (docs/DECISIONS.md, "smoothing").
//!
//! The kernel is the sampled Gaussian `w(k) = exp(−k² / 2σ²)` for integer offsets
//! `|k| ≤ ⌈3σ⌉` (truncated at 3σ), normalised to sum 1, applied along rows and then along
//! columns (a separable 2-D kernel, the outer product of the 1-D one). Cells outside the grid
//! are unknown, log-odds 0, so near the border evidence fades towards the prior rather than being
//! renormalised. A normalised, non-negative kernel keeps every cell within the clamp. σ = 0 is
//! the identity, bit for bit.

use crate::error::{GridError, invalid};
use crate::evidence_grid::EvidenceGrid;

/// Largest smoothing σ, cells.
pub const MAX_SMOOTH_SIGMA_CELLS: f64 = 16.0;

/// The 1-D kernel of `sigma_cells` (> 0): weights for offsets `−r ..= r`, `r = ⌈3σ⌉`, summing
/// to 1.
pub fn gaussian_kernel(sigma_cells: f64) -> Vec<f32> {
    let radius = (3.0 * sigma_cells).ceil() as i64;
    let raw: Vec<f64> = (-radius..=radius)
        .map(|k| (-((k * k) as f64) / (2.0 * sigma_cells * sigma_cells)).exp())
        .collect();
    let total: f64 = raw.iter().sum();
    raw.into_iter().map(|w| (w / total) as f32).collect()
}

/// Checks a smoothing σ: finite and in `[0, MAX_SMOOTH_SIGMA_CELLS]`.
pub fn check_smooth_sigma(sigma_cells: f64) -> Result<(), GridError> {
    if !(sigma_cells.is_finite() && (0.0..=MAX_SMOOTH_SIGMA_CELLS).contains(&sigma_cells)) {
        return Err(invalid(
            "smooth_sigma_cells",
            sigma_cells,
            "0 ≤ smooth_sigma_cells ≤ 16 (0: no smoothing)",
        ));
    }
    Ok(())
}

/// `grid` with its log-odds smoothed by the Gaussian of `sigma_cells` (see the module docs);
/// `grid` itself when σ is 0.
pub fn smooth_log_odds(grid: EvidenceGrid, sigma_cells: f64) -> Result<EvidenceGrid, GridError> {
    check_smooth_sigma(sigma_cells)?;
    if sigma_cells == 0.0 {
        return Ok(grid);
    }
    let kernel = gaussian_kernel(sigma_cells);
    let (rows, cols) = (grid.rows(), grid.cols());
    let along_rows = convolve(grid.log_odds(), rows, cols, &kernel, 1, cols);
    let both = convolve(&along_rows, cols, rows, &kernel, cols, 1);
    EvidenceGrid::from_log_odds(*grid.geometry(), grid.centre(), grid.clamp_log_odds(), both)
}

/// One pass of the 1-D `kernel` over `values`: `lines` lines of `len` values, neighbours along a
/// line `step` apart and lines `line_step` apart; values beyond a line's ends count as 0.
fn convolve(
    values: &[f32],
    lines: usize,
    len: usize,
    kernel: &[f32],
    step: usize,
    line_step: usize,
) -> Vec<f32> {
    let radius = (kernel.len() / 2) as i64;
    let mut out = vec![0.0f32; values.len()];
    for line in 0..lines {
        let base = line * line_step;
        for i in 0..len as i64 {
            let mut sum = 0.0f32;
            for (j, &w) in kernel.iter().enumerate() {
                let at = i + j as i64 - radius;
                if (0..len as i64).contains(&at) {
                    sum += w * values[base + at as usize * step];
                }
            }
            out[base + i as usize * step] = sum;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point2;
    use crate::grid_geometry::GridGeometry;

    fn spike(rows: usize, cols: usize, at: (usize, usize), value: f32) -> EvidenceGrid {
        let geometry = GridGeometry {
            rows,
            cols,
            cell_m: 0.1,
        };
        let mut log_odds = vec![0.0; rows * cols];
        log_odds[at.0 * cols + at.1] = value;
        EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, log_odds).unwrap()
    }

    #[test]
    fn the_kernel_is_normalised_symmetric_and_truncated_at_three_sigma() {
        for sigma in [0.3, 0.5, 1.0, 1.5, 2.7] {
            let k = gaussian_kernel(sigma);
            assert_eq!(k.len(), 2 * (3.0f64 * sigma).ceil() as usize + 1);
            assert!((k.iter().sum::<f32>() - 1.0).abs() < 1e-6);
            for i in 0..k.len() {
                assert_eq!(k[i], k[k.len() - 1 - i]);
            }
            let centre = k.len() / 2;
            assert!(k.iter().all(|&w| w <= k[centre]));
            let ratio = k[centre + 1] / k[centre];
            assert!((ratio as f64 - (-1.0 / (2.0 * sigma * sigma)).exp()).abs() < 1e-5);
        }
    }

    #[test]
    fn a_single_spike_becomes_the_kernel() {
        let (rows, cols, at, value) = (21, 17, (10, 8), 3.0);
        for sigma in [0.5, 1.0, 1.5] {
            let smoothed = smooth_log_odds(spike(rows, cols, at, value), sigma).unwrap();
            let k = gaussian_kernel(sigma);
            let r = (k.len() / 2) as i64;
            for row in 0..rows {
                for col in 0..cols {
                    let (dr, dc) = (row as i64 - at.0 as i64, col as i64 - at.1 as i64);
                    let expected = if dr.abs() <= r && dc.abs() <= r {
                        value * k[(dr + r) as usize] * k[(dc + r) as usize]
                    } else {
                        0.0
                    };
                    let got = smoothed.log_odds_at(row, col);
                    assert!((got - expected).abs() < 1e-6, "σ {sigma} ({row}, {col})");
                }
            }
        }
    }

    #[test]
    fn zero_sigma_is_the_identity_bit_for_bit() {
        let geometry = GridGeometry {
            rows: 9,
            cols: 7,
            cell_m: 0.1,
        };
        let values: Vec<f32> = (0..63)
            .map(|i| ((i * 37 % 17) as f32 - 8.0) * 0.41)
            .collect();
        let grid =
            EvidenceGrid::from_log_odds(geometry, Point2::new(1.0, 2.0), 4.0, values).unwrap();
        assert_eq!(smooth_log_odds(grid.clone(), 0.0).unwrap(), grid);
    }

    #[test]
    fn evidence_near_the_border_fades_to_the_prior_and_stays_in_the_clamp() {
        let smoothed = smooth_log_odds(spike(5, 5, (0, 0), 4.0), 1.0).unwrap();
        let k = gaussian_kernel(1.0);
        let centre = k.len() / 2;
        assert!((smoothed.log_odds_at(0, 0) - 4.0 * k[centre] * k[centre]).abs() < 1e-6);
        let full = smooth_log_odds(spike(5, 5, (2, 2), 4.0), 0.5).unwrap();
        assert!(full.log_odds().iter().all(|l| l.abs() <= 4.0));
    }

    #[test]
    fn bad_sigmas_are_refused_with_the_range() {
        for bad in [-0.1, f64::NAN, f64::INFINITY, 16.5] {
            let e = smooth_log_odds(spike(3, 3, (1, 1), 1.0), bad).unwrap_err();
            assert!(e.to_string().contains("smooth_sigma_cells"), "{e}");
            assert!(e.to_string().contains("0 ≤ smooth_sigma_cells ≤ 16"), "{e}");
        }
    }
}
