//! Running means and 95% confidence intervals, estimates across datasets, paired differences,
//! and the crossover of a learning curve.

/// Mean and variance by Welford's method.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunningStats {
    n: u64,
    mean: f64,
    m2: f64,
}

impl RunningStats {
    /// Adds one observation.
    pub fn push(&mut self, x: f64) {
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }

    /// Observations so far.
    pub fn count(&self) -> u64 {
        self.n
    }

    /// Mean (0 for none).
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// Sample standard deviation (0 for fewer than two observations).
    pub fn std_dev(&self) -> f64 {
        if self.n < 2 {
            0.0
        } else {
            (self.m2 / (self.n - 1) as f64).sqrt()
        }
    }

    /// Half-width of the 95% confidence interval of the mean (Student's t).
    pub fn ci95(&self) -> f64 {
        if self.n < 2 {
            return 0.0;
        }
        t_quantile_975(self.n - 1) * self.std_dev() / (self.n as f64).sqrt()
    }
}

/// A mean over independent units (datasets) with the half-width of its 95% t-interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The mean.
    pub mean: f64,
    /// Half-width of the 95% confidence interval of the mean (Student's t, `n − 1` degrees of
    /// freedom; 0 for fewer than two units).
    pub ci95: f64,
    /// Number of units.
    pub n: u64,
}

impl Estimate {
    /// The estimate of the mean of `values`.
    pub fn of(values: &[f64]) -> Self {
        let mut s = RunningStats::default();
        values.iter().for_each(|&v| s.push(v));
        Self {
            mean: s.mean(),
            ci95: s.ci95(),
            n: s.count(),
        }
    }

    /// Lower end of the 95% confidence interval.
    pub fn low(&self) -> f64 {
        self.mean - self.ci95
    }

    /// Upper end of the 95% confidence interval.
    pub fn high(&self) -> f64 {
        self.mean + self.ci95
    }
}

/// Paired differences `a_d − b_d` over units `d` (datasets that share poses and partitions):
/// their mean with its 95% t-interval, and how many units go each way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairedDifference {
    /// Mean difference and its 95% CI.
    pub estimate: Estimate,
    /// Units where `a > b`.
    pub positive: u64,
    /// Units where `a < b`.
    pub negative: u64,
}

impl PairedDifference {
    /// The paired differences of `a` and `b`, matched by position.
    ///
    /// # Panics
    ///
    /// When `a` and `b` differ in length (they must pair the same units).
    pub fn of(a: &[f64], b: &[f64]) -> Self {
        assert_eq!(a.len(), b.len(), "paired samples of different sizes");
        let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
        Self {
            estimate: Estimate::of(&d),
            positive: d.iter().filter(|&&x| x > 0.0).count() as u64,
            negative: d.iter().filter(|&&x| x < 0.0).count() as u64,
        }
    }

    /// True when the whole 95% CI of the mean difference lies above 0: `a` is clearly larger.
    pub fn clearly_positive(&self) -> bool {
        self.estimate.n >= 2 && self.estimate.low() > 0.0
    }

    /// True when the whole 95% CI lies below 0: `b` is clearly larger.
    pub fn clearly_negative(&self) -> bool {
        self.estimate.n >= 2 && self.estimate.high() < 0.0
    }
}

/// The 0.975 quantile of Student's t with `df` degrees of freedom.
pub fn t_quantile_975(df: u64) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::INFINITY,
        1..=30 => TABLE[df as usize - 1],
        // Cornish–Fisher expansion around the normal quantile; within 1e-3 of exact above 30.
        _ => {
            let z: f64 = 1.959_963_985;
            let d = df as f64;
            z + (z.powi(3) + z) / (4.0 * d)
                + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * d * d)
        }
    }
}

/// The (fractional) number of training cases at which the curve `(n_train, mean)` first reaches
/// `threshold`, interpolating linearly between neighbouring points; `None` if it never does.
pub fn crossover(curve: &[(f64, f64)], threshold: f64) -> Option<f64> {
    let first = curve.first()?;
    if first.1 >= threshold {
        return Some(first.0);
    }
    curve.windows(2).find_map(|w| {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        (y0 < threshold && y1 >= threshold).then(|| x0 + (threshold - y0) / (y1 - y0) * (x1 - x0))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_sd_ci_of_known_sample() {
        let mut s = RunningStats::default();
        for x in [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0] {
            s.push(x);
        }
        assert!((s.mean() - 5.0).abs() < 1e-12);
        assert!((s.std_dev() - 2.138_089_935).abs() < 1e-6);
        assert!((s.ci95() - 2.365 * 2.138_089_935 / 8f64.sqrt()).abs() < 1e-6);
    }

    #[test]
    fn t_quantile_is_continuous_at_the_table_end() {
        assert!((t_quantile_975(31) - 2.040).abs() < 2e-3);
        assert!((t_quantile_975(399) - 1.966).abs() < 1e-3);
    }

    #[test]
    fn paired_differences_use_the_pairing() {
        // Large spread between units, a constant small gain within each: the paired test sees
        // it, an unpaired comparison of the two means would not.
        let a = [0.50, 0.71, 0.62, 0.90, 0.55];
        let b: Vec<f64> = a.iter().map(|x| x - 0.02).collect();
        let d = PairedDifference::of(&a, &b);
        assert!(d.clearly_positive(), "{d:?}");
        assert_eq!((d.positive, d.negative), (5, 0));
        let (ea, eb) = (Estimate::of(&a), Estimate::of(&b));
        assert!(ea.low() < eb.high(), "the unpaired intervals overlap");
        // One unit alone decides nothing.
        assert!(!PairedDifference::of(&[0.9], &[0.1]).clearly_positive());
    }

    #[test]
    fn crossover_interpolates() {
        let c = [(1.0, 0.5), (2.0, 0.8), (3.0, 1.0)];
        assert!((crossover(&c, 0.9).unwrap() - 2.5).abs() < 1e-12);
        assert_eq!(crossover(&c, 0.4), Some(1.0));
        assert_eq!(crossover(&c[..2], 0.9), None);
    }
}
