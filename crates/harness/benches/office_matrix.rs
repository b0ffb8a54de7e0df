//! The office's score matrix on one thread (36 grids of 64 × 64, window ±32, as
//! `cargo xtask bench --pairs`): every ordered pair registered on its own, and each unordered
//! pair searched once for both directions; ternary and Moravec/Blackwell.

use criterion::{Criterion, criterion_group, criterion_main};
use placelearn_harness::files::load_environment;
use placelearn_harness::progress::Silent;
use placelearn_harness::settings::Settings;
use placelearn_harness::simulate::build_dataset;
use placelearn_learner::{Metric, RegistrationWindow};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let env = load_environment(&root.join("configs/office.toml")).unwrap();
    let mut settings = Settings::default();
    settings.protocol.grids_per_place = 6;
    let dataset = build_dataset(&env, &settings.check_in(&env).unwrap(), 1995, &Silent).unwrap();
    let window = RegistrationWindow::half_grid(&settings.grid.geometry());
    let mut group = c.benchmark_group("office_matrix_36_grids");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(5));
    for metric in [Metric::default(), Metric::MoravecBlackwell] {
        let prepared: Vec<_> = dataset
            .grids
            .iter()
            .map(|g| metric.prepare(&g.grid))
            .collect();
        group.bench_function(format!("{}/ordered_pairs", metric.label()), |b| {
            b.iter(|| {
                for (i, x) in prepared.iter().enumerate() {
                    for (j, y) in prepared.iter().enumerate() {
                        if i != j {
                            black_box(metric.register(x, y, window).unwrap());
                        }
                    }
                }
            })
        });
        group.bench_function(format!("{}/pair_searches", metric.label()), |b| {
            b.iter(|| {
                for (i, x) in prepared.iter().enumerate() {
                    for y in &prepared[i + 1..] {
                        black_box(metric.register_pair(x, y, window).unwrap());
                    }
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
