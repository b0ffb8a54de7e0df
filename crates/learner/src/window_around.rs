//! Registration over a window of shifts centred on an expected shift rather than on no shift:
//! the narrowed search of expectation-guided recognition. Same score, overlap and tie-break as
//! every other registration ([`Registration::is_better_than`]); a plain loop over the window's
//! shifts, which is small.

use crate::error::LearnerError;
use crate::fast_ternary::TernaryGrid;
use crate::registration::{Registration, check_same_geometry, overlap};

/// The shifts `(d_row, d_col)` with `|d_row − centre_rows| ≤ half` and
/// `|d_col − centre_cols| ≤ half`, clipped to shifts that leave the grids overlapping.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WindowAround {
    /// Row shift at the centre of the window.
    pub centre_rows: i32,
    /// Column shift at the centre of the window.
    pub centre_cols: i32,
    /// Half-width of the window, cells.
    pub half: usize,
}

impl WindowAround {
    /// The shifts along one axis of length `len` around `centre`.
    fn range(&self, centre: i32, len: usize) -> std::ops::RangeInclusive<i32> {
        let max = len.saturating_sub(1) as i64;
        let half = self.half.min(2 * len) as i64;
        let lo = (i64::from(centre) - half).max(-max);
        let hi = (i64::from(centre) + half).min(max);
        lo as i32..=hi as i32
    }
}

/// The best registration of `short` against `stored` over the shifts of `window` and the number
/// of shifts searched; `None` when no shift of the window leaves the grids overlapping.
///
/// Errors when the grids differ in geometry or threshold.
pub fn register_ternary_around(
    short: &TernaryGrid,
    stored: &TernaryGrid,
    window: WindowAround,
) -> Result<(Option<Registration>, usize), LearnerError> {
    check_same_geometry(short.geometry(), stored.geometry())?;
    if short.tau().to_bits() != stored.tau().to_bits() {
        return Err(LearnerError::MetricMismatch(format!(
            "ternary grids of tau {} and {}",
            short.tau(),
            stored.tau()
        )));
    }
    let g = *short.geometry();
    let classes = |t: &TernaryGrid| -> Vec<i8> {
        (0..g.rows)
            .flat_map(|r| (0..g.cols).map(move |c| (r, c)))
            .map(|(r, c)| t.class_at(r, c))
            .collect()
    };
    let (a, b) = (classes(short), classes(stored));
    let mut best: Option<Registration> = None;
    let mut searched = 0;
    for dr in window.range(window.centre_rows, g.rows) {
        for dc in window.range(window.centre_cols, g.cols) {
            searched += 1;
            let (r0, r1) = overlap(dr, g.rows);
            let (c0, c1) = overlap(dc, g.cols);
            let mut score = 0i64;
            for r in r0..r1 {
                let rs = (r as i64 + i64::from(dr)) as usize;
                let row_a = &a[r * g.cols..(r + 1) * g.cols];
                let row_b = &b[rs * g.cols..(rs + 1) * g.cols];
                let cs0 = (c0 as i64 + i64::from(dc)) as usize;
                score += row_a[c0..c1]
                    .iter()
                    .zip(&row_b[cs0..])
                    .map(|(&x, &y)| i64::from(x * y))
                    .sum::<i64>();
            }
            let candidate = Registration {
                score: score as f64,
                shift_rows: dr,
                shift_cols: dc,
                overlap_cells: (r1 - r0) * (c1 - c0),
            };
            if best.is_none_or(|b| candidate.is_better_than(&b)) {
                best = Some(candidate);
            }
        }
    }
    Ok((best, searched))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{RegistrationWindow, register_ternary};
    use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
    use proptest::prelude::*;

    fn grid(values: &[i8]) -> TernaryGrid {
        let g = GridGeometry {
            rows: 12,
            cols: 12,
            cell_m: 0.5,
        };
        let v = values.iter().map(|&x| f32::from(x) * 3.0).collect();
        let e = EvidenceGrid::from_log_odds(g, Point2::new(0.0, 0.0), 4.0, v).unwrap();
        TernaryGrid::new(&e, 2.0 / 3.0).unwrap()
    }

    proptest! {
        /// Centred on no shift with the full half-width, it is the ordinary registration.
        #[test]
        fn centred_on_zero_it_is_the_ordinary_registration(
            a in prop::collection::vec(-1i8..=1, 144),
            b in prop::collection::vec(-1i8..=1, 144),
            half in 0usize..12,
        ) {
            let (a, b) = (grid(&a), grid(&b));
            let full = register_ternary(&a, &b, RegistrationWindow::new(half, half)).unwrap();
            let w = WindowAround { centre_rows: 0, centre_cols: 0, half };
            let (around, searched) = register_ternary_around(&a, &b, w).unwrap();
            prop_assert_eq!(around, Some(full));
            prop_assert_eq!(searched, (2 * half.min(11) + 1).pow(2));
        }

        /// Off centre, it is the best of the shifts of its window.
        #[test]
        fn off_centre_it_is_the_best_shift_of_its_window(
            a in prop::collection::vec(-1i8..=1, 144),
            b in prop::collection::vec(-1i8..=1, 144),
            cr in -14i32..14, cc in -14i32..14, half in 0usize..3,
        ) {
            let (a, b) = (grid(&a), grid(&b));
            let w = WindowAround { centre_rows: cr, centre_cols: cc, half };
            let (around, _) = register_ternary_around(&a, &b, w).unwrap();
            let full = register_ternary(&a, &b, RegistrationWindow::new(11, 11)).unwrap();
            match around {
                None => prop_assert!(cr.abs() - half as i32 > 11 || cc.abs() - half as i32 > 11),
                Some(r) => {
                    prop_assert!((r.shift_rows - cr).abs() <= half as i32);
                    prop_assert!((r.shift_cols - cc).abs() <= half as i32);
                    prop_assert!(r.score <= full.score);
                    if (full.shift_rows - cr).abs() <= half as i32
                        && (full.shift_cols - cc).abs() <= half as i32 {
                        prop_assert_eq!(r, full);
                    }
                }
            }
        }
    }
}
