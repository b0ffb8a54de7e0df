//! Registration over rotation on the office's 64 × 64 grids (one-position, sonar error 0.15,
//! default settings): ±10° in 1° steps (21 rotations) by the pruned branch and bound and by
//! the exhaustive search over rotations, against translation-only registration of the same
//! ordered pairs, for same-place and other-place pairs; and the cost of preparing one grid's 21
//! rotations (done once per grid, not per pair). Grids: 6 places × 2, compass error uniform
//! ±10° or none, poses and noise seeded.

#[path = "../tests/office_grids/mod.rs"]
mod office_grids;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use office_grids::{office, office_grids};
use placelearn_harness::settings::Settings;
use placelearn_learner::{Metric, RegistrationWindow, RotationWindow};
use placelearn_sim::Compass;
use std::hint::black_box;
use std::time::Duration;

fn rotation(c: &mut Criterion) {
    let env = office();
    let settings = Settings::default();
    let metric = Metric::default();
    let window = RegistrationWindow::half_grid(&settings.grid.geometry());
    let rotations = RotationWindow::new(10.0, 1.0);
    for (label, error_deg) in [("compass_10deg", 10.0), ("compass_perfect", 0.0)] {
        let compass = Compass {
            error_deg,
            ..Compass::default()
        };
        let grids = office_grids(&env, &settings, 2, compass, 1995);
        let plain: Vec<_> = grids.iter().map(|g| metric.prepare(&g.grid)).collect();
        let turned: Vec<_> = grids
            .iter()
            .map(|g| metric.prepare_rotations(&g.grid, &rotations).unwrap())
            .collect();
        let pairs = |same: bool| -> Vec<(usize, usize)> {
            let n = grids.len();
            (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .filter(|&(i, j)| i != j && (grids[i].place == grids[j].place) == same)
                .collect()
        };
        let mut group = c.benchmark_group(format!("rotation_64x64_{label}"));
        group.sample_size(10);
        group.measurement_time(Duration::from_secs(3));
        for (kind, set) in [("same-place", pairs(true)), ("other-place", pairs(false))] {
            group.throughput(Throughput::Elements(set.len() as u64));
            group.bench_function(format!("translation/{kind}"), |b| {
                b.iter(|| {
                    set.iter()
                        .map(|&(i, j)| metric.register(&plain[i], &plain[j], window).unwrap().score)
                        .sum::<f64>()
                })
            });
            group.bench_function(format!("rotation_pruned/{kind}"), |b| {
                b.iter(|| {
                    set.iter()
                        .map(|&(i, j)| {
                            metric
                                .register_rotated(&turned[i], &plain[j], window)
                                .unwrap()
                                .score()
                        })
                        .sum::<f64>()
                })
            });
            group.bench_function(format!("rotation_exhaustive/{kind}"), |b| {
                b.iter(|| {
                    set.iter()
                        .map(|&(i, j)| {
                            metric
                                .register_rotated_exhaustive(&turned[i], &plain[j], window)
                                .unwrap()
                                .score()
                        })
                        .sum::<f64>()
                })
            });
        }
        group.throughput(Throughput::Elements(1));
        group.bench_function("prepare_21_rotations", |b| {
            b.iter(|| metric.prepare_rotations(black_box(&grids[0].grid), &rotations))
        });
        group.finish();
    }
}

criterion_group!(benches, rotation);
criterion_main!(benches);
