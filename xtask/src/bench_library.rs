//! `cargo xtask bench --library`: recognition against N = 100, 1 000 and 10 000 stored cases,
//! the exhaustive loop against the search that prunes across cases (ternary match, one thread).
//!
//! The cases are perturbed copies (`synthetic_library`) of 100 simulated office grids per place;
//! the queries are freshly simulated grids of each place (another seed), not in the library.

use placelearn_harness::bench::perturbed_copies;
use placelearn_harness::progress::Silent;
use placelearn_harness::settings::Settings;
use placelearn_harness::simulate::build_dataset;
use placelearn_learner::{Metric, RegistrationWindow, nearest_case, nearest_case_exhaustive};
use placelearn_sim::Environment;
use std::time::Instant;

/// Simulated grids per place that the library's cases are copied from, and library sizes
/// (full, then `--smoke`).
const SOURCES_PER_PLACE: usize = 100;
const SIZES: [usize; 3] = [100, 1000, 10_000];
const SMOKE_SOURCES_PER_PLACE: usize = 4;
const SMOKE_SIZES: [usize; 1] = [48];

pub fn run(env: &Environment, settings: &Settings, reps: usize, smoke: bool) -> anyhow::Result<()> {
    let (sources_per_place, sizes): (usize, &[usize]) = match smoke {
        true => (SMOKE_SOURCES_PER_PLACE, &SMOKE_SIZES),
        false => (SOURCES_PER_PLACE, &SIZES),
    };
    let mut s = crate::bench_settings::simulation_only(settings.clone());
    s.protocol.grids_per_place = sources_per_place;
    let sources = build_dataset(env, &s.check_in(env)?, 1995, &Silent)?;
    s.protocol.grids_per_place = 2;
    let queries = build_dataset(env, &s.check_in(env)?, 7, &Silent)?;
    let sources: Vec<_> = sources.grids.into_iter().map(|g| g.grid).collect();
    let window = RegistrationWindow::half_grid(&settings.grid.geometry());
    let metric = Metric::default();
    let queries: Vec<_> = queries
        .grids
        .iter()
        .map(|g| metric.prepare(&g.grid))
        .collect();
    println!(
        "recognition of {} queries, ternary, one thread (best of {reps}):",
        queries.len()
    );
    for &n in sizes {
        let cases: Vec<_> = perturbed_copies(&sources, n, 11)
            .iter()
            .map(|g| metric.prepare(g))
            .collect();
        let time = |f: &dyn Fn() -> anyhow::Result<()>| -> anyhow::Result<f64> {
            let mut best = f64::INFINITY;
            for _ in 0..reps.max(1) {
                let t = Instant::now();
                f()?;
                best = best.min(t.elapsed().as_secs_f64());
            }
            Ok(best * 1e3 / queries.len() as f64)
        };
        let exhaustive = time(&|| {
            for q in &queries {
                nearest_case_exhaustive(metric, window, q, &cases)?;
            }
            Ok(())
        })?;
        let pruned = time(&|| {
            for q in &queries {
                nearest_case(metric, window, q, &cases)?;
            }
            Ok(())
        })?;
        let same = queries.iter().all(|q| {
            nearest_case(metric, window, q, &cases).ok()
                == nearest_case_exhaustive(metric, window, q, &cases).ok()
        });
        println!(
            "  N = {n:>6}: exhaustive {exhaustive:>9.2} ms, pruned {pruned:>9.2} ms per query ({:.1}% of exhaustive), same answers: {same}",
            100.0 * pruned / exhaustive
        );
    }
    Ok(())
}
