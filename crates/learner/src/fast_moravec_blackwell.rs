//! The fast exact registration for the Moravec/Blackwell match.
//!
//! A grid is prepared once into per-cell certainties `c = 2p − 1`, the list of its cells off the
//! prior row by row, and, for windows of side `k = 2, 4, 8, 16`, the largest and smallest
//! certainty of the k × k window starting at each cell (cells outside the grid count as 0).
//!
//! An exact score visits only cells off the prior in both grids, in the naive loop's row-major
//! order, so the sum is bit for bit the naive one (a skipped term is exactly 0). The branch and
//! bound over shifts (`shift_tree.rs`) gets its bounds from two facts. The term
//! `f(x) = log2(1 + x)`, `x = a·b`, is increasing in `b` for `a > 0` (decreasing for `a < 0`), so
//! over a set of shifts a cell does at best `f(a · windowmax)` (or `f(a · windowmin)`); and `f` is
//! concave, so any tangent line lies above it, and a table of tangents gives a cheap upper bound
//! of `f` without a logarithm. Each bound carries a margin larger than any floating-point
//! rounding of the sums, so pruning never changes the result.

use crate::error::LearnerError;
use crate::fast_ternary::TernaryGrid;
use crate::moravec_blackwell::{mb_certainty, mb_term};
use crate::registration::{
    Registration, RegistrationWindow, check_same_geometry, overlap, overlap_cells,
};
use crate::shift_tree::{
    LineMax, Need, SetBound, TOP_LEVEL, best_shift_hinted, best_shift_pair_hinted,
};
use crate::ternary::DEFAULT_TAU;
use crate::ternary_search::register_ternary_pair;
use placelearn_grid::{EvidenceGrid, GridGeometry};
use std::sync::OnceLock;

/// Padding rows above and columns left of the window planes: the largest window side.
const PAD: usize = 1 << TOP_LEVEL;

/// Number of tangents in the table bounding `log2(1 + x)` on `[−1, 1]`.
const TANGENTS: usize = 256;

/// A grid prepared for Moravec/Blackwell registration: certainties, the cells off the prior, and
/// the largest and smallest certainty of every square window of side 2, 4, 8 and 16 (about 50
/// bytes per cell of the grid padded by 16 rows and columns: 300 KB for a 64 × 64 grid), and
/// the grid prepared for the ternary match, whose registration gives the search its first shift.
#[derive(Debug, Clone, PartialEq)]
pub struct MbGrid {
    geometry: GridGeometry,
    /// Row-major certainties, exactly 0 at the prior.
    cert: Vec<f64>,
    /// Cells off the prior, row by row: `(column, certainty)`.
    cells: Vec<(u32, f64)>,
    /// `first[r·(cols + 1) + c]`: index in `cells` of row r's first cell at column ≥ c.
    first: Vec<u32>,
    /// Per row and per column, `Σ log2(1 + |c|)`: no term of the cell can exceed its share.
    row_h: Vec<f64>,
    col_h: Vec<f64>,
    /// `h_suffix[r] = Σ row_h[r..]`.
    h_suffix: Vec<f64>,
    /// Per level (side `2^(l+1)`): window `[maximum, minimum]`, rounded outward to `f32`, at
    /// `(y + PAD)·(cols + PAD) + x + PAD` for windows starting at `y, x ≥ −PAD`.
    windows: Vec<Vec<[f32; 2]>>,
    /// The grid prepared for the ternary match (τ = 2/3): its registration, a hundred times
    /// cheaper, gives the search a good first shift to score.
    ternary: TernaryGrid,
}

fn round_up(v: f64) -> f32 {
    let f = v as f32;
    if f64::from(f) < v { f.next_up() } else { f }
}

fn round_down(v: f64) -> f32 {
    let f = v as f32;
    if f64::from(f) > v { f.next_down() } else { f }
}

impl MbGrid {
    /// Prepares `grid` for the Moravec/Blackwell match.
    pub fn new(grid: &EvidenceGrid) -> Self {
        let geometry = *grid.geometry();
        let (rows, cols) = (geometry.rows, geometry.cols);
        let cert: Vec<f64> = grid
            .log_odds()
            .iter()
            .map(|&l| if l == 0.0 { 0.0 } else { mb_certainty(l) })
            .collect();
        let mut cells = Vec::new();
        let mut first = Vec::with_capacity(rows * (cols + 1));
        let (mut row_h, mut col_h) = (vec![0.0; rows], vec![0.0; cols]);
        for r in 0..rows {
            for c in 0..cols {
                first.push(cells.len() as u32);
                let a = cert[r * cols + c];
                if a != 0.0 {
                    cells.push((c as u32, a));
                    let h = a.abs().ln_1p() * std::f64::consts::LOG2_E;
                    row_h[r] += h;
                    col_h[c] += h;
                }
            }
            first.push(cells.len() as u32);
        }
        let mut h_suffix = vec![0.0; rows + 1];
        for r in (0..rows).rev() {
            h_suffix[r] = h_suffix[r + 1] + row_h[r];
        }
        let (prows, pcols) = (rows + PAD, cols + PAD);
        let base = |y: usize, x: usize| {
            // Padded coordinates; outside the grid a cell counts as 0.
            if y < PAD || x < PAD || y >= prows || x >= pcols {
                0.0
            } else {
                cert[(y - PAD) * cols + x - PAD]
            }
        };
        let mut windows: Vec<Vec<[f32; 2]>> = Vec::with_capacity(TOP_LEVEL);
        for level in 0..TOP_LEVEL {
            let k = 1usize << level;
            let mut window = vec![[0f32; 2]; prows * pcols];
            for y in 0..prows {
                for x in 0..pcols {
                    let mut hi = f64::NEG_INFINITY;
                    let mut lo = f64::INFINITY;
                    for (dy, dx) in [(0, 0), (0, k), (k, 0), (k, k)] {
                        let (yy, xx) = (y + dy, x + dx);
                        let (h, l) = match windows.last() {
                            None => (base(yy, xx), base(yy, xx)),
                            Some(_) if yy >= prows || xx >= pcols => (0.0, 0.0),
                            Some(prev) => {
                                let [h, l] = prev[yy * pcols + xx];
                                (f64::from(h), f64::from(l))
                            }
                        };
                        hi = hi.max(h);
                        lo = lo.min(l);
                    }
                    window[y * pcols + x] = [round_up(hi), round_down(lo)];
                }
            }
            windows.push(window);
        }
        Self {
            geometry,
            cert,
            cells,
            first,
            row_h,
            col_h,
            h_suffix,
            windows,
            ternary: TernaryGrid::build(grid, DEFAULT_TAU),
        }
    }

    /// The grid's geometry.
    /// The grid prepared for the ternary match (the search's first shift comes from it).
    pub(crate) fn ternary(&self) -> &TernaryGrid {
        &self.ternary
    }

    /// The geometry of the grid it was prepared from.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// Bytes held on the heap by this prepared grid (certainties, cell lists, window extremes).
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.cert.len() * size_of::<f64>()
            + self.cells.len() * size_of::<(u32, f64)>()
            + self.first.len() * size_of::<u32>()
            + (self.row_h.len() + self.col_h.len() + self.h_suffix.len()) * size_of::<f64>()
            + self.windows.iter().map(Vec::len).sum::<usize>() * size_of::<[f32; 2]>()
            + self.ternary.heap_bytes()
    }

    /// Number of cells off the prior.
    pub fn touched_cells(&self) -> usize {
        self.cells.len()
    }

    /// Row r's cells with columns in `[lo, hi)` (given as i64, clipped).
    #[inline(always)]
    fn row_cells(&self, r: usize, lo: i64, hi: i64) -> &[(u32, f64)] {
        let cols = self.geometry.cols as i64;
        let at = |c: i64| self.first[r * (cols as usize + 1) + c.clamp(0, cols) as usize] as usize;
        let (start, end) = (at(lo), at(hi));
        &self.cells[start..end.max(start)]
    }
}

/// Tangents `(intercept, slope)` of `log2(1 + x)` at the centres of `TANGENTS` equal bins of
/// `[−1, 1]`.
fn tangents() -> &'static [(f64, f64); TANGENTS] {
    static TABLE: OnceLock<[(f64, f64); TANGENTS]> = OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|i| {
            let x = -1.0 + (i as f64 + 0.5) * 2.0 / TANGENTS as f64;
            let slope = std::f64::consts::LOG2_E / (1.0 + x);
            (x.ln_1p() * std::f64::consts::LOG2_E - slope * x, slope)
        })
    })
}

/// An upper bound of `log2(1 + x)` (any tangent is one, as the function is concave; the bin's
/// own tangent is the tight one).
#[inline(always)]
fn tangent_bound(table: &[(f64, f64); TANGENTS], x: f64) -> f64 {
    let bin = (((x + 1.0) * (TANGENTS as f64 / 2.0)) as usize).min(TANGENTS - 1);
    let (intercept, slope) = table[bin];
    intercept + slope * x
}

/// Sums each profile's minimum over the overlapping lines, for every shift from `-m` to `m`.
fn line_bounds(m: i32, a: &[f64], b: &[f64]) -> Vec<f64> {
    (-m..=m)
        .map(|d| {
            let (lo, hi) = overlap(d, a.len());
            let j = (lo as i64 + i64::from(d)) as usize;
            a[lo..hi].iter().zip(&b[j..]).map(|(x, y)| x.min(*y)).sum()
        })
        .collect()
}

/// Registers two prepared grids with the Moravec/Blackwell match: exactly the result of
/// [`register_naive`](crate::register_naive) with
/// [`MoravecBlackwellMatch`](crate::MoravecBlackwellMatch).
///
/// Exact scores visit only cells off the prior in both grids, in the naive loop's order (so the
/// sums are bit for bit the naive ones). The same branch and bound as
/// [`register_ternary`](crate::register_ternary) prunes sets of shifts: the term is monotone in
/// the stored certainty, so a cell does at best its term against the window's extreme, and a
/// table of tangents bounds `log2(1 + x)` from above without a logarithm; every bound carries a
/// margin above any rounding error of the sums.
///
/// Errors when the grids differ in geometry.
pub fn register_moravec_blackwell(
    short: &MbGrid,
    stored: &MbGrid,
    window: RegistrationWindow,
) -> Result<Registration, LearnerError> {
    check_same_geometry(&short.geometry, &stored.geometry)?;
    let search = Search::new(short, stored, window);
    let best = best_shift_hinted(
        &search,
        search.rows,
        search.cols,
        &hint(short, stored, window),
    );
    Ok(registration(&short.geometry, best))
}

/// Registers two prepared grids both ways with the Moravec/Blackwell match:
/// `(register_moravec_blackwell(a, b, window), register_moravec_blackwell(b, a, window))`, found
/// by one search.
///
/// The term is symmetric (`a·b = b·a` exactly in floating point), and at shift `t` the
/// overlapping cells of `(a, b)` are those of `(b, a)` at `−t` in the same row-major order, so
/// the score of `(a, b)` at `t` is bit for bit that of `(b, a)` at `−t`. One branch and bound over
/// `a`'s scores keeps the best shift of each direction (they differ only in the tie-break among
/// equal scores) and drops a set of shifts only when it is hopeless for both.
///
/// Errors when the grids differ in geometry.
pub fn register_moravec_blackwell_pair(
    a: &MbGrid,
    b: &MbGrid,
    window: RegistrationWindow,
) -> Result<(Registration, Registration), LearnerError> {
    check_same_geometry(&a.geometry, &b.geometry)?;
    let search = Search::new(a, b, window);
    let (ab, ba) = best_shift_pair_hinted(&search, search.rows, search.cols, &hint(a, b, window));
    Ok((registration(&a.geometry, ab), registration(&a.geometry, ba)))
}

/// A shift likely to score well, scored first so that the search starts with a good incumbent
/// (the result does not depend on it): the ternary match's best shift, found a hundred times
/// faster; it is most often the Moravec/Blackwell one or near it.
fn hint(a: &MbGrid, b: &MbGrid, window: RegistrationWindow) -> Vec<(i32, i32)> {
    register_ternary_pair(&a.ternary, &b.ternary, window)
        .map(|(r, _)| vec![(r.shift_rows, r.shift_cols)])
        .unwrap_or_default()
}

/// The registration of a search's best `(score, d_row, d_col)`.
fn registration(geometry: &GridGeometry, best: (f64, i32, i32)) -> Registration {
    let (score, d_row, d_col) = best;
    Registration {
        score,
        shift_rows: d_row,
        shift_cols: d_col,
        overlap_cells: overlap_cells(geometry, d_row, d_col),
    }
}

/// The state of one search: the bounds of one pair of grids.
pub(crate) struct Search<'a> {
    a: &'a MbGrid,
    b: &'a MbGrid,
    rows: (i32, i32),
    cols: (i32, i32),
    row_bound: LineMax<f64>,
    col_bound: LineMax<f64>,
    margin: f64,
    table: &'static [(f64, f64); TANGENTS],
}

impl<'a> Search<'a> {
    /// The window's row and column shifts, inclusive.
    pub(crate) fn window(&self) -> ((i32, i32), (i32, i32)) {
        (self.rows, self.cols)
    }

    /// The bounds of `(a, b)` for a search of the window (errors when the geometries differ).
    pub(crate) fn checked(
        a: &'a MbGrid,
        b: &'a MbGrid,
        window: RegistrationWindow,
    ) -> Result<Self, LearnerError> {
        check_same_geometry(&a.geometry, &b.geometry)?;
        Ok(Self::new(a, b, window))
    }

    fn new(a: &'a MbGrid, b: &'a MbGrid, window: RegistrationWindow) -> Self {
        let g = a.geometry;
        let (mr, mc) = (*window.row_shifts(&g).end(), *window.col_shifts(&g).end());
        let n = g.cells() as f64;
        Self {
            a,
            b,
            rows: (-mr, mr),
            cols: (-mc, mc),
            row_bound: LineMax::new(line_bounds(mr, &a.row_h, &b.row_h)),
            col_bound: LineMax::new(line_bounds(mc, &a.col_h, &b.col_h)),
            // Each term lies in [log2(1 − MAX²), 1], |term| < 21; rounding of a sum of n terms
            // (or of n tangent bounds) is below n·ε·Σ|t| ≤ 21·n²·ε. Twice that, plus a constant,
            // is safe.
            margin: 42.0 * (n + 4.0) * (n + 4.0) * f64::EPSILON + 1e-9,
            table: tangents(),
        }
    }

    /// Short-term rows that can meet a stored cell for row shifts `[r0, r0 + k)`.
    fn rows(&self, r0: i64, k: i64) -> std::ops::Range<usize> {
        let rows = self.a.geometry.rows as i64;
        let lo = 0.max(1 - r0 - k) as usize;
        lo..(rows.min(rows - r0).max(0) as usize).max(lo)
    }

    /// The exact score at shift (r0, c0): `term(a, b)` summed over the short-term cells off the
    /// prior whose stored partner is off the prior too, in the naive loop's order; `None` once
    /// the partial sum plus the bound of the remaining rows is hopeless.
    fn exact(&self, r0: i64, c0: i64, need: Need) -> Option<f64> {
        let cols = self.a.geometry.cols;
        let mut acc = 0.0;
        for r in self.rows(r0, 1) {
            let base = (r as i64 + r0) * cols as i64 + c0;
            for &(c, a) in self.a.row_cells(r, -c0, cols as i64 - c0) {
                let b = self.b.cert[(base + i64::from(c)) as usize];
                if b != 0.0 {
                    acc += mb_term(a, b);
                }
            }
            if need.hopeless(acc + self.a.h_suffix[r + 1] + self.margin) {
                return None;
            }
        }
        Some(acc)
    }

    /// A tangent bound for the shifts `[r0, r0 + k) × [c0, c0 + k)`: `Σ tangent(a · b)` over the
    /// short-term cells off the prior, with `b = stored(i, a)` the best stored certainty the
    /// cell can meet (`i` its index through `pitch = (row length, padding)`). Summed in four
    /// lanes (the margin covers any order); `None` once the bound is shown hopeless.
    #[inline(always)]
    fn tangent_sum(
        &self,
        (r0, c0, k): (i64, i64, i64),
        need: Need,
        stored: impl Fn(usize, f64) -> f64,
        pitch: (usize, usize),
    ) -> Option<f64> {
        let cols = self.a.geometry.cols as i64;
        let table = self.table;
        let mut lanes = [0.0f64; 4];
        for r in self.rows(r0, k) {
            let base = (r as i64 + r0 + pitch.1 as i64) * pitch.0 as i64 + pitch.1 as i64 + c0;
            let cells = self.a.row_cells(r, 1 - c0 - k, cols - c0);
            let mut chunks = cells.chunks_exact(4);
            for chunk in &mut chunks {
                for (lane, &(c, a)) in lanes.iter_mut().zip(chunk) {
                    let b = stored((base + i64::from(c)) as usize, a);
                    if b != 0.0 {
                        *lane += tangent_bound(table, a * b);
                    }
                }
            }
            for (lane, &(c, a)) in lanes.iter_mut().zip(chunks.remainder()) {
                let b = stored((base + i64::from(c)) as usize, a);
                if b != 0.0 {
                    *lane += tangent_bound(table, a * b);
                }
            }
            let acc = (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
            if need.hopeless(acc + self.a.h_suffix[r + 1] + self.margin) {
                return None;
            }
        }
        Some((lanes[0] + lanes[1]) + (lanes[2] + lanes[3]))
    }
}

impl SetBound for Search<'_> {
    fn bound(&self, r0: i32, c0: i32, level: usize, need: Need) -> Option<f64> {
        let side = 1i32 << level;
        let row_max = self.row_bound.get((r0 - self.rows.0) as usize, level);
        let col_max = self.col_bound.get((c0 - self.cols.0) as usize, level);
        if need.hopeless(row_max.min(col_max) + self.margin) {
            return None;
        }
        let (r0, c0) = (i64::from(r0), i64::from(c0));
        if level > 0 {
            // The window's maximum for a cell with a > 0, its minimum for a < 0.
            let window = &self.b.windows[level - 1];
            let pick = |i: usize, a: f64| f64::from(window[i][usize::from(a < 0.0)]);
            let pitch = (self.b.geometry.cols + PAD, PAD);
            let bound = self.tangent_sum((r0, c0, i64::from(side)), need, pick, pitch)?;
            return Some(bound + self.margin);
        }
        // A single shift: first the cheap tangent bound, then, if it may win, the exact sum.
        let cert = &self.b.cert;
        let pitch = (self.b.geometry.cols, 0);
        let bound = self.tangent_sum((r0, c0, 1), need, |i, _| cert[i], pitch)?;
        if need.hopeless(bound + self.margin) {
            return None;
        }
        self.exact(r0, c0, need)
    }
}

#[cfg(test)]
mod tests;
