//! `cargo xtask bench --pairs`: the time of every ordered pair of the office's score matrix
//! (36 grids, 64 × 64, window ±32) on one thread, per metric, split into pairs of the same place
//! and of different places.

use placelearn_harness::simulate::Dataset;
use placelearn_learner::{Metric, PreparedGrid, RegistrationWindow};
use std::hint::black_box;
use std::time::Instant;

/// Summary of a set of per-pair times, in µs.
pub struct Distribution {
    pub mean: f64,
    pub p10: f64,
    pub median: f64,
    pub p90: f64,
    pub max: f64,
    pub count: usize,
}

impl Distribution {
    pub fn of(mut times_us: Vec<f64>) -> Self {
        times_us.sort_by(f64::total_cmp);
        let n = times_us.len().max(1);
        let at = |q: f64| times_us.get(((n - 1) as f64 * q).round() as usize).copied();
        Self {
            mean: times_us.iter().sum::<f64>() / n as f64,
            p10: at(0.1).unwrap_or(0.0),
            median: at(0.5).unwrap_or(0.0),
            p90: at(0.9).unwrap_or(0.0),
            max: times_us.last().copied().unwrap_or(0.0),
            count: times_us.len(),
        }
    }

    pub fn line(&self, label: &str) -> String {
        format!(
            "  {label:<16} {:>5} pairs  mean {:>7.1}  p10 {:>7.1}  median {:>7.1}  p90 {:>7.1}  max {:>8.1} µs",
            self.count, self.mean, self.p10, self.median, self.p90, self.max
        )
    }
}

/// Per-pair times (best of `reps` calls each) of `metric.register` over every ordered pair.
fn pair_times(
    dataset: &Dataset,
    metric: Metric,
    prepared: &[PreparedGrid],
    window: RegistrationWindow,
    reps: usize,
) -> (Vec<f64>, Vec<f64>) {
    let (mut same, mut other) = (Vec::new(), Vec::new());
    for (i, a) in prepared.iter().enumerate() {
        for (j, b) in prepared.iter().enumerate() {
            if i == j {
                continue;
            }
            let best = (0..reps.max(1))
                .map(|_| {
                    let t = Instant::now();
                    black_box(metric.register(a, b, window).ok());
                    t.elapsed().as_secs_f64() * 1e6
                })
                .fold(f64::INFINITY, f64::min);
            if dataset.grids[i].place == dataset.grids[j].place {
                same.push(best);
            } else {
                other.push(best);
            }
        }
    }
    (same, other)
}

/// Per-ordered-pair times (half the best of `reps` calls of `metric.register_pair` on each
/// unordered pair).
fn pair_search_times(
    dataset: &Dataset,
    metric: Metric,
    prepared: &[PreparedGrid],
    window: RegistrationWindow,
    reps: usize,
) -> (Vec<f64>, Vec<f64>) {
    let (mut same, mut other) = (Vec::new(), Vec::new());
    for (i, a) in prepared.iter().enumerate() {
        for (j, b) in prepared.iter().enumerate().skip(i + 1) {
            let best = (0..reps.max(1))
                .map(|_| {
                    let t = Instant::now();
                    black_box(metric.register_pair(a, b, window).ok());
                    t.elapsed().as_secs_f64() * 1e6
                })
                .fold(f64::INFINITY, f64::min);
            if dataset.grids[i].place == dataset.grids[j].place {
                same.push(best / 2.0);
            } else {
                other.push(best / 2.0);
            }
        }
    }
    (same, other)
}

/// Prints, for each metric, the distribution of per-pair times and the whole matrix's time on
/// this thread (one `register` call per ordered pair, and, where the metric has one, the pair
/// search that registers both directions at once).
pub fn run(
    dataset: &Dataset,
    window: RegistrationWindow,
    reps: usize,
    metrics: &[Metric],
) -> anyhow::Result<()> {
    let n = dataset.grids.len();
    println!(
        "score matrix of {n} grids on one thread (window ±{}×±{}, best of {reps} per pair):",
        window.max_shift_rows, window.max_shift_cols
    );
    for &metric in metrics {
        let prepared: Vec<_> = dataset
            .grids
            .iter()
            .map(|g| metric.prepare(&g.grid))
            .collect();
        let (same, other) = pair_times(dataset, metric, &prepared, window, reps);
        let all: Vec<f64> = same.iter().chain(&other).copied().collect();
        println!("{}:", metric.label());
        println!("{}", Distribution::of(same).line("same place"));
        println!("{}", Distribution::of(other).line("different place"));
        println!("{}", Distribution::of(all).line("all"));
        let t = Instant::now();
        for (i, a) in prepared.iter().enumerate() {
            for (j, b) in prepared.iter().enumerate() {
                if i != j {
                    black_box(metric.register(a, b, window)?);
                }
            }
        }
        let d = t.elapsed().as_secs_f64() * 1e6;
        println!(
            "  whole matrix, one call per ordered pair:        {:>7.1} ms, {:>7.1} µs per ordered pair",
            d / 1e3,
            d / (n * (n - 1)) as f64
        );
        let (same, other) = pair_search_times(dataset, metric, &prepared, window, reps);
        let all: Vec<f64> = same.iter().chain(&other).copied().collect();
        println!(
            "  one search for both directions, per ordered pair (half an unordered pair's time):"
        );
        println!("{}", Distribution::of(same).line("  same place"));
        println!("{}", Distribution::of(other).line("  different place"));
        println!("{}", Distribution::of(all).line("  all"));
        let t = Instant::now();
        for (i, a) in prepared.iter().enumerate() {
            for b in &prepared[i + 1..] {
                black_box(metric.register_pair(a, b, window)?);
            }
        }
        let d = t.elapsed().as_secs_f64() * 1e6;
        println!(
            "  whole matrix, one pair search per unordered pair: {:>7.1} ms, {:>7.1} µs per ordered pair",
            d / 1e3,
            d / (n * (n - 1)) as f64
        );
    }
    Ok(())
}
