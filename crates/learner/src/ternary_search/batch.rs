//! One set of shifts bounded (or one shift scored) for many short-term grids against the same
//! stored grid at once: the rotations of one short-term grid in the search over rotations.
//!
//! The single-pair kernels of `ternary_search.rs` funnel-shift the stored grid's planes to the
//! set's column shift for every call; here they are shifted once into a buffer and every
//! short-term grid is matched against the buffer, so a rotation costs the popcounts alone. The
//! sums are the same integers as the single-pair kernels' (rows and words where a short-term
//! grid has no confident cell add zero), so every bound and score is exactly theirs; a property
//! test holds them equal.

use super::{Job, Tier, check_pair, row_range, window_shifts};
use crate::error::LearnerError;
use crate::fast_ternary::{PAD, TernaryGrid, funnel};
use crate::registration::RegistrationWindow;

/// Many short-term grids (the rotations of one) against one stored grid, scored a set of shifts
/// at a time.
#[derive(Debug)]
pub(crate) struct Batch<'a> {
    shorts: Vec<&'a TernaryGrid>,
    stored: &'a TernaryGrid,
    /// The kernel variant (the tests set each in turn).
    pub(super) tier: Tier,
    /// The window's row and column shifts, inclusive.
    rows: (i32, i32),
    cols: (i32, i32),
    /// The stored planes funnel-shifted to one column shift, plane-major over rows.
    shifted: Vec<u64>,
    /// The results of the last call.
    out: Vec<i64>,
}

impl<'a> Batch<'a> {
    /// The short-term grids `shorts` against `stored` over `window`.
    ///
    /// Errors when a pair differs in geometry or threshold.
    pub(crate) fn new(
        shorts: Vec<&'a TernaryGrid>,
        stored: &'a TernaryGrid,
        window: RegistrationWindow,
    ) -> Result<Self, LearnerError> {
        for a in &shorts {
            check_pair(a, stored)?;
        }
        let (rows, cols) = window_shifts(stored, window);
        Ok(Self {
            shorts,
            stored,
            tier: Tier::detect(),
            rows,
            cols,
            shifted: Vec::new(),
            out: Vec::new(),
        })
    }

    /// The window's row and column shifts, inclusive.
    pub(crate) fn window(&self) -> ((i32, i32), (i32, i32)) {
        (self.rows, self.cols)
    }

    /// For the set of side `2^level` at `(r0, c0)` and every short-term grid `k` of `picked`:
    /// its bound, or for `level == 0` its exact score, as the single-pair
    /// [`SetBound::bound`](crate::shift_tree::SetBound) computes it after the cheap line
    /// bounds. One per picked grid, in order.
    pub(crate) fn run(&mut self, picked: &[usize], r0: i32, c0: i32, level: usize) -> &[i64] {
        self.out.clear();
        self.out.resize(picked.len(), 0);
        let side = 1i32 << level;
        // The hull of the grids' row and word ranges; outside its own, a grid adds zero.
        let hull = |ranges: &mut dyn Iterator<Item = (usize, usize)>| {
            ranges
                .filter(|(lo, hi)| lo < hi)
                .fold(None, |acc: Option<(usize, usize)>, (lo, hi)| {
                    Some(acc.map_or((lo, hi), |(l, h)| (l.min(lo), h.max(hi))))
                })
        };
        let (shorts, b) = (&self.shorts, self.stored);
        let rows = hull(&mut picked.iter().map(|&k| row_range(shorts[k], b, r0, side)));
        let words = hull(&mut picked.iter().map(|&k| shorts[k].known_words));
        let (Some((lo, hi)), Some(words)) = (rows, words) else {
            return &self.out;
        };
        let job = Job {
            lo,
            hi,
            r0,
            c0,
            level,
        };
        let grids = Grids { shorts, picked };
        let (buf, out) = (&mut self.shifted, &mut self.out[..]);
        // SAFETY (every `unsafe` below): the tier's CPU features were detected by `Tier::detect`.
        match (self.tier, level) {
            (Tier::Portable, 0) => exact_batch(grids, b, job, words, buf, out),
            (Tier::Portable, _) => bound_batch(grids, b, job, words, buf, out),
            #[cfg(target_arch = "x86_64")]
            (Tier::Popcnt, 0) => unsafe { exact_popcnt(grids, b, job, words, buf, out) },
            #[cfg(target_arch = "x86_64")]
            (Tier::Popcnt, _) => unsafe { bound_popcnt(grids, b, job, words, buf, out) },
            #[cfg(target_arch = "x86_64")]
            (Tier::Avx2 | Tier::Avx512, 0) => unsafe { exact_avx2(grids, b, job, words, buf, out) },
            #[cfg(target_arch = "x86_64")]
            (Tier::Avx2 | Tier::Avx512, _) => unsafe { bound_avx2(grids, b, job, words, buf, out) },
        }
        &self.out
    }
}

/// The short-term grids of one call: `shorts[k]`, `k` in `picked`.
#[derive(Clone, Copy)]
struct Grids<'s, 'a> {
    shorts: &'s [&'a TernaryGrid],
    picked: &'s [usize],
}

/// Generates a batch kernel compiled with the given CPU features.
macro_rules! with_features {
    ($name:ident, $features:literal, $kernel:ident) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        fn $name(
            grids: Grids<'_, '_>,
            b: &TernaryGrid,
            job: Job,
            words: (usize, usize),
            buf: &mut Vec<u64>,
            out: &mut [i64],
        ) {
            $kernel(grids, b, job, words, buf, out)
        }
    };
}

with_features!(exact_popcnt, "popcnt", exact_batch);
with_features!(exact_avx2, "popcnt,bmi2,avx2", exact_batch);
with_features!(bound_popcnt, "popcnt", bound_batch);
with_features!(bound_avx2, "popcnt,bmi2,avx2", bound_batch);

/// Short-term word column `w` of `plane`, rows `job.lo..job.hi`.
#[inline(always)]
fn short_column<'p>(plane: &'p [u64], a: &TernaryGrid, job: Job, w: usize) -> &'p [u64] {
    &plane[(a.words + w) * a.prows + job.lo + PAD..][..job.hi - job.lo]
}

/// Stored plane `plane` funnel-shifted to `job`'s shift: the word holding each short-term
/// cell's partner, for word column `w`, rows `job.lo..job.hi`, written to `dst`.
#[inline(always)]
fn shift_stored(plane: &[u64], geometry: &TernaryGrid, job: Job, w: usize, dst: &mut [u64]) {
    let n = job.hi - job.lo;
    let s = job.c0.rem_euclid(64) as u32;
    let q = job.c0.div_euclid(64) as isize;
    let u = (geometry.words as isize + w as isize + q) as usize;
    let yb = (job.lo as isize + PAD as isize + job.r0 as isize) as usize;
    let b0 = &plane[u * geometry.prows + yb..][..n];
    let b1 = &plane[(u + 1) * geometry.prows + yb..][..n];
    for ((d, &x), &y) in dst[..n].iter_mut().zip(b0).zip(b1) {
        *d = funnel(x, y, s);
    }
}

/// The exact scores at shift `(job.r0, job.c0)`:
/// `Σ popcount(K) − 2·popcount(K & (P_A ^ P_B))` per grid.
#[inline(always)]
fn exact_batch(
    grids: Grids<'_, '_>,
    b: &TernaryGrid,
    job: Job,
    words: (usize, usize),
    buf: &mut Vec<u64>,
    out: &mut [i64],
) {
    let n = job.hi - job.lo;
    buf.clear();
    buf.resize(3 * n, 0);
    for w in words.0..words.1 {
        let (p_b, rest) = buf.split_at_mut(n);
        let (n_b, _) = rest.split_at_mut(n);
        shift_stored(&b.base[0], b, job, w, p_b);
        shift_stored(&b.base[1], b, job, w, n_b);
        for (p, k) in p_b.iter().zip(n_b.iter_mut()) {
            *k |= *p;
        }
        let (p_b, k_b) = (&*p_b, &*n_b);
        for (&k, acc) in grids.picked.iter().zip(out.iter_mut()) {
            let a = grids.shorts[k];
            let pa = short_column(&a.base[0], a, job, w);
            let na = short_column(&a.base[1], a, job, w);
            let mut agree = 0u64;
            let mut differ = 0u64;
            for i in 0..n {
                let known = (pa[i] | na[i]) & k_b[i];
                agree += u64::from(known.count_ones());
                differ += u64::from((known & (pa[i] ^ p_b[i])).count_ones());
            }
            *acc += agree as i64 - 2 * differ as i64;
        }
    }
}

/// The dilation/erosion bounds of the set of side `2^job.level` at `(job.r0, job.c0)` per grid.
#[inline(always)]
fn bound_batch(
    grids: Grids<'_, '_>,
    b: &TernaryGrid,
    job: Job,
    words: (usize, usize),
    buf: &mut Vec<u64>,
    out: &mut [i64],
) {
    let n = job.hi - job.lo;
    let planes = &b.levels[job.level - 1];
    buf.clear();
    buf.resize(4 * n, 0);
    for w in words.0..words.1 {
        for (plane, dst) in planes.iter().zip(buf.chunks_exact_mut(n)) {
            shift_stored(plane, b, job, w, dst);
        }
        let mut shifted = buf.chunks_exact(n);
        let mut next = || shifted.next().unwrap_or_default();
        let (d_p, d_n, e_p, e_n) = (next(), next(), next(), next());
        for (&k, acc) in grids.picked.iter().zip(out.iter_mut()) {
            let a = grids.shorts[k];
            let pa = short_column(&a.base[0], a, job, w);
            let na = short_column(&a.base[1], a, job, w);
            let mut plus = 0u64;
            let mut minus = 0u64;
            for i in 0..n {
                plus += u64::from(((pa[i] & d_p[i]) | (na[i] & d_n[i])).count_ones());
                minus += u64::from(((pa[i] & e_n[i]) | (na[i] & e_p[i])).count_ones());
            }
            *acc += plus as i64 - minus as i64;
        }
    }
}
