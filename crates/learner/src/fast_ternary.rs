//! A grid prepared for fast ternary registration: bit planes and their dilations and erosions.
//!
//! The base planes hold, 64 cells per `u64` word, `P` (the cell is confident occupied) and `N`
//! (confident empty). At a shift the score is `popcount(K) − 2·popcount(K & (P_A ^ P_B))` with
//! `K = (P_A | N_A) & (P_B | N_B)`, which is exactly `Σ s·l` over the overlap.
//!
//! For the branch and bound over shifts (in `ternary_search.rs`) each plane also has, for
//! `k = 2, 4, 8, 16`, its dilation `D_k` (some cell of the k × k window starting at the cell is
//! set) and erosion `E_k` (every cell of that window is set and inside the grid).
//!
//! Planes are stored word-major (each word column of the grid is contiguous over rows, so the
//! kernels stream over rows and vectorise), with `PAD` rows above and below and `words` word
//! columns left and `words + 1` right of the grid, so that a read at any shift of the window
//! stays in bounds; the dilations fill the padding above and left of the grid with the windows
//! that start outside the grid but reach into it.

use crate::error::LearnerError;
use crate::ternary::{classify_with_threshold, log_odds_threshold, validate_tau};
use placelearn_grid::{EvidenceGrid, GridGeometry};

/// Number of dilation levels: windows of 2, 4, 8 and 16 cells.
pub(crate) const LEVELS: usize = 4;

/// Padding rows above and below each plane: the largest window side.
pub(crate) const PAD: usize = 1 << LEVELS;

/// A grid prepared for fast ternary registration, built once per grid and threshold.
///
/// Holds bit planes of the confident-occupied and confident-empty cells (64 cells per `u64`),
/// their dilations and erosions by square windows of side 2, 4, 8 and 16, and per-row and
/// per-column class counts; [`register_ternary`](crate::register_ternary) uses them to bound
/// whole sets of shifts with a few popcounts. Memory: 18 planes of `(rows + 32) × (3⌈cols/64⌉ + 1)`
/// words, 55 KB for a 64 × 64 grid.
#[derive(Debug, Clone, PartialEq)]
pub struct TernaryGrid {
    pub(crate) geometry: GridGeometry,
    pub(crate) tau: f32,
    /// Words per row: `ceil(cols / 64)`.
    pub(crate) words: usize,
    /// Rows per padded column of words: `rows + 2·PAD`.
    pub(crate) prows: usize,
    /// Base planes `[P, N]`, word-major: word `u` of padded row `y` at `u·prows + y`.
    pub(crate) base: [Vec<u64>; 2],
    /// Per level `l` (window side `2^(l+1)`): `[D(P), D(N), E(P), E(N)]`, laid out as `base`.
    pub(crate) levels: Vec<[Vec<u64>; 4]>,
    /// Per row and per column: confident-occupied and confident-empty counts.
    pub(crate) row_occ: Vec<i32>,
    pub(crate) row_emp: Vec<i32>,
    pub(crate) col_occ: Vec<i32>,
    pub(crate) col_emp: Vec<i32>,
    /// Rows `[start, end)` holding every confident cell (`(0, 0)` if none).
    pub(crate) known_rows: (usize, usize),
    /// Data words `[start, end)` holding every confident cell.
    pub(crate) known_words: (usize, usize),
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
        // Word columns: `words` of padding left of the grid, `words + 1` right of it.
        let stride = 3 * words + 1;
        let prows = rows + 2 * PAD;
        let mut base = [vec![0u64; prows * stride], vec![0u64; prows * stride]];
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
                let at = (words + w) * prows + r + PAD;
                if class > 0 {
                    base[0][at] |= bit;
                    row_occ[r] += 1;
                    col_occ[c] += 1;
                } else {
                    base[1][at] |= bit;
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
        let mut levels: Vec<[Vec<u64>; 4]> = Vec::with_capacity(LEVELS);
        let first = [&base[0], &base[1], &base[0], &base[1]];
        levels.push(double_window(first, prows, 1));
        for level in 1..LEVELS {
            let [dp, dn, ep, en] = &levels[level - 1];
            let next = double_window([dp, dn, ep, en], prows, 1 << level);
            levels.push(next);
        }
        Self {
            geometry,
            tau,
            words,
            prows,
            base,
            levels,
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
        let at = (self.words + col / 64) * self.prows + row + PAD;
        let (p, n) = (self.base[0][at], self.base[1][at]);
        let bit = 1u64 << (col % 64);
        if p & bit != 0 {
            1
        } else if n & bit != 0 {
            -1
        } else {
            0
        }
    }

    /// Number of confident (known) cells.
    pub fn known_cells(&self) -> usize {
        self.row_occ
            .iter()
            .chain(&self.row_emp)
            .map(|&n| n as usize)
            .sum()
    }

    /// Bytes held on the heap by this prepared grid (its planes and counts).
    pub fn heap_bytes(&self) -> usize {
        let planes: usize = self.base.iter().map(Vec::len).sum::<usize>()
            + self
                .levels
                .iter()
                .flat_map(|l| l.iter().map(Vec::len))
                .sum::<usize>();
        let counts =
            self.row_occ.len() + self.row_emp.len() + self.col_occ.len() + self.col_emp.len();
        planes * std::mem::size_of::<u64>() + counts * std::mem::size_of::<i32>()
    }

    /// Number of confident-occupied cells.
    pub fn occupied_cells(&self) -> usize {
        self.row_occ.iter().map(|&n| n as usize).sum()
    }
}

/// Dilations and erosions of window side `2k` from those of side `k`: the window starting at
/// (y, x) is the union (intersection) of the four windows starting at (y, x), (y, x + k),
/// (y + k, x) and (y + k, x + k).
fn double_window(prev: [&Vec<u64>; 4], prows: usize, k: usize) -> [Vec<u64>; 4] {
    let s = k as u32;
    let len = prev[0].len();
    let stride = len / prows;
    let mut out: [Vec<u64>; 4] = std::array::from_fn(|_| vec![0u64; len]);
    for (i, plane) in out.iter_mut().enumerate() {
        let src = prev[i];
        let word = |u: usize, y: usize| {
            if u < stride && y < prows {
                src[u * prows + y]
            } else {
                0
            }
        };
        // Windows starting above the grid or inside it; those starting below it stay empty.
        for u in 0..stride {
            for y in 0..prows - PAD {
                let (a, a_next) = (word(u, y), word(u + 1, y));
                let (b, b_next) = (word(u, y + k), word(u + 1, y + k));
                let (left, low) = (funnel(a, a_next, s), funnel(b, b_next, s));
                plane[u * prows + y] = if i < 2 {
                    a | b | left | low
                } else {
                    a & b & left & low
                };
            }
        }
    }
    out
}

/// Bits `s..s+64` of the 128-bit value `hi:lo`, for `s` in `0..64`.
#[inline(always)]
pub(crate) fn funnel(lo: u64, hi: u64, s: u32) -> u64 {
    (lo >> s) | ((hi << (63 - s)) << 1)
}

#[cfg(test)]
mod tests {
    use super::*;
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

    /// Reads bit (y, x) of a level plane, for y ≥ −PAD and x ≥ −64·words.
    fn level_bit(t: &TernaryGrid, level: usize, plane: usize, y: i64, x: i64) -> bool {
        let row = (y + PAD as i64) as usize;
        let col = x + 64 * t.words as i64;
        let word = t.levels[level][plane][(col / 64) as usize * t.prows + row];
        word >> (col % 64) & 1 == 1
    }

    #[test]
    fn dilations_and_erosions_match_their_definition() {
        let (rows, cols) = (20usize, 70usize);
        let g = grid(rows, cols, |r, c| {
            if (r * 7 + c * 3) % 11 < 2 {
                3.0
            } else if r > 3 && c < 40 {
                -3.0
            } else {
                0.0
            }
        });
        let t = TernaryGrid::new(&g, 0.5).unwrap();
        let class = |y: i64, x: i64| {
            if y < 0 || x < 0 || y >= rows as i64 || x >= cols as i64 {
                0
            } else {
                t.class_at(y as usize, x as usize)
            }
        };
        for level in 0..LEVELS {
            let k = 2i64 << level;
            for y in -k..rows as i64 {
                for x in -k..cols as i64 + 2 {
                    let cells: Vec<i8> = (0..k)
                        .flat_map(|i| (0..k).map(move |j| (i, j)))
                        .map(|(i, j)| class(y + i, x + j))
                        .collect();
                    let any = |v| cells.contains(&v);
                    let all = |v| cells.iter().all(|&c| c == v);
                    assert_eq!(
                        level_bit(&t, level, 0, y, x),
                        any(1),
                        "D(P) {level} {y} {x}"
                    );
                    assert_eq!(
                        level_bit(&t, level, 1, y, x),
                        any(-1),
                        "D(N) {level} {y} {x}"
                    );
                    assert_eq!(
                        level_bit(&t, level, 2, y, x),
                        all(1),
                        "E(P) {level} {y} {x}"
                    );
                    assert_eq!(
                        level_bit(&t, level, 3, y, x),
                        all(-1),
                        "E(N) {level} {y} {x}"
                    );
                }
            }
        }
    }
}
