//! Running means and 95% confidence intervals, and the 90%-crossover of a learning curve.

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
    fn crossover_interpolates() {
        let c = [(1.0, 0.5), (2.0, 0.8), (3.0, 1.0)];
        assert!((crossover(&c, 0.9).unwrap() - 2.5).abs() < 1e-12);
        assert_eq!(crossover(&c, 0.4), Some(1.0));
        assert_eq!(crossover(&c[..2], 0.9), None);
    }
}
