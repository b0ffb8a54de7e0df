//! The batch kernels written with AVX2 intrinsics: four short-term grids per 256-bit vector, the
//! popcount of every byte by a nibble look-up (`vpshufb`), and the byte counts summed over up to
//! 31 rows before they are widened (`vpsadbw`), which the compiler does not do by itself.
//!
//! They read their inputs from `batch_planes.rs` and compute the same integers as the portable
//! kernels of `batch.rs` (a property test holds every tier equal to the single-pair kernels).

#![cfg(target_arch = "x86_64")]

use super::Job;
use super::batch_planes::{Interleaved, LANES, bound_stored, exact_stored, stretches};
use crate::fast_ternary::TernaryGrid;
use std::arch::x86_64::*;

/// Rows whose byte counts (at most 8 per row) fit a byte: 31 · 8 = 248.
const ROWS_PER_BYTE: usize = 31;

/// The popcount of every byte of `v`.
#[inline]
#[target_feature(enable = "popcnt,bmi2,avx2")]
fn byte_counts(v: __m256i, table: __m256i, low: __m256i) -> __m256i {
    let lo = _mm256_and_si256(v, low);
    let hi = _mm256_and_si256(_mm256_srli_epi16(v, 4), low);
    _mm256_add_epi8(
        _mm256_shuffle_epi8(table, lo),
        _mm256_shuffle_epi8(table, hi),
    )
}

/// The nibble popcount table, twice (one per 128-bit half).
#[inline]
#[target_feature(enable = "popcnt,bmi2,avx2")]
fn nibble_table() -> __m256i {
    _mm256_setr_epi8(
        0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4, 0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3,
        3, 4,
    )
}

/// Four `u64` lanes of `v`.
#[inline]
#[target_feature(enable = "popcnt,bmi2,avx2")]
fn lanes(v: __m256i) -> [u64; LANES] {
    let mut out = [0u64; LANES];
    // SAFETY: `out` holds 32 bytes; the store is unaligned.
    unsafe { _mm256_storeu_si256(out.as_mut_ptr().cast(), v) };
    out
}

/// For each rotation group of `grids.picked`: `Σ_rows popcount(f(row, pa, na))` per lane,
/// with `f` the per-row vector of set bits, summed over rows `0..n`.
#[inline]
#[target_feature(enable = "popcnt,bmi2,avx2")]
fn row_sums<const K: usize>(
    pa: &[u64],
    na: &[u64],
    lanes_per_row: usize,
    g: usize,
    n: usize,
    mut f: impl FnMut(usize, __m256i, __m256i) -> [__m256i; K],
) -> [[u64; LANES]; K] {
    assert!(g + LANES <= lanes_per_row && pa.len() >= n * lanes_per_row && na.len() >= pa.len());
    let (table, low) = (nibble_table(), _mm256_set1_epi8(0x0f));
    let zero = _mm256_setzero_si256();
    let mut totals = [zero; K];
    let mut start = 0;
    while start < n {
        let end = (start + ROWS_PER_BYTE).min(n);
        let mut bytes = [zero; K];
        for row in start..end {
            let at = row * lanes_per_row + g;
            // SAFETY: `at + LANES ≤ n · lanes_per_row ≤ len` (asserted above); unaligned loads.
            let (p, q) = unsafe {
                (
                    _mm256_loadu_si256(pa.as_ptr().add(at).cast()),
                    _mm256_loadu_si256(na.as_ptr().add(at).cast()),
                )
            };
            for (acc, bits) in bytes.iter_mut().zip(f(row, p, q)) {
                *acc = _mm256_add_epi8(*acc, byte_counts(bits, table, low));
            }
        }
        for (total, acc) in totals.iter_mut().zip(bytes) {
            *total = _mm256_add_epi64(*total, _mm256_sad_epu8(acc, zero));
        }
        start = end;
    }
    totals.map(|v| lanes(v))
}

/// [`exact_batch`](super::batch) with AVX2 intrinsics.
#[target_feature(enable = "popcnt,bmi2,avx2")]
pub(super) fn exact_avx2(
    grids: Interleaved<'_>,
    b: &TernaryGrid,
    job: Job,
    buf: &mut Vec<u64>,
    sums: &mut [i64],
) {
    let n = job.hi - job.lo;
    let buf = stretches(buf, 2, n);
    for w in grids.words.0..grids.words.1 {
        let [p_b, k_b] = exact_stored(b, job, w, buf);
        let (pa, na) = (grids.rows(0, w, job), grids.rows(1, w, job));
        for (g, sum) in grids.groups(sums) {
            let [agree, differ] = row_sums(pa, na, grids.lanes, g, n, |row, p, q| {
                let pb = _mm256_set1_epi64x(p_b[row] as i64);
                let kb = _mm256_set1_epi64x(k_b[row] as i64);
                let known = _mm256_and_si256(_mm256_or_si256(p, q), kb);
                [known, _mm256_and_si256(known, _mm256_xor_si256(p, pb))]
            });
            for l in 0..LANES {
                sum[l] += agree[l] as i64 - 2 * differ[l] as i64;
            }
        }
    }
}

/// [`bound_batch`](super::batch) with AVX2 intrinsics.
#[target_feature(enable = "popcnt,bmi2,avx2")]
pub(super) fn bound_avx2(
    grids: Interleaved<'_>,
    b: &TernaryGrid,
    job: Job,
    buf: &mut Vec<u64>,
    sums: &mut [i64],
) {
    let n = job.hi - job.lo;
    let buf = stretches(buf, 4, n);
    for w in grids.words.0..grids.words.1 {
        let [d_p, d_n, e_p, e_n] = bound_stored(b, job, w, buf);
        let (pa, na) = (grids.rows(0, w, job), grids.rows(1, w, job));
        for (g, sum) in grids.groups(sums) {
            let [plus, minus] = row_sums(pa, na, grids.lanes, g, n, |row, p, q| {
                let dp = _mm256_set1_epi64x(d_p[row] as i64);
                let dn = _mm256_set1_epi64x(d_n[row] as i64);
                let ep = _mm256_set1_epi64x(e_p[row] as i64);
                let en = _mm256_set1_epi64x(e_n[row] as i64);
                [
                    _mm256_or_si256(_mm256_and_si256(p, dp), _mm256_and_si256(q, dn)),
                    _mm256_or_si256(_mm256_and_si256(p, en), _mm256_and_si256(q, ep)),
                ]
            });
            for l in 0..LANES {
                sum[l] += plus[l] as i64 - minus[l] as i64;
            }
        }
    }
}
