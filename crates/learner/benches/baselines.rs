//! Time per recognition against library size for every place-recognition method, on seeded
//! synthetic sonar cases (one-position scans of six random rectangular rooms, range noise 0.15,
//! 64 × 64 grids of 0.15 m, half-grid window): libraries of 36, 360 and 3600 cases (6, 60 and
//! 600 per room), each recognition one new case (cycling through six queries, one per room).
//!
//! Also the matching step of each method on one pair (`per_pair_64x64`).
//!
//! Set `PLACELEARN_BENCH_MAX_CASES` (e.g. 360) to skip the larger libraries.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use placelearn_grid::GridGeometry;
use placelearn_learner::baselines::{
    BearingProfile, EldenParams, PolarLayout, ScanContextParams, TernaryCorrelator,
};
use placelearn_learner::{
    DEFAULT_TAU, Metric, MetricKind, PlaceRecognizer, RecognizerSpec, RegistrationWindow,
    SensedCase,
};
use std::hint::black_box;
use std::time::Duration;

const PLACES: usize = 6;
const SIZES: [usize; 3] = [36, 360, 3600];

fn methods() -> Vec<(&'static str, RecognizerSpec)> {
    vec![
        (
            "evidence-grid-ternary",
            RecognizerSpec::EvidenceGrid {
                metric: MetricKind::Ternary,
                tau: DEFAULT_TAU,
                rotation_window_deg: None,
                rotation_step_deg: None,
            },
        ),
        (
            "evidence-grid-moravec-blackwell",
            RecognizerSpec::EvidenceGrid {
                metric: MetricKind::MoravecBlackwell,
                tau: DEFAULT_TAU,
                rotation_window_deg: None,
                rotation_step_deg: None,
            },
        ),
        (
            "fft-correlation",
            RecognizerSpec::FftCorrelation { tau: 2.0 / 3.0 },
        ),
        ("elden", RecognizerSpec::Elden(EldenParams::default())),
        (
            "elden-nearest",
            RecognizerSpec::EldenNearest(Default::default()),
        ),
        (
            "scan-context-k10",
            RecognizerSpec::ScanContext(ScanContextParams::default()),
        ),
        (
            "scan-context-all",
            RecognizerSpec::ScanContext(ScanContextParams {
                candidates: None,
                ..Default::default()
            }),
        ),
    ]
}

fn recognition_vs_library_size(c: &mut Criterion) {
    let geometry = GridGeometry::default();
    let window = RegistrationWindow::half_grid(&geometry);
    let max_cases: usize = std::env::var("PLACELEARN_BENCH_MAX_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(usize::MAX);
    let sizes: Vec<usize> = SIZES.into_iter().filter(|&n| n <= max_cases).collect();
    let largest = *sizes.last().expect("at least the smallest library");
    // Case 0 of each room is its query (never stored); cases 1.. fill the libraries.
    let per_place = largest / PLACES + 1;
    let data = common::sensed_dataset(geometry, PLACES, per_place, 0.15, 1995);
    let queries: Vec<&SensedCase> = (0..PLACES).map(|p| &data[p * per_place].1).collect();
    let mut group = c.benchmark_group("recognition_64x64");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(2));
    for (name, spec) in methods() {
        for &size in &sizes {
            let mut recognizer: Box<dyn PlaceRecognizer> = spec.build(window).unwrap();
            for p in 0..PLACES {
                for i in 1..=size / PLACES {
                    let (place, case) = &data[p * per_place + i];
                    recognizer.store(&format!("room-{place}"), case).unwrap();
                }
            }
            let mut next = 0usize;
            group.bench_with_input(BenchmarkId::new(name, size), &size, |bench, _| {
                bench.iter(|| {
                    next = (next + 1) % queries.len();
                    black_box(recognizer.recognize(black_box(queries[next])).unwrap())
                })
            });
        }
    }
    group.finish();
}

/// One comparison of a query with one stored case, for each method's matching step (the
/// query's preparation excluded): F's branch and bound, F by FFT, the Scan Context distance
/// over all rotations, the RMS distance of two bearing profiles.
fn per_pair(c: &mut Criterion) {
    let geometry = GridGeometry::default();
    let window = RegistrationWindow::half_grid(&geometry);
    let data = common::sensed_dataset(geometry, 2, 1, 0.15, 1995);
    let (a, b) = (&data[0].1, &data[1].1);
    let mut group = c.benchmark_group("per_pair_64x64");
    group.sample_size(20);
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(2));
    let metric = Metric::default();
    let (pa, pb) = (metric.prepare(a.grid()), metric.prepare(b.grid()));
    group.bench_function("ternary-branch-and-bound", |bench| {
        bench.iter(|| metric.register(black_box(&pa), black_box(&pb), window))
    });
    let correlator = TernaryCorrelator::new(geometry, 2.0 / 3.0, window).unwrap();
    let (sa, sb) = (
        correlator.spectrum(a.grid()).unwrap(),
        correlator.spectrum(b.grid()).unwrap(),
    );
    group.bench_function("ternary-fft", |bench| {
        bench.iter(|| correlator.register(black_box(&sa), black_box(&sb)))
    });
    group.bench_function("ternary-fft-spectrum", |bench| {
        bench.iter(|| correlator.spectrum(black_box(a.grid())))
    });
    let layout = PolarLayout::new(&ScanContextParams::default(), geometry).unwrap();
    let (da, db) = (
        layout.describe(a.grid()).unwrap(),
        layout.describe(b.grid()).unwrap(),
    );
    group.bench_function("scan-context-distance", |bench| {
        bench.iter(|| black_box(&da).distance(black_box(&db)))
    });
    group.bench_function("scan-context-describe", |bench| {
        bench.iter(|| layout.describe(black_box(a.grid())))
    });
    let (ea, eb) = (
        BearingProfile::from_readings(a.readings(), 16).unwrap(),
        BearingProfile::from_readings(b.readings(), 16).unwrap(),
    );
    group.bench_function("bearing-profile-rms", |bench| {
        bench.iter(|| black_box(&ea).rms_distance_m(black_box(&eb)))
    });
    group.bench_function("bearing-profile-from-readings", |bench| {
        bench.iter(|| BearingProfile::from_readings(black_box(a.readings()), 16))
    });
    group.finish();
}

criterion_group!(benches, per_pair, recognition_vs_library_size);
criterion_main!(benches);
