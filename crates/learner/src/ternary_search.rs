//! The ternary match's bounds for the branch and bound over shifts (see `shift_tree.rs`).
//!
//! For a set of shifts `(d_row, d_col) ∈ [R0, R0 + k) × [C0, C0 + k)`, the best score of any
//! shift is at most the sum over the short-term grid's confident cells of the best product that
//! cell can get within the set: `+1` if the stored k × k window starting at the cell's shifted
//! position holds a cell of its class (`D_k`), `−1` if the window is entirely of the opposite
//! class (`E_k`), `0` otherwise. With the bit planes of [`TernaryGrid`] that is
//! `popcount((P_A & D_k(P_B)) | (N_A & D_k(N_B))) − popcount((P_A & E_k(N_B)) | (N_A & E_k(P_B)))`
//! per word, the same cost as one exact score. Cheaper still, agreeing cells are at most
//! `Σ min(occA, occB) + min(emptyA, emptyB)` over the rows of a row shift (and over the columns
//! of a column shift).
//!
//! The kernels are compiled three times, for plain x86-64, with `popcnt`, and with
//! `popcnt` + BMI2 + AVX2 (LLVM vectorises the popcounts over rows), and the best variant the
//! CPU supports is chosen at run time.

use crate::error::LearnerError;
use crate::fast_ternary::{LEVELS, PAD, TernaryGrid, funnel};
use crate::registration::{Registration, RegistrationWindow, check_same_geometry, overlap_cells};
use crate::shift_tree::{
    Floor, LineMax, Need, SetBound, TOP_LEVEL, best_shift, best_shift_above, best_shift_pair,
};

mod batch;
mod batch_avx2;
mod batch_planes;
pub(crate) use batch::Batch;

const _: () = assert!(TOP_LEVEL == LEVELS, "one dilation level per tree level");

/// Registers two prepared grids with the ternary match: exactly the result of
/// [`register_naive`](crate::register_naive) with [`TernaryMatch`](crate::TernaryMatch) of the
/// same `tau`, found much faster.
///
/// An exact score costs two popcounts per 64 cells. An exact branch and bound covers the window
/// with 16 × 16 sets of shifts, split into quadrants down to single shifts, visited best bound
/// first. The bound of a k × k set sums, over the short-term grid's confident cells, `+1` if the
/// stored k × k window at the cell's shifted position holds a cell of its class and `−1` if that
/// window is entirely of the opposite class (dilated and eroded bit planes, two popcounts per 64
/// cells); row and column class counts give cheaper bounds still. A set is dropped only when its
/// bound cannot beat the best score so far under the tie-break rule. The kernels are compiled for
/// plain x86-64, `popcnt` and `popcnt` + BMI2 + AVX2, chosen at run time.
///
/// Errors when the grids differ in geometry or were prepared with different thresholds.
pub fn register_ternary(
    short: &TernaryGrid,
    stored: &TernaryGrid,
    window: RegistrationWindow,
) -> Result<Registration, LearnerError> {
    check_pair(short, stored)?;
    Ok(register_with_tier(short, stored, window, Tier::detect()))
}

/// The bounds of `(short, stored)` for a search of the window, after the checks of
/// [`register_ternary`].
pub(crate) fn search_bounds<'a>(
    short: &'a TernaryGrid,
    stored: &'a TernaryGrid,
    window: RegistrationWindow,
) -> Result<Search<'a>, LearnerError> {
    check_pair(short, stored)?;
    Ok(Search::new(short, stored, window, Tier::detect()))
}

/// [`register_ternary`] of `(short, stored)` when its score is more than `floor`, and `None`
/// when no shift's is. When some shift beats the floor the result is exactly
/// [`register_ternary`]'s (the best shift beats it, and so do all shifts tied with it); a search
/// that cannot beat it stops early, most often after the top-level sets' bounds.
///
/// Errors as [`register_ternary`].
pub fn register_ternary_above(
    short: &TernaryGrid,
    stored: &TernaryGrid,
    window: RegistrationWindow,
    floor: f64,
) -> Result<Option<Registration>, LearnerError> {
    let search = search_bounds(short, stored, window)?;
    let floor = Floor {
        score: floor,
        strict: true,
    };
    let found = best_shift_above(&search, search.rows, search.cols, floor);
    Ok(found.map(|best| registration(&short.geometry, best)))
}

/// Rows of `a` that can meet a confident cell of `b` for row shifts `[r0, r0 + k)`.
fn row_range(a: &TernaryGrid, b: &TernaryGrid, r0: i32, k: i32) -> (usize, usize) {
    rows_meeting(a.known_rows, b, r0, k)
}

/// Rows among `known` (a short-term grid's rows `[start, end)` holding its confident cells)
/// that can meet a confident cell of `b` for row shifts `[r0, r0 + k)`.
fn rows_meeting(known: (usize, usize), b: &TernaryGrid, r0: i32, k: i32) -> (usize, usize) {
    let rows = b.geometry.rows as i64;
    let (r0, k) = (i64::from(r0), i64::from(k));
    let (b_lo, b_hi) = (b.known_rows.0 as i64, b.known_rows.1 as i64);
    let lo = 0.max(1 - r0 - k).max(known.0 as i64).max(b_lo - r0 - k + 1);
    let hi = rows.min(rows - r0).min(known.1 as i64).min(b_hi - r0);
    (lo as usize, hi.max(lo) as usize)
}

/// The window's row and column shifts, inclusive, for grids of `a`'s geometry.
fn window_shifts(a: &TernaryGrid, window: RegistrationWindow) -> ((i32, i32), (i32, i32)) {
    let g = &a.geometry;
    let (mr, mc) = (*window.row_shifts(g).end(), *window.col_shifts(g).end());
    ((-mr, mr), (-mc, mc))
}

/// Errors unless two grids share geometry and threshold.
fn check_pair(a: &TernaryGrid, b: &TernaryGrid) -> Result<(), LearnerError> {
    check_same_geometry(&a.geometry, &b.geometry)?;
    if a.tau.to_bits() != b.tau.to_bits() {
        return Err(LearnerError::MetricMismatch(format!(
            "ternary grids prepared with tau {} and {}",
            a.tau, b.tau
        )));
    }
    Ok(())
}

/// [`register_ternary`] with a given kernel variant (the tests run every variant).
fn register_with_tier(
    short: &TernaryGrid,
    stored: &TernaryGrid,
    window: RegistrationWindow,
    tier: Tier,
) -> Registration {
    let search = Search::new(short, stored, window, tier);
    let best = best_shift(&search, search.rows, search.cols);
    registration(&short.geometry, best)
}

/// Registers two prepared grids both ways with the ternary match:
/// `(register_ternary(a, b, window), register_ternary(b, a, window))`, found by one search.
///
/// The score of `(a, b)` at shift `t` is that of `(b, a)` at `−t`, so one branch and bound over
/// `a`'s scores serves both directions; it keeps the best shift of each (they differ only in the
/// tie-break among equal scores) and drops a set of shifts only when it is hopeless for both.
/// Costs about as much as one [`register_ternary`].
///
/// Errors when the grids differ in geometry or were prepared with different thresholds.
pub fn register_ternary_pair(
    a: &TernaryGrid,
    b: &TernaryGrid,
    window: RegistrationWindow,
) -> Result<(Registration, Registration), LearnerError> {
    check_pair(a, b)?;
    Ok(pair_with_tier(a, b, window, Tier::detect()))
}

/// [`register_ternary_pair`] with a given kernel variant.
fn pair_with_tier(
    a: &TernaryGrid,
    b: &TernaryGrid,
    window: RegistrationWindow,
    tier: Tier,
) -> (Registration, Registration) {
    let search = Search::new(a, b, window, tier);
    let (ab, ba) = best_shift_pair(&search, search.rows, search.cols);
    (registration(&a.geometry, ab), registration(&a.geometry, ba))
}

/// The registration of a search's best `(score, d_row, d_col)`.
fn registration(geometry: &placelearn_grid::GridGeometry, best: (f64, i32, i32)) -> Registration {
    let (score, d_row, d_col) = best;
    Registration {
        score,
        shift_rows: d_row,
        shift_cols: d_col,
        overlap_cells: overlap_cells(geometry, d_row, d_col),
    }
}

/// Which compiled variant of the row kernels the CPU can run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Tier {
    /// Plain code (software popcount).
    Portable,
    /// `popcnt` instruction.
    #[cfg(target_arch = "x86_64")]
    Popcnt,
    /// `popcnt`, BMI2 shifts and AVX2 vectors.
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// AVX-512 with its vector popcount (`vpopcntq`), eight rows per instruction.
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Tier {
    /// Whether this tier runs AVX2 code (the Moravec/Blackwell bound's kernel needs it too).
    pub(crate) fn has_avx2(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            matches!(self, Tier::Avx2 | Tier::Avx512)
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }

    /// The best tier of this CPU (feature detection is cached by std).
    pub(crate) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("popcnt") {
                if std::arch::is_x86_feature_detected!("avx512f")
                    && std::arch::is_x86_feature_detected!("avx512vpopcntdq")
                    && std::arch::is_x86_feature_detected!("avx512vl")
                    && std::arch::is_x86_feature_detected!("avx512bw")
                    && std::arch::is_x86_feature_detected!("bmi2")
                    && std::arch::is_x86_feature_detected!("avx2")
                {
                    return Tier::Avx512;
                }
                if std::arch::is_x86_feature_detected!("bmi2")
                    && std::arch::is_x86_feature_detected!("avx2")
                {
                    return Tier::Avx2;
                }
                return Tier::Popcnt;
            }
        }
        Tier::Portable
    }
}

/// One kernel call: short-term rows `lo..hi` against the stored planes of `level` at anchor
/// `(r0, c0)`.
#[derive(Debug, Clone, Copy)]
struct Job {
    lo: usize,
    hi: usize,
    r0: i32,
    c0: i32,
    level: usize,
}

/// The state of one search: the bounds of one pair of grids.
pub(crate) struct Search<'a> {
    a: &'a TernaryGrid,
    b: &'a TernaryGrid,
    /// Row and column shifts of the window, inclusive.
    rows: (i32, i32),
    cols: (i32, i32),
    /// Agreement bounds per row shift and per column shift, indexed from the window's start.
    row_bound: LineMax<i64>,
    col_bound: LineMax<i64>,
    tier: Tier,
}

/// `Σ min(occA, occB) + min(emptyA, emptyB)` over the overlapping lines, for every shift from
/// `-m` to `m` (`m < len`).
///
/// Computed line by line of `a`, each adding its term to every shift at once against `b`'s
/// counts padded with `m` zero lines each side (a count is never negative, so a padding line
/// adds `min(x, 0) = 0`): plain loops over contiguous slices, no reductions, so that the
/// caller's CPU features vectorise them.
#[inline(always)]
fn line_bounds_kernel(m: i32, a: (&[i32], &[i32]), b: (&[i32], &[i32])) -> Vec<i64> {
    let len = a.0.len();
    let m = m as usize;
    let width = 2 * m + 1;
    let pad = |v: &[i32]| {
        let mut out = vec![0i32; len + 2 * m];
        out[m..m + len].copy_from_slice(v);
        out
    };
    let (b_occ, b_emp) = (pad(b.0), pad(b.1));
    let mut sums = vec![0i32; width];
    for i in 0..len {
        let (occ, emp) = (a.0[i], a.1[i]);
        if occ == 0 && emp == 0 {
            continue;
        }
        // Line i of `a` meets line i + d of `b`: padded index i + d + m.
        let (bo, be) = (&b_occ[i..i + width], &b_emp[i..i + width]);
        for k in 0..width {
            sums[k] += occ.min(bo[k]) + emp.min(be[k]);
        }
    }
    // Room for the run maxima `LineMax` adds, so that it does not move the bounds.
    let mut out = Vec::with_capacity(width * (TOP_LEVEL + 1));
    out.extend(sums.iter().map(|&s| i64::from(s)));
    out
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "popcnt,bmi2,avx2")]
fn line_bounds_avx2(m: i32, a: (&[i32], &[i32]), b: (&[i32], &[i32])) -> Vec<i64> {
    line_bounds_kernel(m, a, b)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "popcnt,bmi2,avx2,avx512f,avx512vl,avx512bw,avx512vpopcntdq")]
fn line_bounds_avx512(m: i32, a: (&[i32], &[i32]), b: (&[i32], &[i32])) -> Vec<i64> {
    line_bounds_kernel(m, a, b)
}

/// [`line_bounds_kernel`] compiled for the tier, as the maxima over runs of shifts.
fn line_bounds(tier: Tier, m: i32, a: (&[i32], &[i32]), b: (&[i32], &[i32])) -> LineMax<i64> {
    // SAFETY: the tier's CPU features were detected by `Tier::detect`.
    LineMax::new(match tier {
        #[cfg(target_arch = "x86_64")]
        Tier::Avx2 => unsafe { line_bounds_avx2(m, a, b) },
        #[cfg(target_arch = "x86_64")]
        Tier::Avx512 => unsafe { line_bounds_avx512(m, a, b) },
        _ => line_bounds_kernel(m, a, b),
    })
}

impl<'a> Search<'a> {
    /// The window's row and column shifts, inclusive.
    pub(crate) fn window(&self) -> ((i32, i32), (i32, i32)) {
        (self.rows, self.cols)
    }

    fn new(a: &'a TernaryGrid, b: &'a TernaryGrid, window: RegistrationWindow, tier: Tier) -> Self {
        let (rows, cols) = window_shifts(a, window);
        let (mr, mc) = (rows.1, cols.1);
        Self {
            a,
            b,
            rows,
            cols,
            row_bound: line_bounds(tier, mr, (&a.row_occ, &a.row_emp), (&b.row_occ, &b.row_emp)),
            col_bound: line_bounds(tier, mc, (&a.col_occ, &a.col_emp), (&b.col_occ, &b.col_emp)),
            tier,
        }
    }

    /// Short-term rows that can meet a confident stored cell for row shifts `[r0, r0 + k)`.
    fn row_range(&self, r0: i32, k: i32) -> (usize, usize) {
        row_range(self.a, self.b, r0, k)
    }
}

impl SetBound for Search<'_> {
    fn bound(&self, r0: i32, c0: i32, level: usize, need: Need) -> Option<f64> {
        let side = 1i32 << level;
        // The cheap bounds first: the best row shift and the best column shift of the set.
        let row_max = self.row_bound.get((r0 - self.rows.0) as usize, level);
        let col_max = self.col_bound.get((c0 - self.cols.0) as usize, level);
        if need.hopeless(row_max.min(col_max) as f64) {
            return None;
        }
        let (lo, hi) = self.row_range(r0, side);
        let job = Job {
            lo,
            hi,
            r0,
            c0,
            level,
        };
        let (a, b) = (self.a, self.b);
        // SAFETY (every `unsafe` below): the tier's CPU features were detected by `Tier::detect`.
        let bound = match (self.tier, level) {
            (Tier::Portable, 0) => exact_rows(a, b, job),
            (Tier::Portable, _) => bound_rows(a, b, job),
            #[cfg(target_arch = "x86_64")]
            (Tier::Popcnt, 0) => unsafe { exact_popcnt(a, b, job) },
            #[cfg(target_arch = "x86_64")]
            (Tier::Popcnt, _) => unsafe { bound_popcnt(a, b, job) },
            #[cfg(target_arch = "x86_64")]
            (Tier::Avx2, 0) => unsafe { exact_avx2(a, b, job) },
            #[cfg(target_arch = "x86_64")]
            (Tier::Avx2, _) => unsafe { bound_avx2(a, b, job) },
            #[cfg(target_arch = "x86_64")]
            (Tier::Avx512, 0) => unsafe { exact_avx512(a, b, job) },
            #[cfg(target_arch = "x86_64")]
            (Tier::Avx512, _) => unsafe { bound_avx512(a, b, job) },
        };
        Some(bound as f64)
    }
}

/// Generates a kernel compiled with the given CPU features.
macro_rules! with_features {
    ($name:ident, $features:literal, $kernel:ident) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        fn $name(a: &TernaryGrid, b: &TernaryGrid, job: Job) -> i64 {
            $kernel(a, b, job)
        }
    };
}

with_features!(exact_popcnt, "popcnt", exact_rows);
with_features!(exact_avx2, "popcnt,bmi2,avx2", exact_rows);
with_features!(bound_popcnt, "popcnt", bound_rows);
with_features!(bound_avx2, "popcnt,bmi2,avx2", bound_rows);
with_features!(
    exact_avx512,
    "popcnt,bmi2,avx2,avx512f,avx512vl,avx512bw,avx512vpopcntdq",
    exact_rows
);
with_features!(
    bound_avx512,
    "popcnt,bmi2,avx2,avx512f,avx512vl,avx512bw,avx512vpopcntdq",
    bound_rows
);

/// Short-term word column `w` (rows `job.lo..job.hi`) and the two stored word columns holding
/// its cells at column shift `job.c0` (rows shifted by `job.r0`), each as a slice of equal
/// length.
#[inline(always)]
fn columns<'p>(
    a_plane: &'p [u64],
    b_plane: &'p [u64],
    a: &TernaryGrid,
    job: Job,
    w: usize,
) -> (&'p [u64], &'p [u64], &'p [u64]) {
    let n = job.hi - job.lo;
    let q = job.c0.div_euclid(64) as isize;
    let u = (a.words as isize + w as isize + q) as usize;
    let ya = job.lo + PAD;
    let yb = (ya as isize + job.r0 as isize) as usize;
    let col_a = &a_plane[(a.words + w) * a.prows + ya..][..n];
    let col_b0 = &b_plane[u * a.prows + yb..][..n];
    let col_b1 = &b_plane[(u + 1) * a.prows + yb..][..n];
    (col_a, col_b0, col_b1)
}

/// The exact score at shift `(job.r0, job.c0)`: `Σ popcount(K) − 2·popcount(K & (P_A ^ P_B))`.
#[inline(always)]
fn exact_rows(a: &TernaryGrid, b: &TernaryGrid, job: Job) -> i64 {
    let s = job.c0.rem_euclid(64) as u32;
    let mut acc = 0i64;
    for w in a.known_words.0..a.known_words.1 {
        let (pa, pb0, pb1) = columns(&a.base[0], &b.base[0], a, job, w);
        let (na, nb0, nb1) = columns(&a.base[1], &b.base[1], a, job, w);
        let mut agree = 0u32;
        let mut differ = 0u32;
        for i in 0..pa.len() {
            let p_b = funnel(pb0[i], pb1[i], s);
            let n_b = funnel(nb0[i], nb1[i], s);
            let known = (pa[i] | na[i]) & (p_b | n_b);
            agree += known.count_ones();
            differ += (known & (pa[i] ^ p_b)).count_ones();
        }
        acc += i64::from(agree) - 2 * i64::from(differ);
    }
    acc
}

/// The dilation/erosion bound of the set of side `2^level` at `(job.r0, job.c0)`, with
/// `job.level` selecting the stored grid's planes.
#[inline(always)]
fn bound_rows(a: &TernaryGrid, b: &TernaryGrid, job: Job) -> i64 {
    let s = job.c0.rem_euclid(64) as u32;
    let [dp, dn, ep, en] = &b.levels[job.level - 1];
    let mut acc = 0i64;
    for w in a.known_words.0..a.known_words.1 {
        let (pa, dp0, dp1) = columns(&a.base[0], dp, a, job, w);
        let (na, dn0, dn1) = columns(&a.base[1], dn, a, job, w);
        let (_, ep0, ep1) = columns(&a.base[0], ep, a, job, w);
        let (_, en0, en1) = columns(&a.base[1], en, a, job, w);
        let mut plus = 0u32;
        let mut minus = 0u32;
        for i in 0..pa.len() {
            let d_p = funnel(dp0[i], dp1[i], s);
            let d_n = funnel(dn0[i], dn1[i], s);
            let e_p = funnel(ep0[i], ep1[i], s);
            let e_n = funnel(en0[i], en1[i], s);
            plus += ((pa[i] & d_p) | (na[i] & d_n)).count_ones();
            minus += ((pa[i] & e_n) | (na[i] & e_p)).count_ones();
        }
        acc += i64::from(plus) - i64::from(minus);
    }
    acc
}

#[cfg(test)]
mod tests;
