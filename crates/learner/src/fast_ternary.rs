//! The fast exact registration for the ternary match: bit planes, popcount and branch and bound.
//!
//! A grid is prepared once into two bit planes per row (`known`: the cell is confident either
//! way; `sign`: the cell is confident occupied), 64 cells per `u64` word. At a shift the score is
//! `popcount(K) − 2·popcount(K & (signA ^ signB))` with `K = knownA & knownB`, summed over rows,
//! which is exactly `Σ s·l` over the overlap.
//!
//! Pruning never changes the result. The score is at most the number of agreeing cells, and the
//! agreeing cells of a row pair are at most `min(occA, occB) + min(emptyA, emptyB)` of the two
//! rows' class counts. Summed over the row pairs of a row shift this gives a bound `U_row(d_row)`
//! for every shift with that row shift, and the same over columns gives `U_col(d_col)`. Shifts are
//! visited in decreasing order of these bounds, so a near-best score is found first; a shift whose
//! bound cannot beat the best so far (under the tie-break rule) is skipped, and one being counted
//! is abandoned as soon as its partial score plus the bound of its remaining rows cannot.

use crate::error::LearnerError;
use crate::registration::{
    Registration, RegistrationWindow, check_same_geometry, overlap, overlap_cells, tie_key,
};
use crate::ternary::{classify_with_threshold, log_odds_threshold, validate_tau};
use placelearn_grid::{EvidenceGrid, GridGeometry};

/// A grid prepared for fast ternary registration: bit planes and per-row / per-column class
/// counts, built once per grid and threshold.
#[derive(Debug, Clone, PartialEq)]
pub struct TernaryGrid {
    geometry: GridGeometry,
    tau: f32,
    /// Words per row: `ceil(cols / 64)`.
    words: usize,
    /// Row stride of the padded planes: `3·words + 1`, with `words` zero words on the left.
    stride: usize,
    known: Vec<u64>,
    sign: Vec<u64>,
    row_occ: Vec<i32>,
    row_emp: Vec<i32>,
    col_occ: Vec<i32>,
    col_emp: Vec<i32>,
    /// Rows `[start, end)` holding every known cell (empty range if none).
    known_rows: (usize, usize),
    /// Words `[start, end)` holding every known cell.
    known_words: (usize, usize),
}

impl TernaryGrid {
    /// Prepares `grid` for the ternary match with confidence threshold `tau` ∈ (0, 1).
    pub fn new(grid: &EvidenceGrid, tau: f32) -> Result<Self, LearnerError> {
        validate_tau(tau)?;
        Ok(Self::build(grid, tau))
    }

    /// Prepares without checking `tau` (an invalid `tau` classifies every cell as unsure).
    pub(crate) fn build(grid: &EvidenceGrid, tau: f32) -> Self {
        let geometry = *grid.geometry();
        let (rows, cols) = (geometry.rows, geometry.cols);
        let threshold = log_odds_threshold(tau);
        let words = cols.div_ceil(64);
        let stride = 3 * words + 1;
        let mut known = vec![0u64; rows * stride];
        let mut sign = vec![0u64; rows * stride];
        let (mut row_occ, mut row_emp) = (vec![0i32; rows], vec![0i32; rows]);
        let (mut col_occ, mut col_emp) = (vec![0i32; cols], vec![0i32; cols]);
        let mut known_rows = (usize::MAX, 0);
        let mut known_words = (usize::MAX, 0);
        for (r, row) in grid.log_odds().chunks_exact(cols).enumerate() {
            for (c, &l) in row.iter().enumerate() {
                let class = classify_with_threshold(l, threshold);
                if class == 0 {
                    continue;
                }
                let (w, bit) = (c / 64, 1u64 << (c % 64));
                known[r * stride + words + w] |= bit;
                if class > 0 {
                    sign[r * stride + words + w] |= bit;
                    row_occ[r] += 1;
                    col_occ[c] += 1;
                } else {
                    row_emp[r] += 1;
                    col_emp[c] += 1;
                }
                known_rows = (known_rows.0.min(r), r + 1);
                known_words = (known_words.0.min(w), known_words.1.max(w + 1));
            }
        }
        if known_rows.0 == usize::MAX {
            known_rows = (0, 0);
            known_words = (0, 0);
        }
        Self {
            geometry,
            tau,
            words,
            stride,
            known,
            sign,
            row_occ,
            row_emp,
            col_occ,
            col_emp,
            known_rows,
            known_words,
        }
    }

    /// The grid's geometry.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// The confidence threshold the grid was prepared with.
    pub fn tau(&self) -> f32 {
        self.tau
    }

    /// The ternary class (−1, 0, +1) of cell (row, col).
    pub fn class_at(&self, row: usize, col: usize) -> i8 {
        let i = row * self.stride + self.words + col / 64;
        let bit = 1u64 << (col % 64);
        match (self.known[i] & bit != 0, self.sign[i] & bit != 0) {
            (false, _) => 0,
            (true, true) => 1,
            (true, false) => -1,
        }
    }

    /// Number of confident (known) cells.
    pub fn known_cells(&self) -> usize {
        self.row_occ.iter().chain(&self.row_emp).map(|&n| n as usize).sum()
    }

    /// Number of confident-occupied cells.
    pub fn occupied_cells(&self) -> usize {
        self.row_occ.iter().map(|&n| n as usize).sum()
    }
}

/// Upper bound on the agreeing cells of two lines with these class counts.
#[inline]
fn pair_bound(occ_a: i32, emp_a: i32, occ_b: i32, emp_b: i32) -> i64 {
    i64::from(occ_a.min(occ_b) + emp_a.min(emp_b))
}

/// `U(d)` for every shift `d` in `shifts`, over lines of counts `(occ, emp)`, sorted by
/// decreasing bound (ties by increasing |d|, then d, for determinism).
fn line_bounds(
    shifts: std::ops::RangeInclusive<i32>,
    len: usize,
    a: (&[i32], &[i32]),
    b: (&[i32], &[i32]),
) -> Vec<(i64, i32)> {
    let mut out: Vec<(i64, i32)> = shifts
        .map(|d| {
            let (lo, hi) = overlap(d, len);
            let bound = (lo..hi)
                .map(|i| {
                    let j = (i as i64 + i64::from(d)) as usize;
                    pair_bound(a.0[i], a.1[i], b.0[j], b.1[j])
                })
                .sum();
            (bound, d)
        })
        .collect();
    out.sort_by_key(|&(bound, d)| (std::cmp::Reverse(bound), d.unsigned_abs(), d));
    out
}

/// Registers two prepared grids with the ternary match: exactly the result of
/// [`register_naive`](crate::register_naive) with [`TernaryMatch`](crate::TernaryMatch) of the
/// same `tau`, found much faster.
///
/// Errors when the grids differ in geometry or were prepared with different thresholds.
pub fn register_ternary(
    short: &TernaryGrid,
    stored: &TernaryGrid,
    window: RegistrationWindow,
) -> Result<Registration, LearnerError> {
    check_same_geometry(&short.geometry, &stored.geometry)?;
    if short.tau.to_bits() != stored.tau.to_bits() {
        return Err(LearnerError::MetricMismatch(format!(
            "ternary grids prepared with tau {} and {}",
            short.tau, stored.tau
        )));
    }
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("popcnt") {
            // SAFETY: the CPU supports `popcnt`, checked just above.
            return Ok(unsafe { search_popcnt(short, stored, window) });
        }
    }
    Ok(search(short, stored, window))
}

/// [`search`] compiled with the `popcnt` instruction.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "popcnt")]
fn search_popcnt(a: &TernaryGrid, b: &TernaryGrid, window: RegistrationWindow) -> Registration {
    search(a, b, window)
}

/// The branch-and-bound search over every shift of the window (see the module docs).
#[inline(always)]
fn search(a: &TernaryGrid, b: &TernaryGrid, window: RegistrationWindow) -> Registration {
    let g = a.geometry;
    let row_bounds = line_bounds(
        window.row_shifts(&g),
        g.rows,
        (&a.row_occ, &a.row_emp),
        (&b.row_occ, &b.row_emp),
    );
    let col_bounds = line_bounds(
        window.col_shifts(&g),
        g.cols,
        (&a.col_occ, &a.col_emp),
        (&b.col_occ, &b.col_emp),
    );
    let mut best_score = i64::MIN;
    let mut best_shift = (0i32, 0i32);
    let mut best_key = (i64::MAX, i32::MAX, i32::MAX);
    let mut suffix = vec![0i64; g.rows + 1];
    for &(row_bound, d_row) in &row_bounds {
        if row_bound < best_score {
            break; // sorted: no later row shift can reach the best
        }
        let mut suffix_ready = false;
        for &(col_bound, d_col) in &col_bounds {
            if col_bound < best_score {
                break;
            }
            let key = tie_key(d_row, d_col);
            // The score this shift must reach to win under the tie-break rule.
            let need = if key < best_key {
                best_score
            } else {
                best_score + 1
            };
            if row_bound.min(col_bound) < need {
                continue;
            }
            if !suffix_ready {
                fill_suffix(a, b, d_row, &mut suffix);
                suffix_ready = true;
            }
            if let Some(score) = shift_score(a, b, d_row, d_col, need, &suffix)
                && score >= need
            {
                best_score = score;
                best_shift = (d_row, d_col);
                best_key = key;
            }
        }
    }
    Registration {
        score: best_score as f64,
        shift_rows: best_shift.0,
        shift_cols: best_shift.1,
        overlap_cells: overlap_cells(&g, best_shift.0, best_shift.1),
    }
}

/// `suffix[r]` = bound on the agreeing cells of short rows `r..` at row shift `d_row`.
fn fill_suffix(a: &TernaryGrid, b: &TernaryGrid, d_row: i32, suffix: &mut [i64]) {
    let (lo, hi) = overlap(d_row, a.geometry.rows);
    suffix.fill(0);
    for r in (lo..hi).rev() {
        let rb = (r as i64 + i64::from(d_row)) as usize;
        suffix[r] = suffix[r + 1] + pair_bound(a.row_occ[r], a.row_emp[r], b.row_occ[rb], b.row_emp[rb]);
    }
}

/// The exact score at shift `(d_row, d_col)`, or `None` once it provably cannot reach `need`.
#[inline(always)]
fn shift_score(
    a: &TernaryGrid,
    b: &TernaryGrid,
    d_row: i32,
    d_col: i32,
    need: i64,
    suffix: &[i64],
) -> Option<i64> {
    let (lo, hi) = overlap(d_row, a.geometry.rows);
    let dr = i64::from(d_row);
    let row_lo = lo
        .max(a.known_rows.0)
        .max((b.known_rows.0 as i64 - dr).max(0) as usize);
    let row_hi = hi
        .min(a.known_rows.1)
        .min((b.known_rows.1 as i64 - dr).max(0) as usize);
    let (w_lo, w_hi) = a.known_words;
    let q = d_col.div_euclid(64) as isize;
    let s = d_col.rem_euclid(64) as u32;
    let words = a.words as isize;
    let mut acc = 0i64;
    for r in row_lo..row_hi {
        let pa = r * a.stride + a.words;
        // Index in b's padded row of the word holding stored column `64·w + d_col`, w = 0.
        let pb = (((r as i64 + dr) as usize) * b.stride) as isize + words + q;
        let mut row_acc = 0u32;
        let mut row_neg = 0u32;
        for w in w_lo..w_hi {
            let i = (pb + w as isize) as usize;
            let kb = funnel(b.known[i], b.known[i + 1], s);
            let sb = funnel(b.sign[i], b.sign[i + 1], s);
            let k = a.known[pa + w] & kb;
            row_acc += k.count_ones();
            row_neg += (k & (a.sign[pa + w] ^ sb)).count_ones();
        }
        acc += i64::from(row_acc) - 2 * i64::from(row_neg);
        if acc + suffix[r + 1] < need {
            return None;
        }
    }
    Some(acc)
}

/// Bits `s..s+64` of the 128-bit value `hi:lo`, for `s` in `0..64`.
#[inline(always)]
fn funnel(lo: u64, hi: u64, s: u32) -> u64 {
    (lo >> s) | ((hi << (63 - s)) << 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registration::register_naive;
    use crate::ternary::TernaryMatch;
    use placelearn_grid::Point2;

    fn grid(rows: usize, cols: usize, f: impl Fn(usize, usize) -> f32) -> EvidenceGrid {
        let geometry = GridGeometry {
            rows,
            cols,
            cell_m: 0.1,
        };
        let values = (0..rows * cols).map(|i| f(i / cols, i % cols)).collect();
        EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, values).unwrap()
    }

    #[test]
    fn bit_planes_hold_the_classes() {
        let g = grid(3, 130, |r, c| match (r + c) % 3 {
            0 => 3.0,
            1 => -3.0,
            _ => 0.5,
        });
        let t = TernaryGrid::new(&g, 2.0 / 3.0).unwrap();
        for r in 0..3 {
            for c in 0..130 {
                assert_eq!(t.class_at(r, c), [1, -1, 0][(r + c) % 3]);
            }
        }
        assert_eq!(t.known_cells(), 260);
        assert!(TernaryGrid::new(&g, 1.0).is_err());
    }

    #[test]
    fn funnel_extracts_bits() {
        assert_eq!(funnel(0xF0, 0x1, 4), 0xF | (1 << 60));
        assert_eq!(funnel(u64::MAX, 0, 0), u64::MAX);
        assert_eq!(funnel(0, 1, 63), 2);
    }

    #[test]
    fn agrees_with_naive_on_a_wide_grid() {
        let a = grid(7, 150, |r, c| [3.0, -3.0, 0.0, 1.0, -2.5][(r * 7 + c * 3) % 5]);
        let b = grid(7, 150, |r, c| [3.0, 0.0, -3.0, 0.0][(r * 5 + c * 11) % 4]);
        let w = RegistrationWindow::new(10, 140);
        let fast =
            register_ternary(&TernaryGrid::new(&a, 0.5).unwrap(), &TernaryGrid::new(&b, 0.5).unwrap(), w)
                .unwrap();
        let naive = register_naive(&a, &b, &TernaryMatch { tau: 0.5 }, w).unwrap();
        assert_eq!(fast, naive);
    }

    #[test]
    fn empty_grids_register_at_zero_shift() {
        let a = grid(5, 5, |_, _| 0.0);
        let t = TernaryGrid::new(&a, 0.5).unwrap();
        let r = register_ternary(&t, &t, RegistrationWindow::new(4, 4)).unwrap();
        assert_eq!((r.score, r.shift_rows, r.shift_cols, r.overlap_cells), (0.0, 0, 0, 25));
    }

    #[test]
    fn different_thresholds_are_refused() {
        let a = grid(4, 4, |_, _| 3.0);
        let r = register_ternary(
            &TernaryGrid::new(&a, 0.5).unwrap(),
            &TernaryGrid::new(&a, 0.6).unwrap(),
            RegistrationWindow::new(1, 1),
        );
        assert!(matches!(r, Err(LearnerError::MetricMismatch(_))));
    }
}
