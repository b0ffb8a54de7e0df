//! Ring scans per second in a furnished room (a criterion benchmark).

use criterion::{Criterion, criterion_group, criterion_main};
use placelearn_grid::Pose;
use placelearn_sim::{EnvironmentSpec, RectSpec, RobotSpec, ShapeSpec, SonarParams, WallSpec};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut obstacles = Vec::new();
    for i in 0..20 {
        let x = (i % 5) as f64 * 3.0 + 0.5;
        let y = (i / 5) as f64 * 3.0 + 0.5;
        obstacles.push(ShapeSpec {
            rect: Some(RectSpec {
                min: [x, y],
                max: [x + 0.8, y + 0.5],
            }),
            ..Default::default()
        });
    }
    let walls = vec![WallSpec {
        points: vec![[0.0, 0.0], [16.0, 0.0], [16.0, 12.0], [0.0, 12.0]],
        closed: true,
    }];
    let env = EnvironmentSpec {
        name: "bench".into(),
        description: String::new(),
        walls,
        obstacles,
        places: vec![],
    }
    .build()
    .unwrap();
    let sonar = SonarParams::default();
    let robot = RobotSpec::nomad_200();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    c.bench_function("ring_scan_16_sonars_11_rays", |b| {
        b.iter(|| sonar.scan_ring(&env, &robot, black_box(Pose::new(7.3, 5.1, 0.2)), &mut rng))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
