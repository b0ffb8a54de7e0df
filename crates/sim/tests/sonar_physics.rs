//! Sonar physics against known geometry: true distances, specular reflection, noise bounds,
//! determinism, pose sampling.

use placelearn_grid::{Point2, Pose};
use placelearn_sim::{
    Environment, EnvironmentSpec, PlaceSpec, RectSpec, RobotSpec, ShapeSpec, SonarParams, WallSpec,
    sample_nearby_position, sample_position,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn square_room(half: f64) -> Environment {
    EnvironmentSpec {
        name: "square".into(),
        description: String::new(),
        walls: vec![WallSpec {
            points: vec![[-half, -half], [half, -half], [half, half], [-half, half]],
            closed: true,
        }],
        obstacles: vec![ShapeSpec {
            name: "box".into(),
            rect: Some(RectSpec {
                min: [0.5, 0.5],
                max: [1.0, 1.0],
            }),
            ..Default::default()
        }],
        places: vec![PlaceSpec {
            name: "room".into(),
            polygon: None,
            rect: Some(RectSpec {
                min: [-half, -half],
                max: [half, half],
            }),
        }],
    }
    .build()
    .unwrap()
}

fn exact() -> SonarParams {
    SonarParams {
        error: 0.0,
        ..SonarParams::default()
    }
}

#[test]
fn noise_free_readings_match_wall_distances() {
    let env = square_room(2.5);
    let robot = RobotSpec::nomad_200();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    // At (-1, -1) facing east: sensors 0 (east), 4 (north), 8 (west), 12 (south).
    let pose = Pose::new(-1.0, -1.0, 0.0);
    let scan = exact().scan_ring(&env, &robot, pose, &mut rng);
    let expected = [(0, 3.5), (4, 3.5), (8, 1.5), (12, 1.5)];
    for (i, wall_distance) in expected {
        let want = wall_distance - robot.ring_radius_m;
        assert!(
            (scan[i].range_m - want).abs() <= 0.0254,
            "sensor {i}: read {} want {want}",
            scan[i].range_m
        );
    }
    // Whole inches.
    for r in &scan {
        let inches = r.range_m / 0.0254;
        assert!((inches - inches.round()).abs() < 1e-6 || !r.is_echo());
    }
}

#[test]
fn diagonal_sensor_sees_the_box_not_the_corner() {
    let env = square_room(2.5);
    let robot = RobotSpec::nomad_200();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let scan = exact().scan_ring(&env, &robot, Pose::new(0.0, 0.0, 0.0), &mut rng);
    // Sensor 2 points at 45°, straight at the box's corner (0.5, 0.5): about 0.707 − 0.225 m.
    assert!(scan[2].range_m < 0.6, "read {}", scan[2].range_m);
}

#[test]
fn grazing_rays_return_no_echo_and_normal_rays_do() {
    // One long wall along y = 1: a beam hitting it head-on echoes, a beam at 20° grazing does not.
    let env = EnvironmentSpec {
        name: "wall".into(),
        description: String::new(),
        walls: vec![WallSpec {
            points: vec![[-50.0, 1.0], [50.0, 1.0]],
            closed: false,
        }],
        obstacles: vec![],
        places: vec![],
    }
    .build()
    .unwrap();
    let sonar = SonarParams {
        error: 0.0,
        rays_per_cone: 1,
        ..SonarParams::default()
    };
    let head_on = sonar.true_range(&env, Point2::new(0.0, 0.0), 90f64.to_radians());
    assert!((head_on.unwrap() - 1.0).abs() < 1e-4);
    let grazing = sonar.true_range(&env, Point2::new(0.0, 0.0), 20f64.to_radians());
    assert_eq!(grazing, None, "20° grazing is below the 30° critical angle");
    let steep = sonar.true_range(&env, Point2::new(0.0, 0.0), 40f64.to_radians());
    assert!((steep.unwrap() - 1.0 / 40f64.to_radians().sin()).abs() < 1e-3);
    // With no echo the reading is the maximum range.
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    assert_eq!(sonar.measured_range(grazing, &mut rng), sonar.max_range_m);
    // With critical = 10°, the 20° ray echoes.
    let lenient = SonarParams {
        critical_grazing_deg: 10.0,
        ..sonar
    };
    assert!(
        lenient
            .true_range(&env, Point2::new(0.0, 0.0), 20f64.to_radians())
            .is_some()
    );
}

#[test]
fn uniform_error_stays_within_bounds_and_spread_grows() {
    let mut spreads = Vec::new();
    for error in [0.0, 0.15, 0.3, 0.45] {
        let sonar = SonarParams {
            error,
            quantise_inches: false,
            ..SonarParams::default()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let truth = 3.0;
        let xs: Vec<f64> = (0..2000)
            .map(|_| sonar.measured_range(Some(truth), &mut rng))
            .collect();
        for &x in &xs {
            assert!(
                (x - truth).abs() <= error * truth + 1e-9,
                "error {error}: {x}"
            );
        }
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64).sqrt();
        spreads.push(sd);
    }
    assert_eq!(spreads[0], 0.0);
    assert!(spreads.windows(2).all(|w| w[1] > w[0]), "{spreads:?}");
    // U(−e, e)·r has standard deviation e·r/√3.
    assert!(
        (spreads[2] - 0.3 * 3.0 / 3f64.sqrt()).abs() < 0.05,
        "{spreads:?}"
    );
}

#[test]
fn same_seed_same_readings_other_seed_other_readings() {
    let env = square_room(2.5);
    let robot = RobotSpec::nomad_200();
    let sonar = SonarParams::default();
    let pose = Pose::new(-0.3, 0.2, 0.4);
    let scan = |seed| sonar.scan_ring(&env, &robot, pose, &mut ChaCha8Rng::seed_from_u64(seed));
    assert_eq!(scan(5), scan(5));
    assert_ne!(scan(5), scan(6));
}

#[test]
fn sampled_positions_are_inside_and_collision_free() {
    let env = square_room(2.5);
    let robot = RobotSpec::nomad_200();
    let place = env.place("room").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..300 {
        let p = sample_position(&env, &robot, place, &mut rng).unwrap();
        assert!(place.region.contains(p));
        assert!(env.clearance(p) > robot.radius_m);
        let q = sample_nearby_position(&env, &robot, place, p, 0.5, &mut rng).unwrap();
        assert!(p.distance(q) <= 0.5 + 1e-12);
        assert!(place.region.contains(q) && env.clearance(q) > robot.radius_m);
    }
    assert!(
        env.place("kitchen")
            .unwrap_err()
            .to_string()
            .contains("room")
    );
}

#[test]
fn a_place_filled_by_an_obstacle_has_no_free_position() {
    let env = EnvironmentSpec {
        name: "full".into(),
        description: String::new(),
        walls: vec![WallSpec {
            points: vec![[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [0.0, 3.0]],
            closed: true,
        }],
        obstacles: vec![ShapeSpec {
            rect: Some(RectSpec {
                min: [0.5, 0.5],
                max: [2.5, 2.5],
            }),
            ..Default::default()
        }],
        places: vec![PlaceSpec {
            name: "inside-box".into(),
            polygon: None,
            rect: Some(RectSpec {
                min: [1.0, 1.0],
                max: [2.0, 2.0],
            }),
        }],
    }
    .build()
    .unwrap();
    let place = env.place("inside-box").unwrap();
    let err = sample_position(
        &env,
        &RobotSpec::nomad_200(),
        place,
        &mut ChaCha8Rng::seed_from_u64(1),
    );
    assert!(err.unwrap_err().to_string().contains("no collision-free"));
}
