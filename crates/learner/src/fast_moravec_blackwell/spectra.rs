//! The spectral bound: an upper bound of the Moravec/Blackwell score at every shift of the
//! window at once, from one inverse FFT per pair of grids.
//!
//! Three quarters of the cells a grid has off the prior sit at its saturation `±c` (the largest
//! certainty it holds; `tanh(2)` with the default clamp). Call them saturated, the others
//! unsaturated. The term `log2(1 + a·b)` of a pair of cells then splits exactly into sums of
//! products of a function of `a` and a function of `b` (`components.rs`):
//!
//! - `a = ±c`: `log2(1 ± c·b)`, a function of `b` alone (two correlations);
//! - `a` unsaturated, `b = ±c`: `log2(1 ± a·c)`, a function of `a` alone (two more);
//! - both unsaturated (|a·b| < c²): bounded from above by a polynomial `Σ p_j (a·b)^j`
//!   (`upper_poly.rs`), `DEGREE + 1` correlations of `a^j` with `p_j·b^j`.
//!
//! The sum of these [`COMPONENTS`] correlations is therefore at least the score at every shift;
//! it is exact for every pair of cells but those both unsaturated (6% of the pairs). Each grid
//! keeps the spectra of its components in both roles (short-term and stored), quantized to 16
//! bits (`quantized.rs`); a pair multiplies and adds them exactly, scales in `f64`, and inverts
//! once in `f64`. The quantization is the only error that is not negligible, and the bound adds
//! more than it can take away (from norms of each spectrum and of its quantization error;
//! 0.16 to 0.51 over the office's pairs). A bound `10⁻⁹·(1 + Σ_k ‖u_k‖₂·‖v_k‖₂)` covers the
//! rounding of the transforms in `f64` (the norms of the components, from their spectra's by
//! Parseval: [`Quantized::spatial_size`]).

use super::components::{COMPONENTS, Split};
use super::quantized::Quantized;
use super::upper_poly::UpperPoly;
use crate::baselines::fft_kernels::{process, smooth_size};
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::sync::{Arc, Mutex};

/// Largest share of a grid's cells off the prior that may be unsaturated for it to have
/// spectra: pairs of unsaturated cells are bounded loosely, and past it the per-cell search is
/// faster (grids of few ring scans, whose cells rarely reach the clamp, are 90% unsaturated).
const MAX_UNSATURATED: f64 = 0.5;

/// The transforms of one padded size `(P_r, P_c)`, planned once and shared.
struct Plans {
    size: (usize, usize),
    rows_forward: Arc<dyn RealToComplex<f64>>,
    rows_inverse: Arc<dyn ComplexToReal<f64>>,
    cols_forward: Arc<dyn Fft<f64>>,
    cols_inverse: Arc<dyn Fft<f64>>,
}

impl std::fmt::Debug for Plans {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Plans").field("size", &self.size).finish()
    }
}

impl Plans {
    fn shared(size: (usize, usize)) -> Arc<Self> {
        static CACHE: Mutex<Vec<Arc<Plans>>> = Mutex::new(Vec::new());
        let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(p) = cache.iter().find(|p| p.size == size) {
            return p.clone();
        }
        let mut real = RealFftPlanner::<f64>::new();
        let mut complex = FftPlanner::<f64>::new();
        let plans = Arc::new(Self {
            size,
            rows_forward: real.plan_fft_forward(size.1),
            rows_inverse: real.plan_fft_inverse(size.1),
            cols_forward: complex.plan_fft_forward(size.0),
            cols_inverse: complex.plan_fft_inverse(size.0),
        });
        cache.push(plans.clone());
        plans
    }

    /// Frequency columns of a row transform.
    fn bins(&self) -> usize {
        self.size.1 / 2 + 1
    }
}

/// The padded transform size for a grid of `rows × cols` and largest shifts `(m_r, m_c)`: large
/// enough that the circular correlation equals the linear one at every shift of the window.
pub(super) fn padded_size(rows: usize, cols: usize, m_r: usize, m_c: usize) -> (usize, usize) {
    (smooth_size(rows + m_r), smooth_size(cols + m_c))
}

/// One grid's components in both roles, transformed for one padded size.
#[derive(Debug, Clone)]
pub(super) struct Spectra {
    plans: Arc<Plans>,
    /// The saturation `c` the components were split at.
    saturation: f64,
    short: Quantized,
    stored: Quantized,
}

impl Spectra {
    /// The spectra of the grid whose row-major certainties (exactly 0 at the prior) are `cert`,
    /// `rows × cols`, for the padded `size`; `None` when the grid has no cell off the prior, its
    /// saturation leaves no upper polynomial (|c| must be below 1), or more than
    /// [`MAX_UNSATURATED`] of its cells off the prior are unsaturated.
    pub fn new(cert: &[f64], rows: usize, cols: usize, size: (usize, usize)) -> Option<Self> {
        let saturation = cert.iter().fold(0.0f64, |m, &c| m.max(c.abs()));
        let poly = UpperPoly::shared(saturation * saturation)?;
        let split = Split::new(saturation, &poly);
        let known = cert.iter().filter(|&&x| x != 0.0).count();
        let loose = cert.iter().filter(|&&x| split.unsaturated(x)).count();
        if loose as f64 > MAX_UNSATURATED * known as f64 {
            return None;
        }
        let plans = Plans::shared(size);
        let mut short = Vec::with_capacity(COMPONENTS);
        let mut stored = Vec::with_capacity(COMPONENTS);
        for k in 0..COMPONENTS {
            let u: Vec<f64> = cert.iter().map(|&a| split.short(k, a)).collect();
            let v: Vec<f64> = cert.iter().map(|&b| split.stored(k, b)).collect();
            short.push(transform(&plans, &u, rows, cols));
            stored.push(transform(&plans, &v, rows, cols));
        }
        let len = plans.bins() * plans.size.0;
        let (short, stored) = (Quantized::new(&short, len), Quantized::new(&stored, len));
        Some(Self {
            plans,
            saturation,
            short,
            stored,
        })
    }

    /// The padded transform size.
    pub fn size(&self) -> (usize, usize) {
        self.plans.size
    }

    /// Bytes held on the heap.
    pub fn heap_bytes(&self) -> usize {
        self.short.heap_bytes() + self.stored.heap_bytes()
    }

    /// Whether `self` (short-term) and `other` (stored) can be correlated: the same padded size
    /// and the same saturation (the components were split at it).
    pub fn matches(&self, other: &Self) -> bool {
        self.plans.size == other.plans.size && self.saturation == other.saturation
    }

    /// An upper bound of the score of (short `self`, stored `other`) at every shift of the
    /// window `[−m_r, m_r] × [−m_c, m_c]`, row-major, plus `margin`. The spectra must
    /// [`match`](Self::matches).
    pub fn bounds(&self, other: &Self, m_r: i32, m_c: i32, margin: f64) -> Vec<f64> {
        debug_assert!(self.matches(other));
        let plans = &self.plans;
        let (pr, pc) = plans.size;
        let len = plans.bins() * pr;
        let mut product = vec![Complex::new(0.0, 0.0); len];
        Quantized::multiply_add(&self.short, &other.stored, &mut product);
        process(&*plans.cols_inverse, &mut product);
        let (short, stored) = (&self.short, &other.stored);
        let size = Quantized::spatial_size(short, stored, pr * pc);
        let rounding = Quantized::error_bound(short, stored, pr * pc) + 1e-9 * (1.0 + size);
        let lift = margin + rounding;
        let scale = 1.0 / (pr * pc) as f64;
        let wrap = |d: i32, p: usize| (d + p as i32) as usize % p;
        let mut row = plans.rows_inverse.make_input_vec();
        let mut out = plans.rows_inverse.make_output_vec();
        let mut scratch = plans.rows_inverse.make_scratch_vec();
        let width = (2 * m_c + 1) as usize;
        let mut bounds = Vec::with_capacity((2 * m_r + 1) as usize * width);
        for d_row in -m_r..=m_r {
            let y = wrap(d_row, pr);
            for (u, z) in row.iter_mut().enumerate() {
                *z = product[u * pr + y];
            }
            // The row's values are real: the imaginary parts at frequency 0 (and P_c/2) are
            // rounding noise.
            row[0].im = 0.0;
            if pc % 2 == 0 {
                row[pc / 2].im = 0.0;
            }
            plans
                .rows_inverse
                .process_with_scratch(&mut row, &mut out, &mut scratch)
                .expect("buffers planned for this length");
            // Column shifts −m_c..0 wrap to the end of the row, 0..=m_c are its start.
            let (left, right) = (&out[pc - m_c as usize..], &out[..=m_c as usize]);
            bounds.extend(left.iter().chain(right).map(|&v| v * scale + lift));
        }
        bounds
    }
}

/// The 2-D transform of a `rows × cols` plane padded to the plans' size.
fn transform(plans: &Plans, plane: &[f64], rows: usize, cols: usize) -> Vec<Complex<f64>> {
    let pr = plans.size.0;
    let bins = plans.bins();
    let mut input = plans.rows_forward.make_input_vec();
    let mut output = plans.rows_forward.make_output_vec();
    let mut scratch = plans.rows_forward.make_scratch_vec();
    // Column-major: frequency column u, row y at u·P_r + y (rows past the grid stay zero).
    let mut columns = vec![Complex::new(0.0, 0.0); bins * pr];
    for (y, line) in plane.chunks_exact(cols).take(rows).enumerate() {
        input.fill(0.0);
        input[..cols].copy_from_slice(line);
        plans
            .rows_forward
            .process_with_scratch(&mut input, &mut output, &mut scratch)
            .expect("buffers planned for this length");
        for (u, z) in output.iter().enumerate() {
            columns[u * pr + y] = *z;
        }
    }
    process(&*plans.cols_forward, &mut columns);
    columns
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::moravec_blackwell::mb_term;
    use proptest::prelude::*;

    /// Certainties with saturated cells at ±c, unsaturated ones and prior cells.
    fn grid(rows: usize, cols: usize, seed: u64) -> Vec<f64> {
        let c = 2.0f64.tanh();
        let mut s = seed;
        (0..rows * cols)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let r = (s >> 33) as f64 / (1u64 << 31) as f64;
                match (s >> 20) % 8 {
                    0..=2 => 0.0,
                    3 | 4 => c,
                    5 => -c,
                    _ => (2.0 * r - 1.0) * c * 0.999,
                }
            })
            .collect()
    }

    fn score(a: &[f64], b: &[f64], rows: usize, cols: usize, dr: i32, dc: i32) -> f64 {
        let mut s = 0.0;
        for r in 0..rows as i32 {
            for c in 0..cols as i32 {
                let (y, x) = (r + dr, c + dc);
                if y >= 0 && x >= 0 && y < rows as i32 && x < cols as i32 {
                    let (p, q) = (
                        a[(r * cols as i32 + c) as usize],
                        b[(y * cols as i32 + x) as usize],
                    );
                    s += mb_term(p, q);
                }
            }
        }
        s
    }

    /// Overlapping pairs of cells at shift `(dr, dc)` that are both off the prior and below the
    /// saturation `c`: the only pairs the bound counts loosely.
    fn unsaturated_pairs(
        a: &[f64],
        b: &[f64],
        (rows, cols): (usize, usize),
        (dr, dc): (i32, i32),
        c: f64,
    ) -> usize {
        let unsaturated = |x: f64| x != 0.0 && x.abs() != c;
        let mut pairs = 0;
        for r in 0..rows as i32 {
            for col in 0..cols as i32 {
                let (y, x) = (r + dr, col + dc);
                if y >= 0 && x >= 0 && y < rows as i32 && x < cols as i32 {
                    let p = a[(r * cols as i32 + col) as usize];
                    let q = b[(y * cols as i32 + x) as usize];
                    pairs += usize::from(unsaturated(p) && unsaturated(q));
                }
            }
        }
        pairs
    }

    /// Certainties at saturation `c` (either sign), below it, or at the prior.
    fn cells(c: f64, n: usize) -> impl Strategy<Value = Vec<f64>> {
        let cell = prop_oneof![
            3 => Just(0.0),
            3 => Just(c),
            2 => Just(-c),
            2 => (-0.999_999f64..0.999_999).prop_map(move |t| t * c),
        ];
        prop::collection::vec(cell, n)
    }

    fn pair() -> impl Strategy<Value = (usize, usize, i32, i32, f64, Vec<f64>, Vec<f64>)> {
        let saturation = prop_oneof![
            Just(2.0f64.tanh()),
            Just(4.5f64.tanh()),
            Just(crate::moravec_blackwell::MB_MAX_CERTAINTY),
            0.05f64..0.99,
        ];
        (1usize..=14, 1usize..=14, saturation).prop_flat_map(|(rows, cols, c)| {
            (
                Just(rows),
                Just(cols),
                0..rows as i32,
                0..cols as i32,
                Just(c),
                cells(c, rows * cols),
                cells(c, rows * cols),
            )
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The bound is above the score at every shift, and above it by no more than the
        /// polynomial's excess for each overlapping pair of unsaturated cells plus the
        /// quantization's bound: every other pair is counted exactly.
        #[test]
        fn bounds_every_shift_from_above_and_tightly(
            (rows, cols, m_r, m_c, c, a, b) in pair()
        ) {
            prop_assume!(a.contains(&c) || a.contains(&-c));
            prop_assume!(b.contains(&c) || b.contains(&-c));
            let size = padded_size(rows, cols, m_r as usize, m_c as usize);
            let (sa, sb) = (Spectra::new(&a, rows, cols, size), Spectra::new(&b, rows, cols, size));
            // Grids mostly unsaturated have none (tested below).
            prop_assume!(sa.is_some() && sb.is_some());
            let (sa, sb) = (sa.unwrap(), sb.unwrap());
            prop_assert!(sa.matches(&sb));
            let excess = UpperPoly::shared(c * c).unwrap().excess;
            let quantization = Quantized::error_bound(&sa.short, &sb.stored, size.0 * size.1);
            let bounds = sa.bounds(&sb, m_r, m_c, 0.0);
            let mut i = 0;
            for dr in -m_r..=m_r {
                for dc in -m_c..=m_c {
                    let exact = score(&a, &b, rows, cols, dr, dc);
                    let loose = unsaturated_pairs(&a, &b, (rows, cols), (dr, dc), c);
                    let bound = bounds[i];
                    i += 1;
                    prop_assert!(bound >= exact, "({dr}, {dc}): {bound} < {exact}");
                    let most = excess * loose as f64 + 2.0 * quantization + 1e-3;
                    prop_assert!(bound - exact <= most, "({dr}, {dc}): {bound} − {exact} > {most}");
                }
            }
        }
    }

    #[test]
    fn saturated_grids_are_bounded_exactly_up_to_the_quantization() {
        let c = 2.0f64.tanh();
        let (rows, cols) = (16, 16);
        let a: Vec<f64> = grid(rows, cols, 7)
            .iter()
            .map(|&x| if x.abs() == c { x } else { 0.0 })
            .collect();
        let b: Vec<f64> = grid(rows, cols, 8)
            .iter()
            .map(|&x| if x.abs() == c { x } else { 0.0 })
            .collect();
        let size = padded_size(rows, cols, 8, 8);
        let sa = Spectra::new(&a, rows, cols, size).unwrap();
        let sb = Spectra::new(&b, rows, cols, size).unwrap();
        let bounds = sa.bounds(&sb, 8, 8, 0.0);
        let mut i = 0;
        for dr in -8..=8 {
            for dc in -8..=8 {
                let exact = score(&a, &b, rows, cols, dr, dc);
                let over = bounds[i] - exact;
                assert!(
                    over >= 0.0 && over < 2e-2 * exact.abs().max(1.0),
                    "{dr} {dc}: {over}"
                );
                i += 1;
            }
        }
    }

    /// Odd and tiny transform sizes (a real transform of odd length has no Nyquist bin), and
    /// windows of no shift.
    #[test]
    fn tiny_and_odd_sizes_are_bounded_from_above() {
        let c = 2.0f64.tanh();
        for (rows, cols, m_r, m_c) in [(1, 3, 0, 0), (3, 1, 0, 0), (1, 3, 0, 2), (3, 5, 2, 4)] {
            let a: Vec<f64> = (0..rows * cols)
                .map(|i| [c, -c, 0.3 * c, c, 0.0][i % 5])
                .collect();
            let b: Vec<f64> = (0..rows * cols)
                .map(|i| [-c, c, c, -0.6 * c, c][i % 5])
                .collect();
            let size = padded_size(rows, cols, m_r as usize, m_c as usize);
            let sa = Spectra::new(&a, rows, cols, size).unwrap();
            let sb = Spectra::new(&b, rows, cols, size).unwrap();
            let bounds = sa.bounds(&sb, m_r, m_c, 0.0);
            let mut i = 0;
            for dr in -m_r..=m_r {
                for dc in -m_c..=m_c {
                    let exact = score(&a, &b, rows, cols, dr, dc);
                    assert!(bounds[i] >= exact, "{rows}x{cols} ({dr}, {dc})");
                    let loose = unsaturated_pairs(&a, &b, (rows, cols), (dr, dc), c);
                    let most = UpperPoly::shared(c * c).unwrap().excess * loose as f64 + 0.05;
                    assert!(bounds[i] - exact <= most, "{rows}x{cols} ({dr}, {dc})");
                    i += 1;
                }
            }
        }
    }

    #[test]
    fn grids_without_a_usable_saturation_have_no_spectra() {
        assert!(Spectra::new(&[0.0; 12], 3, 4, (6, 8)).is_none());
        let mut one = vec![0.0; 12];
        one[5] = 1.0;
        assert!(Spectra::new(&one, 3, 4, (6, 8)).is_none());
        // Half the known cells unsaturated is the most allowed.
        let half = [0.9, -0.9, 0.5, -0.2, 0.0, 0.0];
        assert!(Spectra::new(&half, 2, 3, (4, 6)).is_some());
        let more = [0.9, -0.9, 0.5, -0.2, 0.3, 0.0];
        assert!(Spectra::new(&more, 2, 3, (4, 6)).is_none());
    }
}
