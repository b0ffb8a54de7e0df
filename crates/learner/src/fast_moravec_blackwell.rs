//! The fast exact registration for the Moravec/Blackwell match.
//!
//! A grid is prepared once into per-cell certainties `c = 2p − 1`, the list of its cells off the
//! prior row by row, the certainties again as dense `f32` rows, and, for windows of side
//! `k = 2, 4, 8, 16`, the largest and smallest certainty of the k × k window starting at each
//! cell (cells outside the grid count as 0).
//!
//! An exact score visits only cells off the prior in both grids, in the naive loop's row-major
//! order, so the sum is bit for bit the naive one (a skipped term is exactly 0).
//!
//! The branch and bound over shifts (`shift_tree.rs`) takes its bounds from one of two sources
//! (`pair_bound.rs`). Most pairs have a **spectral bound** of every shift at once
//! (`spectra.rs`, `components.rs`, `quantized.rs`, `upper_poly.rs`, `spectral_search.rs`): exact for every pair
//! of cells one of which is at the grid's saturation, an upper polynomial for the others, from
//! one inverse FFT per pair; only one to a few shifts per pair then reach an exact sum. Where
//! that bound would be loose, or the grids' saturations differ, the **per-cell bound** serves.
//! It rests on one fact: the term
//! `f(x) = log2(1 + x)`, `x = a·b`, is increasing in `b` for `a > 0` (decreasing for `a < 0`), so
//! over a set of shifts a cell does at best `f(a · windowmax)` (or `f(a · windowmin)`). That
//! upper bound is computed in `f32`, eight cells per vector instruction, by an upper bound of
//! the logarithm (`log2_bound.rs`); each bound carries a margin larger than any floating-point
//! rounding of its sums, so pruning never changes the result.

use crate::error::LearnerError;
use crate::fast_ternary::TernaryGrid;
use crate::moravec_blackwell::{mb_certainty, mb_term};
use crate::registration::{Registration, RegistrationWindow, overlap, overlap_cells};
use crate::shift_tree::{
    LineMax, Need, SetBound, TOP_LEVEL, best_shift_hinted, best_shift_pair_hinted,
};
use crate::ternary::DEFAULT_TAU;
use crate::ternary_search::Tier;
use log2_bound::{CHUNK, TERM_OVER, row_bound};
pub(crate) use pair_bound::PairBound;
use placelearn_grid::{EvidenceGrid, GridGeometry};
use spectra::Spectra;
use std::sync::OnceLock;

mod components;
mod log2_bound;
mod pair_bound;
mod quantized;
mod spectra;
mod spectral_search;
mod upper_poly;

/// Padding rows above and columns left of the window planes: the largest window side.
const PAD: usize = 1 << TOP_LEVEL;

/// How often (in short-term rows) a bound checks whether it is already hopeless.
const EXIT_ROWS: usize = 4;

/// Largest magnitude of a bound term (`log2(4·10⁻⁷)` is −21.3), for the rounding margin.
const TERM_MAX: f64 = 25.0;

/// A grid prepared for Moravec/Blackwell registration: certainties, the cells off the prior, the
/// certainties as dense `f32` rows, and the largest and smallest certainty of every square
/// window of side 2, 4, 8 and 16 (about 50 bytes per cell of the grid padded by 16 rows and
/// columns: 300 KB for a 64 × 64 grid), the grid prepared for the ternary match, whose
/// registration gives the per-cell search its first shift, and, made on first use, the spectra
/// of the spectral bound (338 KB for a 64 × 64 grid and a ±32 window).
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
    /// `bound_suffix[r]`: `h_suffix[r]` plus [`TERM_OVER`] for every cell off the prior in rows
    /// `r..`: no bound term of those rows can add more.
    bound_suffix: Vec<f64>,
    /// The certainties rounded to `f32`, row r at `r·(cols + CHUNK)`, zero past the row's end.
    dense: Vec<f32>,
    /// Per row, the columns `[first, end)` of its cells off the prior (`(0, 0)` if none).
    extent: Vec<(u32, u32)>,
    /// Per level `l` (window side `2^l`; level 0 is the cell itself): the window's maximum
    /// certainty, rounded up to `f32` (to nearest at level 0), at
    /// `(y + PAD)·plane_pitch(cols) + x + PAD` for windows starting at `y, x ≥ −PAD` (0 for
    /// windows starting at `x ≥ cols`, in the last `CHUNK` columns of a plane row).
    window_max: Vec<Vec<f32>>,
    /// The same for the minimum, rounded down, from level 1 (at level 0 it is the maximum).
    window_min: Vec<Vec<f32>>,
    /// The grid prepared for the ternary match (τ = 2/3): its registration, a hundred times
    /// cheaper, gives the search a good first shift to score (boxed: it is as large as the rest).
    ternary: Box<TernaryGrid>,
    /// The spectra of the spectral bound (`spectra.rs`), made on first use for the padded size
    /// of the first window registered (`None` inside when the grid has none).
    spectra: LazySpectra,
}

/// Spectra made on first use. Derived from the certainties, so two grids equal in everything
/// else are equal whether or not theirs were made yet.
#[derive(Debug, Clone, Default)]
struct LazySpectra(OnceLock<Option<Box<Spectra>>>);

impl PartialEq for LazySpectra {
    fn eq(&self, _: &Self) -> bool {
        true
    }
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
        let (mut h_suffix, mut bound_suffix) = (vec![0.0; rows + 1], vec![0.0; rows + 1]);
        for r in (0..rows).rev() {
            h_suffix[r] = h_suffix[r + 1] + row_h[r];
            let known = first[(r + 1) * (cols + 1) - 1] - first[r * (cols + 1)];
            bound_suffix[r] = bound_suffix[r + 1] + row_h[r] + TERM_OVER * f64::from(known);
        }
        let (window_max, window_min) = window_extremes(&cert, rows, cols);
        let (dense, extent) = dense_rows(&cert, rows, cols);
        Self {
            geometry,
            cert,
            cells,
            first,
            row_h,
            col_h,
            h_suffix,
            bound_suffix,
            dense,
            extent,
            window_max,
            window_min,
            ternary: Box::new(TernaryGrid::build(grid, DEFAULT_TAU)),
            spectra: LazySpectra::default(),
        }
    }

    /// The spectra for the padded transform `size`, made on first use: `None` when the grid
    /// has none, or when they were made for another size (another window).
    fn spectra(&self, size: (usize, usize)) -> Option<&Spectra> {
        let (rows, cols) = (self.geometry.rows, self.geometry.cols);
        (self.spectra.0)
            .get_or_init(|| Spectra::new(&self.cert, rows, cols, size).map(Box::new))
            .as_deref()
            .filter(|s| s.size() == size)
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
            + (self.row_h.len() + self.col_h.len() + self.h_suffix.len() + self.bound_suffix.len())
                * size_of::<f64>()
            + self.dense.len() * size_of::<f32>()
            + self.extent.len() * size_of::<(u32, u32)>()
            + (self.window_max.iter().chain(&self.window_min))
                .map(Vec::len)
                .sum::<usize>()
                * size_of::<f32>()
            + self.ternary.heap_bytes()
            + (self.spectra.0.get())
                .and_then(Option::as_deref)
                .map_or(0, |s| std::mem::size_of::<Spectra>() + s.heap_bytes())
    }

    /// Number of cells off the prior.
    pub fn touched_cells(&self) -> usize {
        self.cells.len()
    }

    /// The maximum and minimum planes of the windows of side `2^level` (see `window_max`).
    #[inline(always)]
    fn window(&self, level: usize) -> (&[f32], &[f32]) {
        let min = if level == 0 {
            &self.window_max[0]
        } else {
            &self.window_min[level - 1]
        };
        (&self.window_max[level], min)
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

/// The row pitch of the window planes of a grid with `cols` columns: `PAD` columns of windows
/// starting left of the grid, `cols`, and `CHUNK` of windows starting right of it (all 0), so that
/// a bound's last vector of a row reads zeros past the grid's right edge.
fn plane_pitch(cols: usize) -> usize {
    PAD + cols + CHUNK
}

/// The largest and smallest certainty of every window of side `2^l` (see `MbGrid::window_max`):
/// `l = 0 ..= TOP_LEVEL` for the maxima, `l = 1 ..= TOP_LEVEL` for the minima.
fn window_extremes(cert: &[f64], rows: usize, cols: usize) -> (Vec<Vec<f32>>, Vec<Vec<f32>>) {
    let (prows, pcols, pitch) = (rows + PAD, cols + PAD, plane_pitch(cols));
    let base = |y: usize, x: usize| {
        // Padded coordinates; outside the grid a cell counts as 0.
        if y < PAD || x < PAD || y >= prows || x >= pcols {
            0.0
        } else {
            cert[(y - PAD) * cols + x - PAD]
        }
    };
    let mut level_0 = vec![0f32; prows * pitch];
    for (i, v) in level_0.iter_mut().enumerate() {
        *v = base(i / pitch, i % pitch) as f32;
    }
    let (mut window_max, mut window_min) = (vec![level_0], Vec::<Vec<f32>>::new());
    for level in 1..=TOP_LEVEL {
        let k = 1usize << (level - 1);
        let (hi_plane, lo_plane) = {
            // The four windows of side k that make up one of side 2k (0 outside the planes).
            let quarter = |yy: usize, xx: usize| -> (f64, f64) {
                if level == 1 {
                    (base(yy, xx), base(yy, xx))
                } else if yy >= prows || xx >= pcols {
                    (0.0, 0.0)
                } else {
                    let i = yy * pitch + xx;
                    (
                        f64::from(window_max[level - 1][i]),
                        f64::from(window_min[level - 2][i]),
                    )
                }
            };
            let mut hi_plane = vec![0f32; prows * pitch];
            let mut lo_plane = vec![0f32; prows * pitch];
            for y in 0..prows {
                for x in 0..pcols {
                    let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
                    for (dy, dx) in [(0, 0), (0, k), (k, 0), (k, k)] {
                        let (h, l) = quarter(y + dy, x + dx);
                        hi = hi.max(h);
                        lo = lo.min(l);
                    }
                    hi_plane[y * pitch + x] = round_up(hi);
                    lo_plane[y * pitch + x] = round_down(lo);
                }
            }
            (hi_plane, lo_plane)
        };
        window_max.push(hi_plane);
        window_min.push(lo_plane);
    }
    (window_max, window_min)
}

/// The certainties as dense `f32` rows of pitch `cols + CHUNK` (zeros past each row's end), and
/// per row the columns `[first, end)` of its cells off the prior (`(0, 0)` if none).
fn dense_rows(cert: &[f64], rows: usize, cols: usize) -> (Vec<f32>, Vec<(u32, u32)>) {
    let pitch = cols + CHUNK;
    let mut dense = vec![0f32; rows * pitch];
    let mut extent = vec![(0u32, 0u32); rows];
    for (r, row) in cert.chunks_exact(cols).enumerate() {
        for (d, &a) in dense[r * pitch..][..cols].iter_mut().zip(row) {
            *d = a as f32;
        }
        let known = |&(_, &a): &(usize, &f64)| a != 0.0;
        if let (Some((lo, _)), Some((hi, _))) = (
            row.iter().enumerate().find(known),
            row.iter().enumerate().rfind(known),
        ) {
            extent[r] = (lo as u32, hi as u32 + 1);
        }
    }
    (dense, extent)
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
/// [`register_ternary`](crate::register_ternary) prunes sets of shifts, by the spectral bound
/// of every shift (one inverse FFT; see the module doc) where it applies, else by the per-cell
/// bound: the term is monotone in the stored certainty, so a cell does at best its term against
/// the window's extreme, bounded from above in `f32` eight cells at a time by a logarithm of
/// known error. Every bound carries a margin above any rounding error of the sums.
///
/// Errors when the grids differ in geometry.
pub fn register_moravec_blackwell(
    short: &MbGrid,
    stored: &MbGrid,
    window: RegistrationWindow,
) -> Result<Registration, LearnerError> {
    let bound = PairBound::checked(short, stored, window)?;
    let (rows, cols) = bound.window();
    let best = best_shift_hinted(&bound, rows, cols, &bound.hints());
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
    let bound = PairBound::checked(a, b, window)?;
    let (rows, cols) = bound.window();
    let (ab, ba) = best_shift_pair_hinted(&bound, rows, cols, &bound.hints());
    Ok((registration(&a.geometry, ab), registration(&a.geometry, ba)))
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
    /// Per-line bounds (row shifts, column shifts), unless the search has a tighter bound
    /// for its sets of shifts (the spectral one).
    lines: Option<(LineMax<f64>, LineMax<f64>)>,
    /// Above any rounding of an exact sum in `f64`.
    margin: f64,
    /// Above any rounding of a bound's sums in `f32`.
    bound_margin: f64,
    /// Whether the CPU runs AVX2 (the bound's kernel is compiled for it too).
    avx2: bool,
}

impl<'a> Search<'a> {
    /// The search with per-line bounds, which prune sets of shifts of little overlap.
    fn with_lines(mut self) -> Self {
        let (mr, mc) = (self.rows.1, self.cols.1);
        let (a, b) = (self.a, self.b);
        self.lines = Some((
            LineMax::new(line_bounds(mr, &a.row_h, &b.row_h)),
            LineMax::new(line_bounds(mc, &a.col_h, &b.col_h)),
        ));
        self
    }

    /// The search without per-line bounds (see [`Self::with_lines`]).
    fn new(a: &'a MbGrid, b: &'a MbGrid, window: RegistrationWindow) -> Self {
        let g = a.geometry;
        let (mr, mc) = (*window.row_shifts(&g).end(), *window.col_shifts(&g).end());
        let n = g.cells() as f64;
        Self {
            a,
            b,
            rows: (-mr, mr),
            cols: (-mc, mc),
            lines: None,
            // Each term lies in [log2(1 − MAX²), 1], |term| < 21; rounding of a sum of n terms
            // is below n·ε·Σ|t| ≤ 21·n²·ε. Twice that, plus a constant, is safe.
            margin: 42.0 * (n + 4.0) * (n + 4.0) * f64::EPSILON + 1e-9,
            bound_margin: bound_margin(&g),
            avx2: Tier::detect().has_avx2(),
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

    /// The bound of the shifts `[r0, r0 + k) × [c0, c0 + k)` from the stored planes of window
    /// side `k = 2^level` (the cell itself at level 0): `Σ upper_term(a, b)` over the
    /// short-term cells, with `b` the window's maximum for `a > 0` and its minimum for `a < 0`,
    /// eight cells a vector; `None` once the bound is shown hopeless.
    #[inline(always)]
    fn dense_bound(&self, rck: (i64, i64, i64), level: usize, need: Need) -> Option<f64> {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: AVX2 was detected when the search was set up.
            return unsafe { self.dense_bound_avx2(rck, level, need) };
        }
        self.dense_bound_kernel(rck, level, need, row_bound)
    }

    /// [`Self::dense_bound_kernel`] with the AVX2 row kernel, compiled for AVX2 as a whole (the
    /// row kernel is inlined into it).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn dense_bound_avx2(&self, rck: (i64, i64, i64), level: usize, need: Need) -> Option<f64> {
        // SAFETY: AVX2 is enabled in this function.
        self.dense_bound_kernel(rck, level, need, |a, h, l, n| unsafe {
            log2_bound::row_bound_avx2(a, h, l, n)
        })
    }

    /// The kernel of [`Self::dense_bound`], with `row` summing one row's bound terms in eight
    /// lanes. The lanes are added up in `f64`, lane by lane over the rows; every
    /// [`EXIT_ROWS`] rows (and after the last) their total decides whether to stop.
    #[inline(always)]
    fn dense_bound_kernel(
        &self,
        (r0, c0, k): (i64, i64, i64),
        level: usize,
        need: Need,
        row: impl Fn(&[f32], &[f32], &[f32], usize) -> [f32; CHUNK],
    ) -> Option<f64> {
        let cols = self.a.geometry.cols as i64;
        let a_pitch = self.a.geometry.cols + CHUNK;
        let b_pitch = plane_pitch(self.b.geometry.cols) as i64;
        let (highs, lows) = self.b.window(level);
        let mut lanes = [0f64; CHUNK];
        let total = |lanes: &[f64; CHUNK]| lanes.iter().sum::<f64>();
        let rows = self.rows(r0, k);
        let last = rows.end;
        for r in rows {
            let (first, end) = self.a.extent[r];
            let lo = i64::from(first).max(1 - c0 - k);
            let hi = i64::from(end).min(cols - c0);
            if lo < hi {
                // Past `hi` (up to the row's last vector) either the short-term cells are at the
                // prior or the stored windows start right of the grid: both count 0.
                let a_row = &self.a.dense[r * a_pitch + lo as usize..];
                // The stored index of short-term column `lo`.
                let at = ((r as i64 + r0 + PAD as i64) * b_pitch + PAD as i64 + c0 + lo) as usize;
                let sums = row(a_row, &highs[at..], &lows[at..], (hi - lo) as usize);
                for (lane, sum) in lanes.iter_mut().zip(sums) {
                    *lane += f64::from(sum);
                }
            }
            if (r % EXIT_ROWS == EXIT_ROWS - 1 || r + 1 == last)
                && need.hopeless(total(&lanes) + self.a.bound_suffix[r + 1] + self.bound_margin)
            {
                return None;
            }
        }
        Some(total(&lanes) + self.bound_margin)
    }
}

/// More than the rounding of any bound's sums over grids of `geometry` (each bound term lies
/// above the cell's exact term, tested in `log2_bound.rs`).
///
/// Per row, eight `f32` lanes of at most `m = cols/8 + 1` terms each (of magnitude below
/// `TERM_MAX`) are summed; then each lane over the rows in `f64`, then the lanes. A sum of `n`
/// terms is off by at most `n·ε·Σ|t|`, and the margin is twice that.
fn bound_margin(geometry: &GridGeometry) -> f64 {
    let m = (geometry.cols / CHUNK + 1) as f64;
    let (lanes, rows) = (CHUNK as f64, geometry.rows as f64);
    let per_row = lanes * m * m * TERM_MAX * f64::from(f32::EPSILON);
    let total = (rows + lanes) * rows * lanes * m * TERM_MAX * f64::EPSILON;
    2.0 * (rows * per_row + total)
}

impl SetBound for Search<'_> {
    fn bound(&self, r0: i32, c0: i32, level: usize, need: Need) -> Option<f64> {
        let side = 1i32 << level;
        if let Some((row_bound, col_bound)) = &self.lines {
            let row_max = row_bound.get((r0 - self.rows.0) as usize, level);
            let col_max = col_bound.get((c0 - self.cols.0) as usize, level);
            if need.hopeless(row_max.min(col_max) + self.margin) {
                return None;
            }
        }
        let (r0, c0) = (i64::from(r0), i64::from(c0));
        let bound = self.dense_bound((r0, c0, i64::from(side)), level, need)?;
        if level > 0 {
            return Some(bound + self.margin);
        }
        // A single shift: the exact sum if the bound says it may win.
        if need.hopeless(bound + self.margin) {
            return None;
        }
        self.exact(r0, c0, need)
    }
}

#[cfg(test)]
mod tests;
