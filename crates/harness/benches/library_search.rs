//! Recognition against N = 100, 1 000 and 10 000 stored cases (ternary match, one thread): the
//! exhaustive loop against the search that prunes across cases.
//!
//! The cases are perturbed copies (`synthetic_library`: translated by up to ±4 cells, 3% of
//! cells reset or negated) of 100 simulated office grids per place; the two queries are freshly
//! simulated grids (another seed) of two places, not in the library.

use criterion::{Criterion, criterion_group, criterion_main};
use placelearn_harness::bench::perturbed_copies;
use placelearn_harness::files::load_environment;
use placelearn_harness::progress::Silent;
use placelearn_harness::settings::Settings;
use placelearn_harness::simulate::build_dataset;
use placelearn_learner::{Metric, RegistrationWindow, nearest_case, nearest_case_exhaustive};
use std::hint::black_box;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let env = load_environment(&root.join("configs/office.toml")).unwrap();
    let mut settings = Settings::default();
    settings.protocol.grids_per_place = 100;
    let sources = build_dataset(&env, &settings.check_in(&env).unwrap(), 1995, &Silent).unwrap();
    settings.protocol.grids_per_place = 1;
    let fresh = build_dataset(&env, &settings.check_in(&env).unwrap(), 7, &Silent).unwrap();
    let sources: Vec<_> = sources.grids.into_iter().map(|g| g.grid).collect();
    let metric = Metric::default();
    let window = RegistrationWindow::half_grid(&settings.grid.geometry());
    let queries: Vec<_> = [0, 3]
        .iter()
        .map(|&i| metric.prepare(&fresh.grids[i].grid))
        .collect();
    let mut group = c.benchmark_group("recognition_ternary");
    group.sample_size(10);
    for n in [100usize, 1000, 10_000] {
        let cases: Vec<_> = perturbed_copies(&sources, n, 11)
            .iter()
            .map(|g| metric.prepare(g))
            .collect();
        group.bench_function(format!("exhaustive/{n}"), |b| {
            b.iter(|| {
                for q in &queries {
                    black_box(nearest_case_exhaustive(metric, window, q, &cases).unwrap());
                }
            })
        });
        group.bench_function(format!("pruned/{n}"), |b| {
            b.iter(|| {
                for q in &queries {
                    black_box(nearest_case(metric, window, q, &cases).unwrap());
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
