//! The plain FFT kernels every correlator of this crate builds on: running a planned transform
//! over a buffer of rows, transposing a matrix, and the 5-smooth sizes `rustfft` transforms
//! fastest.

use rustfft::Fft;
use rustfft::num_complex::Complex;

/// Runs `fft` on every consecutive chunk of its length in `buffer`.
pub(crate) fn process(fft: &dyn Fft<f64>, buffer: &mut [Complex<f64>]) {
    if buffer.is_empty() {
        return;
    }
    let mut scratch = vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()];
    fft.process_with_scratch(buffer, &mut scratch);
}

/// The transpose of a row-major `rows × cols` matrix.
pub(crate) fn transpose(m: &[Complex<f64>], rows: usize, cols: usize) -> Vec<Complex<f64>> {
    let mut t = vec![Complex::new(0.0, 0.0); rows * cols];
    for r in 0..rows {
        for c in 0..cols {
            t[c * rows + r] = m[r * cols + c];
        }
    }
    t
}

/// The smallest `n' ≥ n` whose prime factors are all 2, 3 or 5.
pub(crate) fn smooth_size(n: usize) -> usize {
    let mut candidate = n.max(1);
    loop {
        let mut rest = candidate;
        for p in [2, 3, 5] {
            while rest.is_multiple_of(p) {
                rest /= p;
            }
        }
        if rest == 1 {
            return candidate;
        }
        candidate += 1;
    }
}
