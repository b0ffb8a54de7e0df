//! Registration over a window of shifts centred on an expected shift rather than on no shift:
//! the narrowed search of expectation-guided recognition. Same score, overlap and tie-break as
//! every other registration ([`Registration::is_better_than`]); a loop over the window's
//! shifts, which is small, each scored by the bit-plane kernel of the full search.

use crate::error::LearnerError;
use crate::fast_ternary::TernaryGrid;
use crate::registration::{Registration, RegistrationWindow, overlap_cells};
use crate::shift_tree::{Need, SetBound};
use crate::ternary_search::search_bounds;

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
    let g = *short.geometry();
    // Bounds over every overlapping shift: each shift of the window is scored exactly by the
    // fast kernel, after the cheap row and column bounds have had their chance to rule it out.
    let everywhere = RegistrationWindow::new(g.rows.saturating_sub(1), g.cols.saturating_sub(1));
    let bounds = search_bounds(short, stored, everywhere)?;
    let mut best: Option<Registration> = None;
    let mut searched = 0;
    for dr in window.range(window.centre_rows, g.rows) {
        for dc in window.range(window.centre_cols, g.cols) {
            searched += 1;
            // A shift scoring less than the best so far cannot win; an equal one still can, by
            // the tie-break.
            let need = Need {
                score: best.map_or(f64::NEG_INFINITY, |b| b.score),
                strict: false,
            };
            let Some(score) = bounds.bound(dr, dc, 0, need) else {
                continue;
            };
            let candidate = Registration {
                score,
                shift_rows: dr,
                shift_cols: dc,
                overlap_cells: overlap_cells(&g, dr, dc),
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

    /// The window's best shift by a plain loop over its shifts and cells: the reference.
    fn plain_loop(a: &TernaryGrid, b: &TernaryGrid, window: WindowAround) -> Option<Registration> {
        let g = *a.geometry();
        let mut best: Option<Registration> = None;
        for dr in window.range(window.centre_rows, g.rows) {
            for dc in window.range(window.centre_cols, g.cols) {
                let mut score = 0i64;
                for r in 0..g.rows as i32 {
                    for c in 0..g.cols as i32 {
                        let (rs, cs) = (r + dr, c + dc);
                        if (0..g.rows as i32).contains(&rs) && (0..g.cols as i32).contains(&cs) {
                            let x = a.class_at(r as usize, c as usize);
                            let y = b.class_at(rs as usize, cs as usize);
                            score += i64::from(x * y);
                        }
                    }
                }
                let candidate = Registration {
                    score: score as f64,
                    shift_rows: dr,
                    shift_cols: dc,
                    overlap_cells: overlap_cells(&g, dr, dc),
                };
                if best.is_none_or(|b| candidate.is_better_than(&b)) {
                    best = Some(candidate);
                }
            }
        }
        best
    }

    proptest! {
        /// Anywhere, it is the plain loop's best shift, tie-break included.
        #[test]
        fn it_is_the_plain_loop_over_its_window(
            a in prop::collection::vec(-1i8..=1, 144),
            b in prop::collection::vec(-1i8..=1, 144),
            cr in -14i32..14, cc in -14i32..14, half in 0usize..4,
        ) {
            let (a, b) = (grid(&a), grid(&b));
            let w = WindowAround { centre_rows: cr, centre_cols: cc, half };
            let (around, _) = register_ternary_around(&a, &b, w).unwrap();
            prop_assert_eq!(around, plain_loop(&a, &b, w));
        }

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
