//! An upper bound of the Moravec/Blackwell term `log2(1 + a·b)` in `f32`, cheap enough to be
//! computed for eight cells per vector instruction: the branch and bound's bound of a set of
//! shifts sums it over the short-term grid's cells.
//!
//! `log2(u)` is bounded from above by the exponent of `u` plus a tangent of `log2` at the
//! midpoint of one of eight equal pieces of the mantissa's range `[1, 2)`, chosen by its top
//! three bits. `log2` is concave, so each tangent lies above it everywhere; the bound is at most
//! [`TERM_OVER`] above the term (2.8·10⁻³ from the tangents, the rest from rounding), which
//! prunes as well as the exact logarithm would (the branch and bound visits the same sets to
//! within a few per pair) at half the instructions. The product and the sum `1 + a·b` are
//! rounded in `f32`; [`upper_term`] raises `u` by more than their rounding can take away, so the
//! result is never below the term of the exact certainties.

/// Cells of one vector: eight `f32` lanes.
pub(super) const CHUNK: usize = 8;

/// Above the rounding of the tangents' coefficients to `f32` and of the three `f32` operations
/// of [`log2_upper`] (together below 2·10⁻⁶ for `u ≥ 2⁻²⁴`).
const TANGENT_SLACK: f32 = 1e-5;

/// Piece `k` covers mantissas `m ∈ [1 + k/8, 1 + (k + 1)/8)`; its tangent of `log2` at the
/// midpoint `m_k` is `ALPHA[k] + BETA[k]·m`, with `BETA[k] = 1/(m_k·ln 2)` and
/// `ALPHA[k] = log2(m_k) − BETA[k]·m_k` (raised by [`TANGENT_SLACK`]; a test recomputes them).
const ALPHA: [f32; 8] = [
    -1.355_232_2 + TANGENT_SLACK,
    -1.194_767_5 + TANGENT_SLACK,
    -1.050_377_6 + TANGENT_SLACK,
    -0.919_133_07 + TANGENT_SLACK,
    -0.798_838_85 + TANGENT_SLACK,
    -0.687_807_56 + TANGENT_SLACK,
    -0.584_714_06 + TANGENT_SLACK,
    -0.488_498_72 + TANGENT_SLACK,
];
const BETA: [f32; 8] = [
    1.357_830_6,
    1.214_901_1,
    1.099_196_2,
    1.003_614,
    0.923_324_8,
    0.854_930_4,
    0.795_969_67,
    0.744_616_8,
];

/// The most [`upper_term`] can exceed `log2(1 + |a|)` by, for any certainties `|a|, |b| ≤ 1`
/// (and the most it exceeds the term itself by where `1 + a·b ≥ 1`): the tangents' 2.83·10⁻³ at
/// the ends of a piece, plus the slacks. The search's early exit counts it for every cell not
/// yet summed.
pub(super) const TERM_OVER: f64 = 3e-3;

/// `1 + U_SLACK` (`1 + 3·2⁻²³`): adding it to `a·b` gives `u` above `1 + a·b` of the exact
/// certainties, whatever the rounding of `a`, `b` to `f32` (each off by at most 2⁻²⁴ of itself:
/// `|Δ(a·b)| ≤ 3·2⁻²⁴`) and of the sum (half an ulp of `u < 2`, 2⁻²⁴) take away.
const ONE_UP: f32 = 1.0 + 3.0 * f32::EPSILON;

/// An upper bound of `log2(u)` for a positive normal `u`, at most [`TERM_OVER`] above it.
#[inline(always)]
pub(super) fn log2_upper(u: f32) -> f32 {
    let bits = u.to_bits();
    let e = ((bits >> 23) as i32 - 127) as f32;
    let m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    let k = ((bits >> 20) & 7) as usize;
    e + (ALPHA[k] + BETA[k] * m)
}

/// An upper bound of `log2(1 + a·b)` for the certainties `a`, `b` (`|a|, |b| ≤ 1`) given
/// rounded to `f32`, with `b` the larger of the two stored candidates `high ≥ low` for `a ≥ 0`
/// and the smaller for `a < 0` (`a·b` is then the larger product); 0 when `a·b` is 0 (a cell at
/// the prior, whose term is exactly 0).
#[inline(always)]
pub(super) fn upper_term(a: f32, high: f32, low: f32) -> f32 {
    let x = (a * high).max(a * low);
    let bound = log2_upper(x + ONE_UP);
    if x != 0.0 { bound } else { 0.0 }
}

/// Lane `l` of the result is `Σ upper_term(a[c], high[c], low[c])` over the `c ≡ l (mod 8)`
/// below `n` rounded up to [`CHUNK`], summed in order (the caller adds the lanes). The caller
/// makes the cells from `n` to that multiple count 0 (`a` or both stored values 0 there).
#[inline(always)]
pub(super) fn row_bound(a: &[f32], high: &[f32], low: &[f32], n: usize) -> [f32; CHUNK] {
    let mut lanes = [0f32; CHUNK];
    for c in (0..n).step_by(CHUNK) {
        let (a, high, low) = (&a[c..][..CHUNK], &high[c..][..CHUNK], &low[c..][..CHUNK]);
        for l in 0..CHUNK {
            lanes[l] += upper_term(a[l], high[l], low[l]);
        }
    }
    lanes
}

/// [`row_bound`] with AVX2 intrinsics, bit for bit (the same operations in the same order per
/// lane; tested).
///
/// # Safety
///
/// The CPU must run AVX2; it is meant to be inlined into a function that enables it.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn row_bound_avx2(
    a: &[f32],
    high: &[f32],
    low: &[f32],
    n: usize,
) -> [f32; CHUNK] {
    use std::arch::x86_64::*;
    let whole = n.next_multiple_of(CHUNK);
    assert!(a.len() >= whole && high.len() >= whole && low.len() >= whole);
    // SAFETY (whole body): AVX2 by the contract above; every load reads eight values at
    // `c + CHUNK ≤ whole ≤ len` (asserted), unaligned; the store writes eight `f32` to `lanes`.
    unsafe {
        let zero = _mm256_setzero_ps();
        let (alpha, beta) = (
            _mm256_loadu_ps(ALPHA.as_ptr()),
            _mm256_loadu_ps(BETA.as_ptr()),
        );
        let mut acc = zero;
        for c in (0..n).step_by(CHUNK) {
            let av = _mm256_loadu_ps(a.as_ptr().add(c));
            let x = _mm256_max_ps(
                _mm256_mul_ps(av, _mm256_loadu_ps(high.as_ptr().add(c))),
                _mm256_mul_ps(av, _mm256_loadu_ps(low.as_ptr().add(c))),
            );
            let bits = _mm256_castps_si256(_mm256_add_ps(x, _mm256_set1_ps(ONE_UP)));
            // log2_upper, lane by lane the same operations (the permutes read the low three
            // bits of each index, the exponent of a positive `u` needs no mask).
            let e = _mm256_cvtepi32_ps(_mm256_sub_epi32(
                _mm256_srli_epi32::<23>(bits),
                _mm256_set1_epi32(127),
            ));
            let m = _mm256_castsi256_ps(_mm256_or_si256(
                _mm256_and_si256(bits, _mm256_set1_epi32(0x007f_ffff)),
                _mm256_set1_epi32(0x3f80_0000),
            ));
            let k = _mm256_srli_epi32::<20>(bits);
            let tangent = _mm256_add_ps(
                _mm256_permutevar8x32_ps(alpha, k),
                _mm256_mul_ps(_mm256_permutevar8x32_ps(beta, k), m),
            );
            let bound = _mm256_add_ps(e, tangent);
            let counted = _mm256_cmp_ps::<_CMP_NEQ_OQ>(x, zero);
            acc = _mm256_add_ps(acc, _mm256_and_ps(bound, counted));
        }
        let mut lanes = [0f32; CHUNK];
        _mm256_storeu_ps(lanes.as_mut_ptr(), acc);
        lanes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// How far `log2_upper(u)` lies above `log2(u)` (negative if below).
    fn excess_at(u: f32) -> f64 {
        f64::from(log2_upper(u)) - f64::from(u).log2()
    }

    #[test]
    fn the_tangents_are_those_of_the_midpoints() {
        for k in 0..8 {
            let m = 1.0 + (k as f64 + 0.5) / 8.0;
            let beta = 1.0 / (m * std::f64::consts::LN_2);
            let alpha = m.log2() - beta * m;
            assert!((f64::from(BETA[k]) - beta).abs() < 1e-7, "{k}");
            let raised = f64::from(ALPHA[k]) - f64::from(TANGENT_SLACK);
            assert!((raised - alpha).abs() < 1e-6, "{k}");
        }
    }

    #[test]
    fn the_logarithm_bound_is_above_and_near_it_for_every_mantissa() {
        let (mut lowest, mut highest) = (f64::INFINITY, 0.0f64);
        let mut check = |u: f32| {
            let excess = excess_at(u);
            lowest = lowest.min(excess);
            highest = highest.max(excess);
        };
        for exponent in [126u32, 127] {
            for mantissa in 0..1u32 << 23 {
                check(f32::from_bits(exponent << 23 | mantissa));
            }
        }
        for exponent in 127 - 24..=128 {
            for mantissa in (0..1u32 << 23).step_by(997) {
                let u = f32::from_bits(exponent << 23 | mantissa);
                if u <= 2.0 {
                    check(u);
                }
            }
        }
        assert!(lowest > 0.0, "below log2 by {lowest}");
        assert!(highest < 2.9e-3, "above log2 by {highest}");
        // The slack is not vacuous: somewhere the bound is within it of the logarithm.
        assert!(lowest < 2.0 * f64::from(TANGENT_SLACK), "{lowest}");
    }

    #[test]
    fn the_term_bound_is_above_the_exact_term_and_below_its_share() {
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
                let (a32, b32) = (a as f32, b as f32);
                let bound = f64::from(upper_term(a32, b32, b32));
                assert!(bound >= exact, "{a} {b}: {bound} < {exact}");
                assert!(
                    bound - exact < TERM_OVER || exact < -15.0,
                    "{a} {b}: {bound} {exact}"
                );
                let share = a.abs().ln_1p() * std::f64::consts::LOG2_E;
                assert!(bound <= share + TERM_OVER, "{a} {b}: {bound} > {share}");
                // Of two stored candidates, the one that makes the larger product counts.
                let other = -b32 * 0.5;
                let (high, low) = (b32.max(other), b32.min(other));
                let want = if a32 < 0.0 { low } else { high };
                assert_eq!(
                    upper_term(a32, high, low).to_bits(),
                    upper_term(a32, want, want).to_bits()
                );
            }
        }
        assert_eq!(upper_term(0.0, 0.7, -0.2), 0.0);
        assert_eq!(upper_term(-0.3, 0.0, 0.0), 0.0);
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
                assert_eq!(
                    scalar.map(f32::to_bits),
                    vector.map(f32::to_bits),
                    "n = {n}"
                );
            }
        }
    }
}
