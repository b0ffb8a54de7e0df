//! Readings fused per second and one-position grids built per second at the default size
//! (criterion). The readings are exact ranges in a 5 m × 4 m room, 45 ring scans 1° apart.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use placelearn_grid::{
    GridGeometry, Point2, SensingStrategy, SensorModel, SonarReading, build_grid,
};
use std::hint::black_box;

fn room_distance(o: Point2, bearing: f64) -> f64 {
    let (hx, hy) = (2.5, 2.0);
    let (dx, dy) = (bearing.cos(), bearing.sin());
    let tx = if dx.abs() < 1e-12 {
        f64::INFINITY
    } else {
        ((hx * dx.signum()) - o.x) / dx
    };
    let ty = if dy.abs() < 1e-12 {
        f64::INFINITY
    } else {
        ((hy * dy.signum()) - o.y) / dy
    };
    tx.min(ty).min(6.477)
}

fn one_position_readings(centre: Point2) -> Vec<SonarReading> {
    let mut out = Vec::new();
    for heading in SensingStrategy::one_position().turret_headings(0.2) {
        for i in 0..16 {
            let bearing = heading + i as f64 * std::f64::consts::TAU / 16.0;
            let origin = Point2::new(
                centre.x + 0.225 * bearing.cos(),
                centre.y + 0.225 * bearing.sin(),
            );
            out.push(SonarReading {
                origin,
                bearing_rad: bearing,
                range_m: room_distance(origin, bearing),
                halfcone_rad: 12.5f64.to_radians(),
                max_range_m: 6.477,
            });
        }
    }
    out
}

fn bench(c: &mut Criterion) {
    let centre = Point2::new(0.4, -0.3);
    let readings = one_position_readings(centre);
    let model = SensorModel::default();
    let geometry = GridGeometry::default();
    let mut group = c.benchmark_group("fusion");
    group.throughput(Throughput::Elements(readings.len() as u64));
    group.bench_function("one_position_grid_720_readings_64x64", |b| {
        b.iter(|| build_grid(geometry, 4.0, &model, centre, black_box(&readings)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
