//! Registration benchmarks on seeded synthetic room grids (one-position sonar scans of random
//! rectangular rooms, range noise 0.15): naive vs fast ternary per pair at 64² and 128², the
//! Moravec/Blackwell match per pair at 64², and a full ordered 36 × 35 score matrix.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use placelearn_grid::{EvidenceGrid, GridGeometry};
use placelearn_learner::{
    Metric, MoravecBlackwellMatch, RegistrationWindow, TernaryMatch, register_naive,
};
use std::hint::black_box;
use std::time::Duration;

fn grids(geometry: GridGeometry, places: usize, per_place: usize) -> Vec<EvidenceGrid> {
    common::dataset(geometry, places, per_place, 0.15, 1995)
        .into_iter()
        .map(|(_, _, g)| g)
        .collect()
}

fn geometry(side: usize) -> GridGeometry {
    // The same 9.6 m square at two resolutions.
    GridGeometry {
        rows: side,
        cols: side,
        cell_m: 9.6 / side as f64,
    }
}

fn per_pair(c: &mut Criterion) {
    for side in [64usize, 128] {
        let g = geometry(side);
        let window = RegistrationWindow::half_grid(&g);
        let set = grids(g, 2, 2);
        // Same place (two positions in one room) and different places.
        let pairs = [
            ("same-place", &set[0], &set[1]),
            ("other-place", &set[0], &set[2]),
        ];
        let metric = Metric::default();
        let mut group = c.benchmark_group(format!("ternary_{side}x{side}"));
        group.sample_size(10);
        let (_, a, b) = pairs[0];
        group.bench_function("naive", |bench| {
            bench.iter(|| {
                register_naive(black_box(a), black_box(b), &TernaryMatch::default(), window)
            })
        });
        for (name, a, b) in pairs {
            let (pa, pb) = (metric.prepare(a), metric.prepare(b));
            group.bench_function(format!("fast/{name}"), |bench| {
                bench.iter(|| metric.register(black_box(&pa), black_box(&pb), window))
            });
        }
        group.bench_function("prepare", |bench| {
            bench.iter(|| metric.prepare(black_box(a)))
        });
        group.finish();
    }
    let g = geometry(64);
    let window = RegistrationWindow::half_grid(&g);
    let set = grids(g, 2, 2);
    let metric = Metric::MoravecBlackwell;
    let mut group = c.benchmark_group("moravec_blackwell_64x64");
    group.sample_size(10);
    group.bench_function("naive", |bench| {
        bench.iter(|| {
            register_naive(
                black_box(&set[0]),
                black_box(&set[1]),
                &MoravecBlackwellMatch,
                window,
            )
        })
    });
    for (name, a, b) in [
        ("same-place", &set[0], &set[1]),
        ("other-place", &set[0], &set[2]),
    ] {
        let (pa, pb) = (metric.prepare(a), metric.prepare(b));
        group.bench_function(format!("fast/{name}"), |bench| {
            bench.iter(|| metric.register(black_box(&pa), black_box(&pb), window))
        });
        // Both directions by one search (the score matrix's way).
        group.bench_function(format!("pair/{name}"), |bench| {
            bench.iter(|| metric.register_pair(black_box(&pa), black_box(&pb), window))
        });
    }
    group.finish();
}

fn matrix(c: &mut Criterion) {
    let g = geometry(64);
    let window = RegistrationWindow::half_grid(&g);
    let set = grids(g, 6, 6);
    let mut group = c.benchmark_group("matrix_36x35_64x64");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(3));
    for metric in [Metric::default(), Metric::MoravecBlackwell] {
        let prepared: Vec<_> = set.iter().map(|grid| metric.prepare(grid)).collect();
        group.bench_function(metric.label(), |bench| {
            bench.iter(|| {
                let mut total = 0.0;
                for (i, a) in prepared.iter().enumerate() {
                    for (j, b) in prepared.iter().enumerate() {
                        if i != j {
                            total += metric.register(a, b, window).unwrap().score;
                        }
                    }
                }
                black_box(total)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, per_pair, matrix);
criterion_main!(benches);
