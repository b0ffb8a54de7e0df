//! An upper bound of the Moravec/Blackwell term `log2(1 + a·b)` in `f32`, cheap enough to be
//! computed for eight cells per vector instruction: the branch and bound's bound of a set of
//! shifts sums it over the short-term grid's cells.
//!
//! `log2(u)` is computed from the exponent of `u` and a polynomial of degree 6 in `m − 1` for
//! its mantissa `m ∈ [√½, √2)` (Chebyshev interpolation of `log2(1 + t)` on that interval,
//! error about 2.5·10⁻⁶, without a division). [`LOG2_ERROR`] bounds its error, measured over
//! every mantissa by a test. The product and the sum `1 + a·b` are rounded
//! in `f32`; [`upper_term`] raises `u` by more than their rounding can take away, so the result
//! is never below the term of the exact certainties.

/// Cells of one vector: eight `f32` lanes.
pub(super) const CHUNK: usize = 8;

/// The polynomial's coefficients, from `t⁰` to `t⁶`.
const C: [f32; 7] = [
    -1.695_888_4e-6,
    1.442_709_4,
    -0.721_020_94,
    0.479_587_76,
    -0.369_369_2,
    0.319_914_13,
    -0.196_548_28,
];

/// Largest error of [`log2_approx`] against `log2` for `u ∈ [2⁻²⁴, 2]` (the test checks every
/// mantissa at exponents −1 and 0 and a sample of mantissas at every other exponent).
pub(super) const LOG2_ERROR: f32 = 2e-5;

/// More than the rounding of `1 + a·b` in `f32` from certainties `|a|, |b| ≤ 1` rounded to
/// `f32` (each off by at most 2⁻²⁴ of itself): `|Δ(a·b)| ≤ 3·2⁻²⁴`, plus half an ulp of `u ≤ 2`.
const U_SLACK: f32 = 4e-7;

/// `log2(u)` for a positive normal `u`, to within [`LOG2_ERROR`].
#[inline(always)]
pub(super) fn log2_approx(u: f32) -> f32 {
    let bits = u.to_bits();
    let mut e = ((bits >> 23) & 0xff) as i32 - 127;
    let mut m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    if m > std::f32::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let t = m - 1.0;
    let series = t * (C[1] + t * (C[2] + t * (C[3] + t * (C[4] + t * (C[5] + t * C[6]))))) + C[0];
    e as f32 + series
}

/// An upper bound of `log2(1 + a·b)` for the certainties `a`, `b` (`|a|, |b| ≤ 1`) given
/// rounded to `f32`; 0 when either is 0 (a cell at the prior, whose term is exactly 0).
#[inline(always)]
pub(super) fn upper_term(a: f32, b: f32) -> f32 {
    let x = a * b;
    let bound = log2_approx((1.0 + x) + U_SLACK) + LOG2_ERROR;
    if x != 0.0 { bound } else { 0.0 }
}

/// `Σ upper_term(a[c], b[c])` over `c < n`, with `b` from `high` where `a ≥ 0` and from `low`
/// where `a < 0`: eight lanes, each summed in order, then the lanes in order. Every slice holds
/// at least `n` rounded up to [`CHUNK`] values (past `n` they are not counted).
#[inline(always)]
pub(super) fn row_bound(a: &[f32], high: &[f32], low: &[f32], n: usize) -> f32 {
    let mut lanes = [0f32; CHUNK];
    for c in (0..n).step_by(CHUNK) {
        let (a, high, low) = (&a[c..][..CHUNK], &high[c..][..CHUNK], &low[c..][..CHUNK]);
        for l in 0..CHUNK {
            let b = if a[l] < 0.0 { low[l] } else { high[l] };
            let t = upper_term(a[l], b);
            lanes[l] += if c + l < n { t } else { 0.0 };
        }
    }
    lanes.iter().sum()
}

/// [`row_bound`] with AVX2 intrinsics, bit for bit (the same operations in the same order per
/// lane; tested).
///
/// # Safety
///
/// The CPU must run AVX2; it is meant to be inlined into a function that enables it.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn row_bound_avx2(a: &[f32], high: &[f32], low: &[f32], n: usize) -> f32 {
    use std::arch::x86_64::*;
    let whole = n.next_multiple_of(CHUNK);
    assert!(a.len() >= whole && high.len() >= whole && low.len() >= whole);
    // SAFETY (whole body): AVX2 by the contract above; every load reads eight values at
    // `c + CHUNK ≤ whole ≤ len` (asserted), unaligned; the store writes eight `f32` to `lanes`.
    unsafe {
        let (zero, one) = (_mm256_setzero_ps(), _mm256_set1_ps(1.0));
        let iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        let mut acc = zero;
        for c in (0..n).step_by(CHUNK) {
            let (av, hv, lv) = (
                _mm256_loadu_ps(a.as_ptr().add(c)),
                _mm256_loadu_ps(high.as_ptr().add(c)),
                _mm256_loadu_ps(low.as_ptr().add(c)),
            );
            let negative = _mm256_cmp_ps::<_CMP_LT_OQ>(av, zero);
            let x = _mm256_mul_ps(av, _mm256_blendv_ps(hv, lv, negative));
            let u = _mm256_add_ps(_mm256_add_ps(one, x), _mm256_set1_ps(U_SLACK));
            // log2_approx, lane by lane the same operations.
            let bits = _mm256_castps_si256(u);
            let e = _mm256_sub_epi32(
                _mm256_and_si256(_mm256_srli_epi32::<23>(bits), _mm256_set1_epi32(0xff)),
                _mm256_set1_epi32(127),
            );
            let m = _mm256_castsi256_ps(_mm256_or_si256(
                _mm256_and_si256(bits, _mm256_set1_epi32(0x007f_ffff)),
                _mm256_set1_epi32(0x3f80_0000),
            ));
            let big = _mm256_cmp_ps::<_CMP_GT_OQ>(m, _mm256_set1_ps(std::f32::consts::SQRT_2));
            let m = _mm256_blendv_ps(m, _mm256_mul_ps(m, _mm256_set1_ps(0.5)), big);
            let e = _mm256_sub_epi32(e, _mm256_castps_si256(big));
            let t = _mm256_sub_ps(m, one);
            let mut p = _mm256_mul_ps(t, _mm256_set1_ps(C[6]));
            for &k in C[1..6].iter().rev() {
                p = _mm256_mul_ps(t, _mm256_add_ps(_mm256_set1_ps(k), p));
            }
            let series = _mm256_add_ps(p, _mm256_set1_ps(C[0]));
            let log = _mm256_add_ps(_mm256_cvtepi32_ps(e), series);
            let bound = _mm256_add_ps(log, _mm256_set1_ps(LOG2_ERROR));
            let counted = _mm256_and_ps(
                _mm256_cmp_ps::<_CMP_NEQ_OQ>(x, zero),
                _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32((n - c) as i32), iota)),
            );
            acc = _mm256_add_ps(acc, _mm256_and_ps(bound, counted));
        }
        let mut lanes = [0f32; CHUNK];
        _mm256_storeu_ps(lanes.as_mut_ptr(), acc);
        lanes.iter().sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error_at(u: f32) -> f64 {
        (f64::from(log2_approx(u)) - f64::from(u).log2()).abs()
    }

    #[test]
    fn the_logarithm_is_within_its_error_for_every_mantissa() {
        let mut worst = 0.0f64;
        for exponent in [126u32, 127] {
            for mantissa in 0..1u32 << 23 {
                let u = f32::from_bits(exponent << 23 | mantissa);
                worst = worst.max(error_at(u));
            }
        }
        for exponent in 127 - 24..=128 {
            for mantissa in (0..1u32 << 23).step_by(997) {
                let u = f32::from_bits(exponent << 23 | mantissa);
                if u <= 2.0 {
                    worst = worst.max(error_at(u));
                }
            }
        }
        assert!(worst < f64::from(LOG2_ERROR), "worst error {worst}");
        // The bound is not vacuous: the series is far more accurate than the margin kept.
        assert!(worst < 1e-5, "worst error {worst}");
    }

    #[test]
    fn the_term_bound_is_above_the_exact_term() {
        let clamp = 1.0 - 1e-6;
        let steps = 2000;
        for i in 0..=steps {
            for j in 0..=steps {
                let a = -clamp + 2.0 * clamp * i as f64 / steps as f64;
                let b = -clamp + 2.0 * clamp * j as f64 / steps as f64;
                let exact = if a == 0.0 || b == 0.0 {
                    0.0
                } else {
                    (a * b).ln_1p() * std::f64::consts::LOG2_E
                };
                let bound = f64::from(upper_term(a as f32, b as f32));
                assert!(bound >= exact, "{a} {b}: {bound} < {exact}");
                assert!(
                    bound - exact < 0.01 || exact < -15.0,
                    "{a} {b}: {bound} {exact}"
                );
            }
        }
        assert_eq!(upper_term(0.0, 0.7), 0.0);
        assert_eq!(upper_term(-0.3, 0.0), 0.0);
    }

    #[test]
    fn the_vector_row_bound_equals_the_scalar_one_bit_for_bit() {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            let value = |i: usize, salt: usize| -> f32 {
                match (i * 7919 + salt * 104_729) % 11 {
                    0 => 0.0,
                    1 => -0.0,
                    k => (k as f32 - 6.0) / 5.2 * if i.is_multiple_of(3) { 0.999_999 } else { 0.7 },
                }
            };
            for n in [0, 1, 7, 8, 9, 31, 64, 77] {
                let len = n + 2 * CHUNK;
                let a: Vec<f32> = (0..len).map(|i| value(i, 1)).collect();
                let high: Vec<f32> = (0..len).map(|i| value(i, 2).abs()).collect();
                let low: Vec<f32> = (0..len).map(|i| -value(i, 3).abs()).collect();
                let scalar = row_bound(&a, &high, &low, n);
                // SAFETY: AVX2 was detected above.
                let vector = unsafe { row_bound_avx2(&a, &high, &low, n) };
                assert_eq!(scalar.to_bits(), vector.to_bits(), "n = {n}");
            }
        }
    }
}
