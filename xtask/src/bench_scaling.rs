//! `cargo xtask bench --scaling`: how the costs grow. Time of the office's ternary score matrix
//! against the number of grids (36 … 1152, all threads), and per-pair registration and
//! per-grid simulation against the grid's side (64, 128, 256 cells over the same 9.6 m square,
//! windows half the grid); each with its fitted exponent (least squares of log time on log size)
//! and memory: the bytes of the structures (prepared grids, matrix) and the process's peak
//! resident set (`VmHWM`, which only grows: the steps grow too, so each step's figure is its own
//! peak).

use placelearn_harness::progress::Silent;
use placelearn_harness::protocol::ScoreMatrix;
use placelearn_harness::settings::Settings;
use placelearn_harness::simulate::build_dataset;
use placelearn_learner::{Metric, Registration, RegistrationWindow};
use placelearn_sim::Environment;
use std::hint::black_box;
use std::time::Instant;

/// Slope of the least-squares line through `(ln x, ln y)`.
pub fn fitted_exponent(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let logs: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x.ln(), y.ln())).collect();
    let (mx, my) = (
        logs.iter().map(|p| p.0).sum::<f64>() / n,
        logs.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = logs.iter().map(|&(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = logs.iter().map(|&(x, _)| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// The process's peak resident set so far, in MB (`VmHWM` of /proc/self/status), if readable.
pub fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Bytes as MB.
pub fn mb(bytes: usize) -> f64 {
    bytes as f64 / (1024.0 * 1024.0)
}

/// Grids per place of the first sweep, and grid sides of the second (full, then `--smoke`).
const PER_PLACE: [usize; 6] = [6, 12, 24, 48, 96, 192];
const SMOKE_PER_PLACE: [usize; 2] = [2, 4];
const SIDES: [usize; 3] = [64, 128, 256];
const SMOKE_SIDES: [usize; 2] = [32, 64];

pub fn run(env: &Environment, settings: &Settings, smoke: bool) -> anyhow::Result<()> {
    let (per_place_sweep, sides, grids_per_side): (&[usize], &[usize], usize) = match smoke {
        true => (&SMOKE_PER_PLACE, &SMOKE_SIDES, 2),
        false => (&PER_PLACE, &SIDES, 6),
    };
    let metric = Metric::default();
    let places = settings.protocol.places.len();
    println!(
        "score matrix against number of grids (ternary, 64 × 64, ±32, {} threads):",
        rayon::current_num_threads()
    );
    println!(
        "  {:>6} {:>10} {:>10} {:>13} {:>12} {:>12} {:>10}",
        "grids", "pairs", "matrix s", "wall µs/pair", "prepared MB", "matrix MB", "peak MB"
    );
    let mut by_count = Vec::new();
    for &per_place in per_place_sweep {
        let mut s = crate::bench_settings::simulation_only(settings.clone());
        s.protocol.grids_per_place = per_place;
        let dataset = build_dataset(env, &s.check_in(env)?, 1995, &Silent)?;
        let window = RegistrationWindow::half_grid(&s.grid.geometry());
        let n = dataset.grids.len();
        let t = Instant::now();
        let matrix = ScoreMatrix::compute(&dataset, metric, window, &Silent)?;
        let secs = t.elapsed().as_secs_f64();
        let prepared: usize = dataset
            .grids
            .iter()
            .map(|g| metric.prepare(&g.grid).heap_bytes())
            .sum();
        let cells = n * n * std::mem::size_of::<Registration>();
        black_box(matrix.len());
        let pairs = n * (n - 1);
        println!(
            "  {n:>6} {pairs:>10} {secs:>10.2} {:>13.2} {:>12.1} {:>12.1} {:>10.0}",
            secs * 1e6 / pairs as f64,
            mb(prepared),
            mb(cells),
            peak_rss_mb().unwrap_or(f64::NAN)
        );
        by_count.push((n as f64, secs));
        debug_assert_eq!(n, places * per_place);
    }
    println!(
        "  fitted exponent of matrix time in grids: {:.2} (2 = constant time per pair)",
        fitted_exponent(&by_count)
    );

    run_sides(env, settings, sides, grids_per_side)
}

/// The second table of `--scaling` alone, for grid sides `sides` with `grids_per_place` grids
/// per place (`--scaling-side`): per-pair registration and per-grid simulation over the same
/// 9.6 m square, the cell side 9.6 m / side, the window half the grid (the same ±4.8 m at every
/// side, as `experiments/resolution.toml`).
pub fn run_sides(
    env: &Environment,
    settings: &Settings,
    sides: &[usize],
    grids_per_side: usize,
) -> anyhow::Result<()> {
    let metric = Metric::default();
    let places = settings.protocol.places.len();
    println!(
        "against grid side (9.6 m square, window half the grid, {} grids; registration on one thread):",
        places * grids_per_side
    );
    println!(
        "  {:>6} {:>10} {:>14} {:>16} {:>14}",
        "side", "window", "µs/ordered pair", "ms/grid simulated", "prepared KB"
    );
    let (mut reg_points, mut sim_points) = (Vec::new(), Vec::new());
    for &side in sides {
        let mut s = crate::bench_settings::simulation_only(settings.clone());
        s.protocol.grids_per_place = grids_per_side;
        s.grid.rows = side;
        s.grid.cols = side;
        s.grid.cell_m = 9.6 / side as f64;
        let t = Instant::now();
        let dataset = build_dataset(env, &s.check_in(env)?, 1995, &Silent)?;
        let sim_ms = t.elapsed().as_secs_f64() * 1e3 / dataset.grids.len() as f64
            * rayon::current_num_threads() as f64;
        let window = RegistrationWindow::half_grid(&s.grid.geometry());
        let prepared: Vec<_> = dataset
            .grids
            .iter()
            .map(|g| metric.prepare(&g.grid))
            .collect();
        let t = Instant::now();
        for (i, a) in prepared.iter().enumerate() {
            for b in &prepared[i + 1..] {
                black_box(metric.register_pair(a, b, window)?);
            }
        }
        let n = prepared.len();
        let per_pair = t.elapsed().as_secs_f64() * 1e6 / (n * (n - 1)) as f64;
        println!(
            "  {side:>6} {:>10} {per_pair:>14.1} {sim_ms:>16.1} {:>14.0}",
            format!("±{}", side / 2),
            prepared[0].heap_bytes() as f64 / 1024.0
        );
        reg_points.push((side as f64, per_pair));
        sim_points.push((side as f64, sim_ms));
    }
    println!(
        "  fitted exponents in side: registration {:.2} (shifts × cells / 64 would be 4), simulation {:.2}",
        fitted_exponent(&reg_points),
        fitted_exponent(&sim_points)
    );
    println!(
        "  (simulation: wall time × threads / grids, i.e. one thread's time per grid; the peak resident set of the whole run is {:.0} MB)",
        peak_rss_mb().unwrap_or(f64::NAN)
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::fitted_exponent;

    #[test]
    fn exponent_of_a_power_law() {
        let points: Vec<_> = [1.0f64, 2.0, 4.0, 8.0]
            .iter()
            .map(|&x| (x, 3.0 * x.powf(1.7)))
            .collect();
        assert!((fitted_exponent(&points) - 1.7).abs() < 1e-12);
    }
}
