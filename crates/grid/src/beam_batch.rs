//! The beam rule (`beam.rs`) for a batch of cells at once, bit for bit the exact rule's result.
//!
//! The exact rule computes the distance `δ = hypot(dx, dy)`, tests it against the beam's reach,
//! cone and regions, computes `θ = atan2(across, along)`, `A = 1 − (θ/half)²`, the probability
//! `p` and `ln(p/(1 − p))` in `f64` with the standard library, and rounds the logarithm to `f32`.
//! Here `δ` is `√(dx² + dy²)`, `θ` comes from the Taylor series of `atan` (the cone keeps
//! `|θ| ≤ half`, and batches are only used for half-cones with `tan ≤` [`MAX_TAN_HALF`]), and
//! the logarithm from the series of `atanh` on the mantissa, in branch-free loops that the
//! compiler turns into vector code. Every test of the rule is decided only where `δ`'s error
//! cannot change it, and each logarithm carries a bound on how far it can lie from the exact
//! rule's `f64` value ([`Bounds`]): where the interval it spans rounds to one `f32`, that `f32`
//! is the exact rule's result. Everywhere else the cell is left to the exact rule (under one in a
//! hundred cells).

use crate::beam::Beam;

/// Cells per batch.
pub(crate) const BATCH: usize = 64;

/// The batches' series are accurate for `|tan θ|` up to this (12.5°, the default half-cone, has
/// 0.22).
pub(crate) const MAX_TAN_HALF: f64 = 0.25;

/// Coefficients of `atan(t)/t` in `u = t²`: `(−1)ⁿ/(2n + 1)`; the first term left out is below
/// `0.0625¹²/25 < 10⁻¹⁵` of the sum for `|t| ≤ 0.25`.
const ATAN: [f64; 12] = {
    let mut c = [0.0; 12];
    let mut n = 0;
    while n < 12 {
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        c[n] = sign / (2 * n + 1) as f64;
        n += 1;
    }
    c
};

/// Coefficients of `atanh(s)/s` in `v = s²`: `1/(2n + 1)`; for the mantissa's
/// `s = (m − 1)/(m + 1)`, `|s| ≤ 0.172`, the rest of the series is below `0.0295¹⁰/21 < 10⁻¹⁶`.
const ATANH: [f64; 10] = {
    let mut c = [0.0; 10];
    let mut n = 0;
    while n < 10 {
        c[n] = 1.0 / (2 * n + 1) as f64;
        n += 1;
    }
    c
};

/// The cells of a batch: their centres' offsets from the transducer, as structure of arrays.
#[derive(Debug)]
pub(crate) struct Batch {
    /// Index of the cell in the evidence.
    pub index: [usize; BATCH],
    pub dx: [f64; BATCH],
    pub dy: [f64; BATCH],
    pub len: usize,
}

impl Default for Batch {
    fn default() -> Self {
        Self {
            index: [0; BATCH],
            dx: [1.0; BATCH],
            dy: [0.0; BATCH],
            len: 0,
        }
    }
}

impl Batch {
    /// Adds a cell; the batch must not be full.
    #[inline(always)]
    pub fn push(&mut self, index: usize, dx: f64, dy: f64) {
        let i = self.len;
        self.index[i] = index;
        self.dx[i] = dx;
        self.dy[i] = dy;
        self.len += 1;
    }
}

/// How far a batch's values can lie from the exact rule's, for one beam (each bound about ten
/// times the sum of the rounding and series errors it covers).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    /// Relative, on the distance: `√(dx² + dy²)` and `hypot` are each within 1.5 units in the
    /// last place of it.
    distance: f64,
    /// On `A`: `θ` is within `4·10⁻¹⁵·|θ|` of `atan2`'s (series, division and `atan2`'s own
    /// rounding; tested), so `A` within `8·10⁻¹⁵` plus its rounding.
    angular: f64,
    /// `1/p + 1/(1 − p)` at its worst over the model's range of `p`: what an error on `p` costs
    /// `ln(p/(1 − p))`.
    spread: f64,
    /// On `ln(p/(1 − p))`, besides the error carried from `p`: the series' and `ln`'s rounding.
    log: f64,
    /// Past this bound on `p`, a cell is left to the exact rule.
    prob_limit: f64,
}

impl Bounds {
    /// The bounds of `beam`.
    pub fn of(beam: &Beam) -> Self {
        let (p_lo, p_hi) = (0.5 - beam.k_empty, 0.5 + beam.k_occupied);
        let spread = |p: f64| 1.0 / p + 1.0 / (1.0 - p);
        let largest = (p_lo / (1.0 - p_lo))
            .ln()
            .abs()
            .max((p_hi / (1.0 - p_hi)).ln().abs());
        Self {
            distance: 4e-15,
            angular: 2e-14,
            spread: 1.1 * spread(p_lo).max(spread(p_hi)),
            log: 4e-15 * (largest + 1.0),
            prob_limit: 1e-9,
        }
    }
}

/// What the batch decided for a cell.
const SKIP: u8 = 0;
const VALUE: u8 = 1;
const UNSURE: u8 = 2;

/// The evidence of every cell of `batch` under `beam`, added to `evidence`: from the series
/// where they decide it, from the exact rule elsewhere.
pub(crate) fn add_batch(beam: &Beam, bounds: &Bounds, batch: &Batch, evidence: &mut [f32]) {
    let mut value = [0f32; BATCH];
    let mut status = [SKIP; BATCH];
    series(beam, bounds, batch, &mut value, &mut status);
    for i in 0..batch.len {
        let v = match status[i] {
            VALUE => Some(value[i]),
            SKIP => None,
            _ => beam.cell(batch.dx[i], batch.dy[i]),
        };
        if let Some(v) = v {
            evidence[batch.index[i]] += v;
        }
    }
}

/// [`series_kernel`], compiled for AVX2 and FMA where the CPU runs them.
fn series(beam: &Beam, bounds: &Bounds, batch: &Batch, value: &mut [f32], status: &mut [u8]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: AVX2 and FMA were detected just above.
        return unsafe { series_avx2(beam, bounds, batch, value, status) };
    }
    series_kernel::<false>(beam, bounds, batch, value, status);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn series_avx2(beam: &Beam, bounds: &Bounds, batch: &Batch, value: &mut [f32], status: &mut [u8]) {
    series_kernel::<true>(beam, bounds, batch, value, status);
}

/// `a·b + c`, fused where the CPU has FMA (either is within the bounds).
#[inline(always)]
fn mul_add<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// Lanes evaluated together: one AVX2 vector of `f64`.
const GROUP: usize = 4;

/// Branch-free over the batch's lanes, rounded up to a multiple of [`GROUP`] (the lanes past
/// `len` are computed and ignored). Every decision of the exact rule is taken here only where
/// the error bounds cannot change it; elsewhere the cell is `UNSURE`.
#[inline(always)]
fn series_kernel<const FMA: bool>(
    beam: &Beam,
    bounds: &Bounds,
    batch: &Batch,
    value: &mut [f32],
    status: &mut [u8],
) {
    let n = batch.len.next_multiple_of(GROUP).min(BATCH);
    let (dxs, dys) = (&batch.dx[..n], &batch.dy[..n]);
    let (value, status) = (&mut value[..n], &mut status[..n]);
    let (dir_x, dir_y) = beam.dir;
    let empty_end = beam.range - beam.eps;
    let graded = empty_end > beam.r_min;
    // Reciprocals instead of divisions by the beam's constants: a unit in the last place more,
    // far inside the bounds.
    let inv_graded = 1.0 / (empty_end - beam.r_min);
    let (inv_eps, inv_half) = (1.0 / beam.eps, 1.0 / beam.half);
    for i in 0..n {
        let (dx, dy) = (dxs[i], dys[i]);
        // Distance, and the exact rule's tests on it, each with a band of doubt.
        let delta = (dx * dx + dy * dy).sqrt();
        let d_err = bounds.distance * delta;
        let along = dx * dir_x + dy * dir_y;
        let across = dir_x * dy - dir_y * dx;
        let cone_edge = delta * beam.cos_half;
        let off = delta - beam.range;
        let far = delta > beam.reach + d_err || along < cone_edge - 2.0 * d_err;
        let near_edge = (delta - beam.reach).abs() <= d_err
            || (along - cone_edge).abs() <= 2.0 * d_err
            || delta <= 1e-100;
        let empty = delta < empty_end - d_err;
        let beyond_empty = delta >= empty_end + d_err;
        let on_arc = beyond_empty && beam.arc && off.abs() <= beam.eps - 2.0 * d_err;
        let outside = beyond_empty && (!beam.arc || off.abs() > beam.eps + 2.0 * d_err);
        let region_unsure =
            !(empty || on_arc || outside) || (empty && (delta - beam.r_min).abs() <= d_err);
        // The radial factor and its error.
        let ratio = (delta - beam.r_min) * inv_graded;
        let graded_e = graded && delta > beam.r_min;
        let e = if graded_e { 1.0 - ratio * ratio } else { 1.0 };
        let e_err = if graded_e {
            2.0 * (2.0 * d_err * inv_graded + 1e-15) + 1e-15
        } else {
            0.0
        };
        let arc_ratio = off * inv_eps;
        let f = 1.0 - arc_ratio * arc_ratio;
        let f_err = 2.0 * ((2.0 * d_err + 4.4e-16 * beam.range) * inv_eps + 1e-15) + 1e-15;
        let (k, factor, factor_err) = if empty {
            (-beam.k_empty, e, e_err)
        } else {
            (beam.k_occupied, f, f_err)
        };
        // Angle.
        let t = across / along;
        let u = t * t;
        let mut p = ATAN[ATAN.len() - 1];
        for &c in ATAN[..ATAN.len() - 1].iter().rev() {
            p = mul_add::<FMA>(p, u, c);
        }
        let theta = t * p;
        let angular = 1.0 - (theta * inv_half) * (theta * inv_half);
        let prob = 0.5 + k * angular * factor;
        let prob_err = k.abs() * 1.01 * (factor_err + bounds.angular) + 1e-15;
        let log = ln::<FMA>(prob / (1.0 - prob));
        let log_err = prob_err * bounds.spread + bounds.log;
        let (lo, hi) = ((log - log_err) as f32, (log + log_err) as f32);
        let sure = lo == hi
            && angular > bounds.angular
            && (prob - 0.5).abs() > prob_err
            && prob_err < bounds.prob_limit;
        value[i] = lo;
        status[i] = if near_edge {
            UNSURE
        } else if far || (outside && !region_unsure) || angular < -bounds.angular {
            SKIP
        } else if sure && !region_unsure {
            VALUE
        } else {
            UNSURE
        };
    }
}

/// `ln(q)` for a positive normal `q`: the exponent times `ln 2` plus `2·atanh(s)` of the mantissa
/// `m ∈ [√½, √2)`, `s = (m − 1)/(m + 1)`; within `3·10⁻¹⁵·(|ln q| + 1)` of it.
#[inline(always)]
fn ln<const FMA: bool>(q: f64) -> f64 {
    let bits = q.to_bits();
    // The biased exponent as f64, without an integer conversion: 2⁵² + e, minus 2⁵².
    let biased = f64::from_bits((bits >> 52) | 0x4330_0000_0000_0000) - 4_503_599_627_370_496.0;
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let big = m > std::f64::consts::SQRT_2;
    let m = if big { m * 0.5 } else { m };
    let e = biased - 1023.0 + if big { 1.0 } else { 0.0 };
    let s = (m - 1.0) / (m + 1.0);
    let v = s * s;
    let mut p = ATANH[ATANH.len() - 1];
    for &c in ATANH[..ATANH.len() - 1].iter().rev() {
        p = mul_add::<FMA>(p, v, c);
    }
    e * std::f64::consts::LN_2 + 2.0 * s * p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensor_model::SensorModel;

    #[test]
    fn the_logarithm_is_within_its_bound() {
        let mut q = 1e-3f64;
        while q < 1e3 {
            let err = (ln::<false>(q) - q.ln())
                .abs()
                .max((ln::<true>(q) - q.ln()).abs());
            assert!(err <= 3e-15 * (q.ln().abs() + 1.0), "{q}: {err}");
            q *= 1.000_37;
        }
    }

    /// On a typical beam the series decide nearly every cell (the exact rule is left under one in a
    /// hundred), and their values are the exact rule's.
    #[test]
    fn the_series_decide_almost_every_cell() {
        let model = SensorModel::default();
        let reading = crate::reading::SonarReading {
            origin: crate::geometry::Point2::new(0.05, -0.02),
            bearing_rad: 0.7,
            range_m: 3.1,
            halfcone_rad: 12.5f64.to_radians(),
            max_range_m: 6.477,
        };
        let beam = Beam::new(&model, &reading, (3.1, true));
        let bounds = Bounds::of(&beam);
        let (mut counts, mut batch) = ([0usize; 3], Batch::default());
        for i in 0..80 {
            for j in 0..80 {
                let (dx, dy) = (f64::from(i) * 0.05 - 0.4, f64::from(j) * 0.05 - 0.4);
                batch.push(0, dx, dy);
                if batch.len == BATCH || (i, j) == (79, 79) {
                    let (mut value, mut status) = ([0f32; BATCH], [SKIP; BATCH]);
                    series(&beam, &bounds, &batch, &mut value, &mut status);
                    for k in 0..batch.len {
                        counts[usize::from(status[k])] += 1;
                        let exact = beam.cell(batch.dx[k], batch.dy[k]);
                        match status[k] {
                            VALUE => assert_eq!(Some(value[k]), exact),
                            SKIP => assert_eq!(None, exact),
                            _ => {}
                        }
                    }
                    batch.len = 0;
                }
            }
        }
        let [skip, value, unsure] = counts;
        assert!(value > 500 && skip > 500, "{counts:?}");
        assert!(unsure * 100 < value, "{counts:?}");
    }

    #[test]
    fn the_angle_series_is_within_its_bound() {
        for i in -3000..=3000 {
            let t = MAX_TAN_HALF * f64::from(i) / 3000.0;
            let (across, along) = (t * 1.7, 1.7);
            let exact = f64::atan2(across, along);
            let u = (across / along) * (across / along);
            for fma in [false, true] {
                let mut p = ATAN[ATAN.len() - 1];
                for &c in ATAN[..ATAN.len() - 1].iter().rev() {
                    p = if fma { p.mul_add(u, c) } else { p * u + c };
                }
                let theta = (across / along) * p;
                assert!((theta - exact).abs() <= 4e-15 * exact.abs(), "{t} {fma}");
            }
        }
    }
}
