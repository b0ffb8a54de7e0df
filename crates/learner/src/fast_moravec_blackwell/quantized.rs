//! The spectra of the spectral bound, stored in 16-bit block floating point: per group of
//! [`GROUP`] frequencies and component, one `f32` scale and sixteen `i16` (the real and the
//! imaginary parts). A pair reads half the bytes of `f32` spectra, which is what its time is
//! spent on (the score matrix of a dataset does not fit in the cache).
//!
//! The products are exact: `Re(conj(U)·V) = u_r·v_r + u_i·v_i` and `Im = u_r·v_i − u_i·v_r` of
//! two `i16` pairs are integers below `2³¹`; each is scaled once in `f64` and summed over the
//! components. The quantization's error is bounded by norms kept per grid: with `U = Q + δ`,
//! `|Σ_ω conj(U)V − conj(Q_U)Q_V| ≤ ‖δ_U‖·‖V‖ + ‖U‖·‖δ_V‖ + ‖δ_U‖·‖δ_V‖` (Cauchy–Schwarz over
//! the frequencies), and the inverse transform of `P_r·P_c` points divides it by `P_r·P_c`
//! after doubling it for the mirrored half of the spectrum that a real signal leaves implicit.

use super::components::COMPONENTS;
use rustfft::num_complex::Complex;

/// Frequencies sharing a scale.
pub(super) const GROUP: usize = 8;

/// The largest magnitude of a stored value (symmetric, so that no negation overflows).
const LEVELS: f64 = 32767.0;

/// All components' spectra in one role, quantized.
#[derive(Debug, Clone)]
pub(super) struct Quantized {
    /// Group `g`, component `k`, frequency `i` of the group: real part at
    /// `(g·COMPONENTS + k)·2·GROUP + 2i`, imaginary part next to it (zero past the last
    /// frequency).
    values: Vec<i16>,
    /// The scale of group `g`, component `k`, at `g·COMPONENTS + k`.
    scales: Vec<f32>,
    /// Per component, `‖U_k‖₂` of the spectrum before quantization and `‖δ_k‖₂` of its error.
    norms: [f64; COMPONENTS],
    errors: [f64; COMPONENTS],
}

impl Quantized {
    /// Quantizes the spectra of the components (each `len` frequencies).
    pub fn new(spectra: &[Vec<Complex<f64>>], len: usize) -> Self {
        assert_eq!(spectra.len(), COMPONENTS);
        let groups = len.div_ceil(GROUP);
        let mut values = vec![0i16; groups * COMPONENTS * 2 * GROUP];
        let mut scales = vec![0f32; groups * COMPONENTS];
        let (mut norms, mut errors) = ([0.0; COMPONENTS], [0.0; COMPONENTS]);
        for (k, spectrum) in spectra.iter().enumerate() {
            let (mut norm, mut error) = (0.0, 0.0);
            for (g, group) in spectrum.chunks(GROUP).enumerate() {
                let top = group
                    .iter()
                    .fold(0.0f64, |m, z| m.max(z.re.abs()).max(z.im.abs()));
                let scale = (top / LEVELS) as f32;
                scales[g * COMPONENTS + k] = scale;
                let s = f64::from(scale);
                let inverse = if scale == 0.0 { 0.0 } else { 1.0 / s };
                let out = &mut values[(g * COMPONENTS + k) * 2 * GROUP..][..2 * GROUP];
                let (mut group_norm, mut group_error) = (0.0, 0.0);
                for (z, pair) in group.iter().zip(out.chunks_exact_mut(2)) {
                    let (re, im) = (quantize(z.re * inverse), quantize(z.im * inverse));
                    pair[0] = re;
                    pair[1] = im;
                    let (dr, di) = (z.re - f64::from(re) * s, z.im - f64::from(im) * s);
                    group_norm += z.norm_sqr();
                    group_error += dr * dr + di * di;
                }
                norm += group_norm;
                error += group_error;
            }
            norms[k] = norm.sqrt();
            errors[k] = error.sqrt();
        }
        Self {
            values,
            scales,
            norms,
            errors,
        }
    }

    /// Bytes held on the heap.
    pub fn heap_bytes(&self) -> usize {
        self.values.len() * std::mem::size_of::<i16>()
            + self.scales.len() * std::mem::size_of::<f32>()
    }

    /// More than the error the quantization of `short` and `stored` can cause at any shift of
    /// the inverse transform of their product, over `points` = `P_r·P_c` (see the module doc).
    pub fn error_bound(short: &Self, stored: &Self, points: usize) -> f64 {
        let sum: f64 = (0..COMPONENTS)
            .map(|k| {
                let (u, du) = (short.norms[k], short.errors[k]);
                let (v, dv) = (stored.norms[k], stored.errors[k]);
                du * v + u * dv + du * dv
            })
            .sum();
        // Raised by far more than the rounding of the norms themselves.
        2.0 * sum / points as f64 * (1.0 + 1e-6)
    }

    /// At least `Σ_k ‖u_k‖₂·‖v_k‖₂` of the components the spectra of `short` and `stored` were
    /// made from, over `points` = `P_r·P_c`: by Parseval `‖u‖² = Σ_ω |U|² / points` over the
    /// whole spectrum, of which the half kept holds at least half.
    pub fn spatial_size(short: &Self, stored: &Self, points: usize) -> f64 {
        let sum: f64 = (short.norms.iter().zip(&stored.norms))
            .map(|(u, v)| u * v)
            .sum();
        2.0 * sum / points as f64
    }

    /// `product = Σ_k conj(U_k)·V_k` of the quantized spectra of `short` and `stored`.
    pub fn multiply_add(short: &Self, stored: &Self, product: &mut [Complex<f64>]) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: AVX2 was just detected.
            unsafe { multiply_add_avx2(short, stored, product) };
            return;
        }
        multiply_add_portable(short, stored, product);
    }
}

/// `x` rounded to the nearest integer, half away from zero, within `±LEVELS`. Any rounding
/// would do (the error is measured from the value kept); this one needs no call.
fn quantize(x: f64) -> i16 {
    // `as` truncates toward zero; adding half of x's sign first rounds.
    (x + 0.5f64.copysign(x)).clamp(-LEVELS, LEVELS) as i16
}

/// [`multiply_add_portable`] with AVX2 intrinsics, bit for bit: the two integer dot products
/// of a frequency are `vpmaddwd` of its `(u_r, u_i)` with `(v_r, v_i)` and of `(−u_i, u_r)` with
/// `(v_r, v_i)`; exact in `i32`, converted, scaled and summed over the components in `f64` in the
/// same order.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn multiply_add_avx2(short: &Quantized, stored: &Quantized, product: &mut [Complex<f64>]) {
    use std::arch::x86_64::*;
    const _: () = assert!(
        GROUP == 8,
        "one vector of sixteen i16 per group and component"
    );
    let step = COMPONENTS * 2 * GROUP;
    // Swaps the two i16 of each pair (bytes 0 1 2 3 → 2 3 0 1), then negates the first.
    let swap = _mm256_setr_epi8(
        2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13, 2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9,
        14, 15, 12, 13,
    );
    let negate_first = _mm256_setr_epi16(-1, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 1);
    let len = product.len();
    for g in 0..len.div_ceil(GROUP) {
        let (u, v) = (
            &short.values[g * step..][..step],
            &stored.values[g * step..][..step],
        );
        let (su, sv) = (
            &short.scales[g * COMPONENTS..][..COMPONENTS],
            &stored.scales[g * COMPONENTS..][..COMPONENTS],
        );
        let zero = _mm256_setzero_pd();
        let (mut re_lo, mut re_hi, mut im_lo, mut im_hi) = (zero, zero, zero, zero);
        for k in 0..COMPONENTS {
            let scale = _mm256_set1_pd(f64::from(su[k]) * f64::from(sv[k]));
            let at = k * 2 * GROUP;
            // SAFETY: `at + 16 ≤ step`: the slices hold the sixteen i16 read.
            let (uk, vk) = unsafe {
                (
                    _mm256_loadu_si256(u[at..at + 2 * GROUP].as_ptr().cast()),
                    _mm256_loadu_si256(v[at..at + 2 * GROUP].as_ptr().cast()),
                )
            };
            let re = _mm256_madd_epi16(uk, vk);
            let turned = _mm256_sign_epi16(_mm256_shuffle_epi8(uk, swap), negate_first);
            let im = _mm256_madd_epi16(turned, vk);
            let widen = |x: __m256i| {
                (
                    _mm256_cvtepi32_pd(_mm256_castsi256_si128(x)),
                    _mm256_cvtepi32_pd(_mm256_extracti128_si256::<1>(x)),
                )
            };
            let ((r0, r1), (i0, i1)) = (widen(re), widen(im));
            re_lo = _mm256_add_pd(re_lo, _mm256_mul_pd(r0, scale));
            re_hi = _mm256_add_pd(re_hi, _mm256_mul_pd(r1, scale));
            im_lo = _mm256_add_pd(im_lo, _mm256_mul_pd(i0, scale));
            im_hi = _mm256_add_pd(im_hi, _mm256_mul_pd(i1, scale));
        }
        let (mut re, mut im) = ([0f64; GROUP], [0f64; GROUP]);
        // SAFETY: each array holds the eight f64 stored.
        unsafe {
            _mm256_storeu_pd(re.as_mut_ptr(), re_lo);
            _mm256_storeu_pd(re.as_mut_ptr().add(4), re_hi);
            _mm256_storeu_pd(im.as_mut_ptr(), im_lo);
            _mm256_storeu_pd(im.as_mut_ptr().add(4), im_hi);
        }
        let out = &mut product[g * GROUP..((g + 1) * GROUP).min(len)];
        for ((z, &r), &i) in out.iter_mut().zip(&re).zip(&im) {
            *z = Complex::new(r, i);
        }
    }
}

fn multiply_add_portable(short: &Quantized, stored: &Quantized, product: &mut [Complex<f64>]) {
    let step = COMPONENTS * 2 * GROUP;
    let values = short
        .values
        .chunks_exact(step)
        .zip(stored.values.chunks_exact(step));
    let scales = short
        .scales
        .chunks_exact(COMPONENTS)
        .zip(stored.scales.chunks_exact(COMPONENTS));
    for (((u, v), (su, sv)), out) in values.zip(scales).zip(product.chunks_mut(GROUP)) {
        let (mut re, mut im) = ([0f64; GROUP], [0f64; GROUP]);
        for k in 0..COMPONENTS {
            let scale = f64::from(su[k]) * f64::from(sv[k]);
            let (u, v) = (&u[k * 2 * GROUP..], &v[k * 2 * GROUP..]);
            for i in 0..GROUP {
                let (ur, ui) = (i32::from(u[2 * i]), i32::from(u[2 * i + 1]));
                let (vr, vi) = (i32::from(v[2 * i]), i32::from(v[2 * i + 1]));
                re[i] += f64::from(ur * vr + ui * vi) * scale;
                im[i] += f64::from(-ui * vr + ur * vi) * scale;
            }
        }
        for ((z, &r), &i) in out.iter_mut().zip(&re).zip(&im) {
            *z = Complex::new(r, i);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spectra(seed: u64, len: usize) -> Vec<Vec<Complex<f64>>> {
        let mut s = seed;
        let mut next = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0
        };
        (0..COMPONENTS)
            .map(|k| {
                (0..len)
                    .map(|f| {
                        // A wide dynamic range across frequencies, as in real spectra.
                        let m = 10f64.powi((f % 7) as i32 - 3) * (k + 1) as f64;
                        Complex::new(next() * m, next() * m)
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn products_are_within_the_error_bound_of_the_exact_ones() {
        for len in [1, 8, 13, 100] {
            let (a, b) = (spectra(1, len), spectra(2, len));
            let (qa, qb) = (Quantized::new(&a, len), Quantized::new(&b, len));
            let mut product = vec![Complex::new(0.0, 0.0); len];
            Quantized::multiply_add(&qa, &qb, &mut product);
            let mut portable = vec![Complex::new(0.0, 0.0); len];
            multiply_add_portable(&qa, &qb, &mut portable);
            assert_eq!(product, portable, "the AVX2 build computes the same bits");
            // The bound covers the sum of |errors| over the frequencies (points = 2: the
            // factor 2/points is 1).
            let total: f64 = (0..len)
                .map(|f| {
                    let exact: Complex<f64> =
                        (0..COMPONENTS).map(|k| a[k][f].conj() * b[k][f]).sum();
                    (exact - product[f]).norm()
                })
                .sum();
            let bound = Quantized::error_bound(&qa, &qb, 2);
            assert!(total <= bound, "len {len}: {total} > {bound}");
            let size: f64 = (0..COMPONENTS)
                .map(|k| {
                    let n = |s: &[Complex<f64>]| s.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
                    n(&a[k]) * n(&b[k])
                })
                .sum();
            assert!(
                bound < 1e-4 * size,
                "len {len}: bound {bound} against {size}"
            );
        }
    }

    #[test]
    fn zero_groups_quantize_to_zero() {
        let zero = vec![vec![Complex::new(0.0, 0.0); 9]; COMPONENTS];
        let q = Quantized::new(&zero, 9);
        assert!(q.values.iter().all(|&v| v == 0) && q.errors.iter().all(|&e| e == 0.0));
    }
}
