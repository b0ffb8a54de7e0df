//! The office of `configs/office.toml`: its places, pose sampling, and evidence grids built from
//! simulated sonar in it.

mod common;

use placelearn_grid::{Point2, Pose, SensingStrategy, build_grid};
use placelearn_harness::files::load_environment;
use placelearn_harness::settings::Settings;
use placelearn_sim::{RobotSpec, SonarParams, sample_position};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn office_has_the_six_places_of_the_paper() {
    let env = load_environment(&common::office()).unwrap();
    for name in Settings::default().protocol.places {
        assert!(env.place(&name).is_ok(), "{name} missing");
    }
    assert!(
        env.obstacles()
            .iter()
            .any(|o| o.name == "octagonal table" && o.polygon.vertices().len() == 8)
    );
}

#[test]
fn sampled_poses_are_inside_their_place_and_free() {
    let env = load_environment(&common::office()).unwrap();
    let robot = RobotSpec::nomad_200();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for place in env.places() {
        for _ in 0..50 {
            let p = sample_position(&env, &robot, place, &mut rng).unwrap();
            assert!(place.region.contains(p), "{}: {p:?}", place.name);
            assert!(
                env.clearance(p) > robot.radius_m,
                "{}: {p:?} collides",
                place.name
            );
        }
    }
}

#[test]
fn simulated_grid_in_a_room_has_walls_occupied_and_floor_empty() {
    let env = load_environment(&common::office()).unwrap();
    let robot = RobotSpec::nomad_200();
    let sonar = SonarParams {
        error: 0.0,
        ..SonarParams::default()
    };
    let strategy = SensingStrategy::one_position();
    let centre = Point2::new(2.5, 2.0); // middle of the lower-left room (x 0..5, y 0..4)
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut readings = Vec::new();
    for h in strategy.turret_headings(0.0) {
        readings.extend(sonar.scan_ring(
            &env,
            &robot,
            Pose {
                position: centre,
                heading_rad: h,
            },
            &mut rng,
        ));
    }
    let s = Settings::default();
    let grid = build_grid(
        s.grid.geometry(),
        s.grid.clamp_log_odds,
        &s.sensor_model,
        centre,
        &readings,
    )
    .unwrap();
    let g = *grid.geometry();
    let at = |x: f64, y: f64| {
        let (r, c) = g.cell_of(centre, Point2::new(x, y)).unwrap();
        grid.certainty(r, c)
    };
    // Free floor between the robot and the walls.
    for (x, y) in [(2.5, 1.2), (3.5, 2.0), (1.5, 2.5)] {
        assert!(
            at(x, y) < -2.0 / 3.0,
            "floor ({x},{y}) certainty {}",
            at(x, y)
        );
    }
    // The south wall (y = 0) and the north wall (y = 4) straight ahead of a sensor.
    let wall_hit = |x: f64, y: f64| {
        (-1..=1)
            .flat_map(|d| [(x, y + 0.15 * d as f64)])
            .map(|(x, y)| at(x, y))
            .fold(f32::MIN, f32::max)
    };
    assert!(
        wall_hit(3.0, 4.0) > 2.0 / 3.0,
        "north wall {}",
        wall_hit(3.0, 4.0)
    );
    assert!(
        wall_hit(3.0, 0.0) > 2.0 / 3.0,
        "south wall {}",
        wall_hit(3.0, 0.0)
    );
    // Behind the west outer wall nothing is known.
    let (r, c) = g.cell_of(centre, Point2::new(-2.0, 2.0)).unwrap();
    assert_eq!(grid.log_odds_at(r, c), 0.0);
}
