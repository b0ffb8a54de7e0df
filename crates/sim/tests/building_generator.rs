//! The building generator: deterministic for a seed, valid for 2 to 500 rooms (every place has
//! a collision-free pose for the Nomad's disc), rooms of varied sizes on both sides of the
//! corridors.

use placelearn_sim::{BuildingParams, RobotSpec, generate_building, sample_position};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn params(rooms: usize, seed: u64) -> BuildingParams {
    BuildingParams {
        rooms,
        seed,
        corridor_places: true,
    }
}

#[test]
fn the_same_seed_gives_the_same_building_and_another_seed_another() {
    for rooms in [2, 25, 500] {
        let a = generate_building(&params(rooms, 11)).unwrap();
        let b = generate_building(&params(rooms, 11)).unwrap();
        assert_eq!(a, b, "{rooms} rooms");
        let c = generate_building(&params(rooms, 12)).unwrap();
        assert_ne!(a.walls, c.walls, "{rooms} rooms");
    }
}

#[test]
fn every_place_has_a_collision_free_pose_for_the_nomad() {
    let robot = RobotSpec::nomad_200();
    for (rooms, seed) in [
        (2, 0),
        (3, 1),
        (7, 2),
        (20, 3),
        (21, 4),
        (64, 5),
        (137, 6),
        (500, 7),
    ] {
        let spec = generate_building(&params(rooms, seed)).unwrap();
        let env = spec.build().unwrap();
        let room_places = env
            .places()
            .iter()
            .filter(|p| p.name.starts_with("room-"))
            .count();
        assert_eq!(room_places, rooms);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for place in env.places() {
            let p = sample_position(&env, &robot, place, &mut rng)
                .unwrap_or_else(|e| panic!("{rooms} rooms, seed {seed}: {e}"));
            assert!(env.disc_is_free(p, robot.radius_m));
        }
    }
}

#[test]
fn rooms_vary_in_size_and_lie_on_both_sides_of_a_corridor() {
    let spec = generate_building(&params(40, 3)).unwrap();
    let env = spec.build().unwrap();
    let areas: Vec<f64> = env
        .places()
        .iter()
        .filter(|p| p.name.starts_with("room-"))
        .map(|p| p.region.signed_area())
        .collect();
    let (min, max) = areas
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(max > 1.5 * min, "areas {min:.1}–{max:.1} m²");
    // Corridor places exist and every corridor place has rooms north and south of it.
    let corridors: Vec<_> = env
        .places()
        .iter()
        .filter(|p| p.name.starts_with("corridor-"))
        .collect();
    assert!(!corridors.is_empty());
    for c in corridors {
        let (lo, hi) = c.region.bounds();
        let x = (lo.x + hi.x) / 2.0;
        let north = env.places().iter().any(|p| {
            let (a, b) = p.region.bounds();
            p.name.starts_with("room-") && a.y >= hi.y && a.x <= x + 5.0 && b.x >= x - 5.0
        });
        let south = env.places().iter().any(|p| {
            let (a, b) = p.region.bounds();
            p.name.starts_with("room-") && b.y <= lo.y && a.x <= x + 5.0 && b.x >= x - 5.0
        });
        assert!(north && south, "{}", c.name);
    }
    // Furniture was placed.
    assert!(env.obstacles().len() >= 40, "{}", env.obstacles().len());
}
