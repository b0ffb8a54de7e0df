//! One set of shifts bounded (or one shift scored) for many short-term grids against the same
//! stored grid at once: the rotations of one short-term grid in the search over rotations.
//!
//! The single-pair kernels of `ternary_search.rs` funnel-shift the stored grid's planes to the
//! set's column shift for every call; here they are shifted once into a buffer and every
//! short-term grid is matched against the buffer. The short-term grids' planes are copied once
//! per batch into one interleaved array, `LANES` grids side by side for each row, so that one
//! pass over the rows matches four grids with one vector instruction, every grid's sums stay in
//! registers, and a call costs no per-grid setup. The sums are the same integers as the
//! single-pair kernels' (rows and words where a short-term grid has no confident cell add zero),
//! so every bound and score is exactly theirs; a property test holds them equal.

use super::batch_planes::{Interleaved, LANES, bound_stored, exact_stored, stretches};
use super::{Job, Tier, check_pair, rows_meeting, window_shifts};
use crate::error::LearnerError;
use crate::fast_ternary::{PAD, TernaryGrid};
use crate::registration::RegistrationWindow;

/// Many short-term grids (the rotations of one) against one stored grid, scored a set of shifts
/// at a time.
#[derive(Debug)]
pub(crate) struct Batch<'a> {
    stored: &'a TernaryGrid,
    /// The kernel variant (the tests set each in turn).
    pub(super) tier: Tier,
    /// The window's row and column shifts, inclusive.
    rows: (i32, i32),
    cols: (i32, i32),
    /// Rows `[start, end)` and data words `[start, end)` holding every short-term grid's
    /// confident cells.
    known_rows: (usize, usize),
    known_words: (usize, usize),
    /// The number of short-term grids, rounded up to `LANES`.
    lanes: usize,
    /// The short-term grids' base planes `[P, N]`, interleaved: word `w` of row `y` of grid `j`
    /// of plane `p` at `((p·W + w − w₀)·R + y − y₀)·lanes + j`, with `W`, `R` the known words
    /// and rows and `w₀`, `y₀` their first; grids past the last are zero.
    planes: Vec<u64>,
    /// The stored planes funnel-shifted to one column shift, plane-major over rows.
    shifted: Vec<u64>,
    /// Per grid of the lanes searched: the sum so far.
    sums: Vec<i64>,
}

/// Rows `[start, end)` covering every range of `ranges` that is not empty (`(0, 0)` if none).
fn hull(ranges: impl Iterator<Item = (usize, usize)>) -> (usize, usize) {
    ranges
        .filter(|(lo, hi)| lo < hi)
        .reduce(|(l, h), (lo, hi)| (l.min(lo), h.max(hi)))
        .unwrap_or((0, 0))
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
        let known_rows = hull(shorts.iter().map(|a| a.known_rows));
        let known_words = hull(shorts.iter().map(|a| a.known_words));
        let lanes = shorts.len().div_ceil(LANES) * LANES;
        let (n_rows, n_words) = (known_rows.1 - known_rows.0, known_words.1 - known_words.0);
        let mut planes = vec![0u64; 2 * n_words * n_rows * lanes];
        for (j, a) in shorts.iter().enumerate() {
            for (p, plane) in a.base.iter().enumerate() {
                for w in 0..n_words {
                    let column = &plane[(a.words + known_words.0 + w) * a.prows + PAD..];
                    for y in 0..n_rows {
                        planes[((p * n_words + w) * n_rows + y) * lanes + j] =
                            column[known_rows.0 + y];
                    }
                }
            }
        }
        Ok(Self {
            stored,
            tier: Tier::detect(),
            rows,
            cols,
            known_rows,
            known_words,
            lanes,
            planes,
            shifted: Vec::new(),
            sums: Vec::new(),
        })
    }

    /// The window's row and column shifts, inclusive.
    pub(crate) fn window(&self) -> ((i32, i32), (i32, i32)) {
        (self.rows, self.cols)
    }

    /// For the set of side `2^level` at `(r0, c0)` and every short-term grid `k` of `picked`:
    /// its bound, or for `level == 0` its exact score, as the single-pair
    /// [`SetBound::bound`](crate::shift_tree::SetBound) computes it after the cheap line
    /// bounds; [`Sums::get`] gives grid `k`'s.
    pub(crate) fn run(&mut self, picked: &[usize], r0: i32, c0: i32, level: usize) -> Sums<'_> {
        let (Some(&first), Some(&last)) = (picked.iter().min(), picked.iter().max()) else {
            return Sums {
                first: 0,
                sums: &[],
            };
        };
        // The lanes of the picked grids, whole vectors of them.
        let lanes = (first / LANES * LANES, (last / LANES + 1) * LANES);
        self.sums.clear();
        self.sums.resize(lanes.1 - lanes.0, 0);
        let b = self.stored;
        let (lo, hi) = rows_meeting(self.known_rows, b, r0, 1 << level);
        if lo < hi && self.known_words.0 < self.known_words.1 {
            let job = Job {
                lo,
                hi,
                r0,
                c0,
                level,
            };
            let grids = Interleaved {
                planes: &self.planes,
                lanes: self.lanes,
                rows: self.known_rows,
                words: self.known_words,
                picked: lanes,
            };
            let (buf, sums) = (&mut self.shifted, &mut self.sums[..]);
            // SAFETY (every `unsafe` below): the tier's CPU features were detected by
            // `Tier::detect`.
            match (self.tier, level) {
                (Tier::Portable, 0) => exact_batch(grids, b, job, buf, sums),
                (Tier::Portable, _) => bound_batch(grids, b, job, buf, sums),
                #[cfg(target_arch = "x86_64")]
                (Tier::Popcnt, 0) => unsafe { exact_popcnt(grids, b, job, buf, sums) },
                #[cfg(target_arch = "x86_64")]
                (Tier::Popcnt, _) => unsafe { bound_popcnt(grids, b, job, buf, sums) },
                #[cfg(target_arch = "x86_64")]
                (Tier::Avx2 | Tier::Avx512, 0) => unsafe {
                    super::batch_avx2::exact_avx2(grids, b, job, buf, sums)
                },
                #[cfg(target_arch = "x86_64")]
                (Tier::Avx2 | Tier::Avx512, _) => unsafe {
                    super::batch_avx2::bound_avx2(grids, b, job, buf, sums)
                },
            }
        }
        Sums {
            first: lanes.0,
            sums: &self.sums,
        }
    }
}

/// The results of one [`Batch::run`]: a bound (or score) per short-term grid picked.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sums<'s> {
    /// The first grid of `sums`.
    first: usize,
    sums: &'s [i64],
}

impl Sums<'_> {
    /// Grid `k`'s bound or score (`k` one of the grids picked).
    #[inline]
    pub(crate) fn get(&self, k: usize) -> i64 {
        self.sums[k - self.first]
    }
}

/// Generates a batch kernel compiled with the given CPU features.
macro_rules! with_features {
    ($name:ident, $features:literal, $kernel:ident) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        fn $name(
            grids: Interleaved<'_>,
            b: &TernaryGrid,
            job: Job,
            buf: &mut Vec<u64>,
            sums: &mut [i64],
        ) {
            $kernel(grids, b, job, buf, sums)
        }
    };
}

with_features!(exact_popcnt, "popcnt", exact_batch);
with_features!(bound_popcnt, "popcnt", bound_batch);

/// The exact scores at shift `(job.r0, job.c0)`:
/// `Σ popcount(K) − 2·popcount(K & (P_A ^ P_B))` per grid.
#[inline(always)]
fn exact_batch(
    grids: Interleaved<'_>,
    b: &TernaryGrid,
    job: Job,
    buf: &mut Vec<u64>,
    sums: &mut [i64],
) {
    let lanes = grids.lanes;
    let buf = stretches(buf, 2, job.hi - job.lo);
    for w in grids.words.0..grids.words.1 {
        let [p_b, k_b] = exact_stored(b, job, w, buf);
        let (pa, na) = (grids.rows(0, w, job), grids.rows(1, w, job));
        for (g, sum) in grids.groups(sums) {
            let mut agree = [0u64; LANES];
            let mut differ = [0u64; LANES];
            let rows = pa.chunks_exact(lanes).zip(na.chunks_exact(lanes));
            for ((pa, na), (&p_b, &k_b)) in rows.zip(p_b.iter().zip(k_b.iter())) {
                let (pa, na) = (&pa[g..g + LANES], &na[g..g + LANES]);
                for l in 0..LANES {
                    let known = (pa[l] | na[l]) & k_b;
                    agree[l] += u64::from(known.count_ones());
                    differ[l] += u64::from((known & (pa[l] ^ p_b)).count_ones());
                }
            }
            for l in 0..LANES {
                sum[l] += agree[l] as i64 - 2 * differ[l] as i64;
            }
        }
    }
}

/// The dilation/erosion bounds of the set of side `2^job.level` at `(job.r0, job.c0)` per grid.
#[inline(always)]
fn bound_batch(
    grids: Interleaved<'_>,
    b: &TernaryGrid,
    job: Job,
    buf: &mut Vec<u64>,
    sums: &mut [i64],
) {
    let lanes = grids.lanes;
    let buf = stretches(buf, 4, job.hi - job.lo);
    for w in grids.words.0..grids.words.1 {
        let [d_p, d_n, e_p, e_n] = bound_stored(b, job, w, buf);
        let (pa, na) = (grids.rows(0, w, job), grids.rows(1, w, job));
        for (g, sum) in grids.groups(sums) {
            let mut plus = [0u64; LANES];
            let mut minus = [0u64; LANES];
            let rows = pa.chunks_exact(lanes).zip(na.chunks_exact(lanes));
            let stored = d_p.iter().zip(d_n).zip(e_p.iter().zip(e_n));
            for ((pa, na), ((&d_p, &d_n), (&e_p, &e_n))) in rows.zip(stored) {
                let (pa, na) = (&pa[g..g + LANES], &na[g..g + LANES]);
                for l in 0..LANES {
                    plus[l] += u64::from(((pa[l] & d_p) | (na[l] & d_n)).count_ones());
                    minus[l] += u64::from(((pa[l] & e_n) | (na[l] & e_p)).count_ones());
                }
            }
            for l in 0..LANES {
                sum[l] += plus[l] as i64 - minus[l] as i64;
            }
        }
    }
}
