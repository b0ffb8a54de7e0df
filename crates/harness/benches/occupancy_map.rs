//! Occupancy maps (criterion): loading the Willow Garage maps into environments (YAML + PGM,
//! wall tracing, automatic room segmentation), and a ring scan in a Willow room against the
//! same scan in the hand-made office.

use criterion::{Criterion, criterion_group, criterion_main};
use placelearn_grid::Pose;
use placelearn_harness::files::load_environment;
use placelearn_harness::files::load_occupancy_map;
use placelearn_sim::{
    MapGeometryOptions, RobotSpec, SegmentationParams, SonarParams, map_wall_rings, segment_rooms,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn bench(c: &mut Criterion) {
    let full = root().join("configs/maps/willow-full-0.10.yaml");
    let slam = root().join("configs/maps/willow-2010-02-18-0.10.yaml");
    for (name, path) in [("willow_full", &full), ("willow_slam", &slam)] {
        c.bench_function(&format!("{name}_load_environment"), |b| {
            b.iter(|| load_environment(black_box(path)).unwrap())
        });
        let map = load_occupancy_map(path).unwrap();
        c.bench_function(&format!("{name}_read_map"), |b| {
            b.iter(|| load_occupancy_map(black_box(path)).unwrap())
        });
        c.bench_function(&format!("{name}_trace_walls"), |b| {
            b.iter(|| map_wall_rings(black_box(&map), &MapGeometryOptions::default()).unwrap())
        });
        c.bench_function(&format!("{name}_segment_rooms"), |b| {
            b.iter(|| segment_rooms(black_box(&map), &SegmentationParams::default()).unwrap())
        });
    }
    let sonar = SonarParams::default();
    let robot = RobotSpec::nomad_200();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    // An office on the north side of willow-full (pixel 140, 60 → x 14.05 m, y 46.55 m).
    let willow = load_environment(&full).unwrap();
    let pose = Pose::new(14.05, 46.55, 0.3);
    assert!(willow.disc_is_free(pose.position, robot.radius_m));
    c.bench_function("ring_scan_willow_office", |b| {
        b.iter(|| sonar.scan_ring(&willow, &robot, black_box(pose), &mut rng))
    });
    let office = load_environment(&root().join("configs/office.toml")).unwrap();
    c.bench_function("ring_scan_office_lower_left_room", |b| {
        b.iter(|| {
            sonar.scan_ring(
                &office,
                &robot,
                black_box(Pose::new(2.5, 2.0, 0.3)),
                &mut rng,
            )
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
