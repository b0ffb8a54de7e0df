//! `cargo xtask bench --building`: the scaling study's worst case on this machine — a generated
//! building of 64 rooms, one place each, 18 grids per place (1152 grids, 1.3 M ordered pairs):
//! wall time to simulate the grids and to compute the ternary score matrix (all threads), the
//! bytes the matrix keeps per ordered pair, and the process's peak resident set.

use crate::bench_scaling::{mb, peak_rss_mb};
use placelearn_harness::progress::TerminalProgress;
use placelearn_harness::{
    experiment::{EnvironmentSource, GeneratedSpec},
    protocol::ScoreMatrix,
    settings::Settings,
    simulate::build_dataset,
};
use placelearn_learner::{Metric, Registration, RegistrationWindow};
use std::time::Instant;

/// Rooms of the benchmark building and grids per place (issue 12's target case).
const ROOMS: usize = 64;
const GRIDS_PER_PLACE: usize = 18;
/// The same at smoke size (`--smoke`).
const SMOKE_ROOMS: usize = 4;
const SMOKE_GRIDS_PER_PLACE: usize = 3;
/// The 60 s target of issue 12 for simulating and scoring that dataset on 2 cores.
const TARGET_S: f64 = 60.0;

pub fn run(smoke: bool) -> anyhow::Result<()> {
    let (rooms, grids_per_place) = match smoke {
        true => (SMOKE_ROOMS, SMOKE_GRIDS_PER_PLACE),
        false => (ROOMS, GRIDS_PER_PLACE),
    };
    let source = EnvironmentSource::Generated {
        generated: GeneratedSpec {
            rooms,
            corridor_places: false,
        },
    };
    let env = source.load(2024, 0)?;
    let mut settings = crate::bench_settings::simulation_only(Settings::default());
    settings.sonar.error = 0.15;
    settings.protocol.places = env.places().iter().map(|p| p.name.clone()).collect();
    settings.protocol.grids_per_place = grids_per_place;
    let checked = settings.check_in(&env)?;
    let progress = TerminalProgress::default();
    let t = Instant::now();
    let dataset = build_dataset(&env, &checked, 1995, &progress)?;
    let simulate = t.elapsed().as_secs_f64();
    let n = dataset.grids.len();
    let window = RegistrationWindow::half_grid(&settings.grid.geometry());
    let t = Instant::now();
    let matrix = ScoreMatrix::compute(&dataset, Metric::default(), window, &progress)?;
    let score = t.elapsed().as_secs_f64();
    assert_eq!(matrix.len(), n);
    let pairs = n * (n - 1);
    let total = simulate + score;
    println!(
        "generated building of {rooms} rooms, {grids_per_place} grids per place: {n} grids, {pairs} ordered pairs ({} threads, ternary, 64 × 64, ±32):",
        rayon::current_num_threads()
    );
    println!(
        "  simulate {simulate:.1} s ({:.1} ms per grid), score {score:.1} s ({:.2} µs per ordered pair, wall), total {total:.1} s — target ≤ {TARGET_S:.0} s: {}",
        simulate * 1e3 / n as f64,
        score * 1e6 / pairs as f64,
        if total <= TARGET_S { "met" } else { "NOT met" }
    );
    println!(
        "  memory: {} bytes per ordered pair in the matrix ({:.1} MB for {} entries), peak resident set {:.0} MB",
        std::mem::size_of::<Registration>(),
        mb(n * n * std::mem::size_of::<Registration>()),
        n * n,
        peak_rss_mb().unwrap_or(f64::NAN)
    );
    Ok(())
}
