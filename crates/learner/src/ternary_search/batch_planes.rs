//! The planes every batch kernel reads, the portable ones of `batch.rs` and the AVX2 ones of
//! `batch_avx2.rs` alike: the short-term grids' planes interleaved [`LANES`] side by side
//! ([`Interleaved`]), and the stored grid's planes funnel-shifted to one job's shift into a
//! reused buffer ([`exact_stored`], [`bound_stored`]). Both kernel files import this one; it
//! imports neither.

use super::Job;
use crate::fast_ternary::{PAD, TernaryGrid, funnel};

/// Short-term grids matched side by side (one 256-bit vector of `u64` words).
pub(super) const LANES: usize = 4;

/// The interleaved short-term planes of one call, and the lanes `[start, end)` it computes.
#[derive(Clone, Copy)]
pub(super) struct Interleaved<'s> {
    /// The planes, laid out as [`Batch`](super::batch::Batch)'s `planes`.
    pub(super) planes: &'s [u64],
    /// Words per row: the number of grids, rounded up to `LANES`.
    pub(super) lanes: usize,
    /// Rows `[start, end)` holding every grid's confident cells.
    pub(super) rows: (usize, usize),
    /// Data words `[start, end)` holding every grid's confident cells.
    pub(super) words: (usize, usize),
    /// The lanes `[start, end)` computed, whole vectors of them.
    pub(super) picked: (usize, usize),
}

impl<'s> Interleaved<'s> {
    /// Plane `p`'s rows `job.lo..job.hi` of data word `w`, `lanes` words per row.
    #[inline(always)]
    pub(super) fn rows(&self, p: usize, w: usize, job: Job) -> &'s [u64] {
        let (n_rows, n_words) = (self.rows.1 - self.rows.0, self.words.1 - self.words.0);
        let start = ((p * n_words + w - self.words.0) * n_rows + job.lo - self.rows.0) * self.lanes;
        &self.planes[start..][..(job.hi - job.lo) * self.lanes]
    }

    /// The groups of `LANES` grids computed, each as its first lane and its sums.
    #[inline(always)]
    pub(super) fn groups<'t>(
        &self,
        sums: &'t mut [i64],
    ) -> impl Iterator<Item = (usize, &'t mut [i64])> + use<'t> {
        (self.picked.0..self.picked.1)
            .step_by(LANES)
            .zip(sums.chunks_exact_mut(LANES))
    }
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

/// `buf` holding `planes` stretches of `n` words, without clearing what is overwritten anyway.
#[inline(always)]
pub(super) fn stretches(buf: &mut Vec<u64>, planes: usize, n: usize) -> &mut [u64] {
    if buf.len() < planes * n {
        buf.resize(planes * n, 0);
    }
    &mut buf[..planes * n]
}

/// The stored planes of the exact score for word column `w` at `job`'s shift, `[P_B, K_B]`
/// with `K_B = P_B | N_B`, in `buf` (two stretches of the job's rows).
#[inline(always)]
pub(super) fn exact_stored<'b>(
    b: &TernaryGrid,
    job: Job,
    w: usize,
    buf: &'b mut [u64],
) -> [&'b [u64]; 2] {
    let (p_b, k_b) = buf.split_at_mut(job.hi - job.lo);
    shift_stored(&b.base[0], b, job, w, p_b);
    shift_stored(&b.base[1], b, job, w, k_b);
    for (p, k) in p_b.iter().zip(k_b.iter_mut()) {
        *k |= *p;
    }
    [p_b, k_b]
}

/// The stored planes of a set's bound for word column `w` at `job`'s shift and level,
/// `[D(P), D(N), E(P), E(N)]`, in `buf` (four stretches of the job's rows).
#[inline(always)]
pub(super) fn bound_stored<'b>(
    b: &TernaryGrid,
    job: Job,
    w: usize,
    buf: &'b mut [u64],
) -> [&'b [u64]; 4] {
    let n = job.hi - job.lo;
    for (plane, dst) in b.levels[job.level - 1].iter().zip(buf.chunks_exact_mut(n)) {
        shift_stored(plane, b, job, w, dst);
    }
    let (d, e) = buf.split_at(2 * n);
    let (d_p, d_n) = d.split_at(n);
    let (e_p, e_n) = e.split_at(n);
    [d_p, d_n, e_p, e_n]
}
