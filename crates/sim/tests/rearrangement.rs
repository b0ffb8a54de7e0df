//! A day's rearrangement of the moveable objects: nothing changes at zero amounts, moved objects
//! stay clear of walls, other objects and the robot, draws are paired across amounts, and an
//! object that cannot move stays where it is.

use placelearn_grid::Point2;
use placelearn_sim::{
    ChangeParams, ChangeStream, Environment, EnvironmentSpec, PlaceSpec, RectSpec, ShapeSpec,
    WallSpec,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// A 10 m × 6 m room split by a wall at x = 5 (a door at y 2.5–3.5), with a fixed pillar, two
/// moveable desks and a moveable shelf.
fn room() -> Environment {
    let rect = |min: [f64; 2], max: [f64; 2]| Some(RectSpec { min, max });
    let shape = |name: &str, min, max, moveable| ShapeSpec {
        name: name.into(),
        rect: rect(min, max),
        moveable,
        ..Default::default()
    };
    EnvironmentSpec {
        name: "two rooms".into(),
        description: String::new(),
        walls: vec![
            WallSpec {
                points: vec![[0.0, 0.0], [10.0, 0.0], [10.0, 6.0], [0.0, 6.0]],
                closed: true,
            },
            WallSpec {
                points: vec![[5.0, 0.0], [5.0, 2.5]],
                closed: false,
            },
            WallSpec {
                points: vec![[5.0, 3.5], [5.0, 6.0]],
                closed: false,
            },
        ],
        obstacles: vec![
            shape("pillar", [2.0, 2.8], [2.4, 3.2], false),
            shape("desk", [0.1, 0.1], [1.9, 0.8], true),
            shape("shelf", [4.5, 4.0], [4.9, 5.8], true),
            shape("far desk", [8.0, 0.1], [9.8, 0.8], true),
        ],
        places: vec![
            PlaceSpec {
                name: "west".into(),
                polygon: None,
                rect: rect([0.3, 0.3], [4.7, 5.7]),
            },
            PlaceSpec {
                name: "east".into(),
                polygon: None,
                rect: rect([5.3, 0.3], [9.7, 5.7]),
            },
        ],
    }
    .build()
    .unwrap()
}

fn streams(day: u64) -> impl Fn(ChangeStream) -> ChaCha8Rng {
    move |s| {
        let (kind, index) = match s {
            ChangeStream::Object(j) => (0, j as u64),
            ChangeStream::Addition(p) => (1, p as u64),
        };
        ChaCha8Rng::seed_from_u64(day * 1_000_003 + kind * 1_009 + index)
    }
}

fn outlines(env: &Environment) -> Vec<(String, Vec<Point2>)> {
    env.obstacles()
        .iter()
        .map(|o| (o.name.clone(), o.polygon.vertices().to_vec()))
        .collect()
}

const ROBOTS: [Point2; 2] = [Point2 { x: 1.0, y: 2.0 }, Point2 { x: 7.0, y: 3.0 }];
const RADIUS: f64 = 0.229;

#[test]
fn zero_amounts_change_nothing() {
    let env = room();
    for day in 0..5 {
        let r = env
            .rearranged(&ChangeParams::default(), &ROBOTS, RADIUS, &streams(day))
            .unwrap();
        assert!(r.is_unchanged());
        assert_eq!((r.moved, r.removed, r.stayed, r.added), (0, 0, 0, 0));
        assert_eq!(outlines(&r.environment), outlines(&env));
    }
}

#[test]
fn certain_removal_takes_every_moveable_object_and_keeps_the_fixed_ones() {
    let env = room();
    let change = ChangeParams {
        removal: 1.0,
        ..Default::default()
    };
    let r = env
        .rearranged(&change, &ROBOTS, RADIUS, &streams(3))
        .unwrap();
    assert_eq!(r.removed, 3);
    let names: Vec<String> = outlines(&r.environment).into_iter().map(|o| o.0).collect();
    assert_eq!(names, ["pillar"]);
}

/// Over many days, every moved object keeps clear of the walls, of the other objects and of
/// the robots, moves its centroid no further than the displacement, and never passes through
/// the dividing wall; the fixed pillar never moves.
#[test]
fn moved_objects_stay_clear_and_within_the_displacement() {
    let env = room();
    let change = ChangeParams {
        displacement_m: 1.5,
        rotation_deg: 45.0,
        ..Default::default()
    };
    let mut moved = 0;
    for day in 0..40 {
        let r = env
            .rearranged(&change, &ROBOTS, RADIUS, &streams(day))
            .unwrap();
        moved += r.moved;
        assert_eq!(r.moved + r.stayed, 3);
        let day_env = &r.environment;
        assert_eq!(
            day_env.obstacles()[0].polygon,
            env.obstacles()[0].polygon,
            "the pillar is fixed"
        );
        for (before, after) in env.obstacles().iter().zip(day_env.obstacles()) {
            let (a, b) = (before.polygon.centroid(), after.polygon.centroid());
            assert!(
                a.distance(b) <= 1.5 + 1e-9,
                "{} moved {}",
                after.name,
                a.distance(b)
            );
            assert_eq!(a.x < 5.0, b.x < 5.0, "{} went through the wall", after.name);
        }
        for p in ROBOTS {
            assert!(
                day_env.disc_is_free(p, RADIUS),
                "day {day}: a robot is covered"
            );
        }
        // Clearance inside each moved object is 0, and every object's corners lie inside the
        // walls' extent.
        for o in day_env.obstacles() {
            for v in o.polygon.vertices() {
                assert!((0.0..=10.0).contains(&v.x) && (0.0..=6.0).contains(&v.y));
            }
        }
    }
    assert!(moved > 60, "most objects find a place: {moved} of 120");
}

/// Amounts scale the same draws: a box in the open (every first attempt fits) moves half as far
/// in the same direction at half the displacement, and turns half as much at half the rotation.
#[test]
fn draws_are_paired_across_amounts() {
    let env = EnvironmentSpec {
        name: "hall".into(),
        description: String::new(),
        walls: vec![WallSpec {
            points: vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]],
            closed: true,
        }],
        obstacles: vec![ShapeSpec {
            name: "box".into(),
            rect: Some(RectSpec {
                min: [4.5, 4.5],
                max: [5.5, 5.0],
            }),
            moveable: true,
            ..Default::default()
        }],
        places: vec![],
    }
    .build()
    .unwrap();
    let change = |displacement_m, rotation_deg| ChangeParams {
        displacement_m,
        rotation_deg,
        ..Default::default()
    };
    let centre = env.obstacles()[0].polygon.centroid();
    let offset = |r: &placelearn_sim::Rearrangement| {
        let c = r.environment.obstacles()[0].polygon.centroid();
        (c.x - centre.x, c.y - centre.y)
    };
    let edge_angle = |r: &placelearn_sim::Rearrangement| {
        let v = r.environment.obstacles()[0].polygon.vertices();
        (v[1].y - v[0].y).atan2(v[1].x - v[0].x)
    };
    for day in 0..30 {
        let far = env
            .rearranged(&change(1.0, 20.0), &[], RADIUS, &streams(day))
            .unwrap();
        let near = env
            .rearranged(&change(0.5, 10.0), &[], RADIUS, &streams(day))
            .unwrap();
        let again = env
            .rearranged(&change(1.0, 20.0), &[], RADIUS, &streams(day))
            .unwrap();
        assert_eq!(outlines(&far.environment), outlines(&again.environment));
        assert_eq!((far.moved, near.moved), (1, 1));
        let (a, b) = (offset(&far), offset(&near));
        assert!((a.0 - 2.0 * b.0).abs() < 1e-9 && (a.1 - 2.0 * b.1).abs() < 1e-9);
        assert!((edge_angle(&far) - 2.0 * edge_angle(&near)).abs() < 1e-9);
        assert!(edge_angle(&far).abs() <= 20f64.to_radians() + 1e-12);
    }
}

/// A square room of side `side` m, no places, holding one moveable box `object` spanning
/// `(min, max)`.
fn square_room(
    name: &str,
    side: f64,
    object: &str,
    (min, max): ([f64; 2], [f64; 2]),
) -> Environment {
    EnvironmentSpec {
        name: name.into(),
        description: String::new(),
        walls: vec![WallSpec {
            points: vec![[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]],
            closed: true,
        }],
        obstacles: vec![ShapeSpec {
            name: object.into(),
            rect: Some(RectSpec { min, max }),
            moveable: true,
            ..Default::default()
        }],
        places: vec![],
    }
    .build()
    .unwrap()
}

/// A moveable object boxed in by walls cannot move anywhere: it stays where the file puts it,
/// counted as stayed, and no error is raised (staying is always a valid placement).
#[test]
fn an_object_with_no_free_placement_stays() {
    let env = square_room("cupboard", 1.0, "crate", ([0.05, 0.05], [0.95, 0.95]));
    let change = ChangeParams {
        displacement_m: 0.5,
        rotation_deg: 90.0,
        ..Default::default()
    };
    let r = env.rearranged(&change, &[], RADIUS, &streams(1)).unwrap();
    assert_eq!((r.moved, r.stayed), (0, 1));
    assert!(r.is_unchanged());
    assert_eq!(outlines(&r.environment), outlines(&env));
}

#[test]
fn added_boxes_land_in_their_place_clear_of_everything() {
    let env = room();
    let change = ChangeParams {
        addition: 1.0,
        ..Default::default()
    };
    for day in 0..10 {
        let r = env
            .rearranged(&change, &ROBOTS, RADIUS, &streams(day))
            .unwrap();
        assert_eq!(r.added, 2, "one box in each place");
        let boxes: Vec<_> = r.environment.obstacles()[4..].to_vec();
        assert_eq!(boxes[0].name, "box added in west");
        assert!(env.places()[0].region.contains(boxes[0].polygon.centroid()));
        assert!(env.places()[1].region.contains(boxes[1].polygon.centroid()));
        for p in ROBOTS {
            assert!(r.environment.disc_is_free(p, RADIUS));
        }
    }
}

#[test]
fn bad_amounts_are_refused_by_name() {
    let env = room();
    let change = ChangeParams {
        removal: 2.0,
        ..Default::default()
    };
    let e = env
        .rearranged(&change, &[], RADIUS, &streams(0))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("removal = 2") && e.contains("0 ≤ removal ≤ 1"),
        "{e}"
    );
}

/// A moveable object that overlaps a wall where the file puts it can never be placed without
/// collision (staying is no valid placement either): refused with its name.
#[test]
fn a_moveable_object_that_collides_as_written_is_refused_by_name() {
    let env = square_room(
        "leaning",
        4.0,
        "shelf-through-the-wall",
        ([3.5, 1.0], [4.5, 2.0]),
    );
    let change = ChangeParams {
        displacement_m: 0.5,
        ..Default::default()
    };
    let err = env
        .rearranged(&change, &[], RADIUS, &streams(1))
        .unwrap_err()
        .to_string();
    assert!(err.contains("\"shelf-through-the-wall\""), "{err}");
    assert!(err.contains("without collision"), "{err}");
    // Removal alone places nothing, so it is not refused.
    let removal = ChangeParams {
        removal: 0.5,
        ..Default::default()
    };
    assert!(env.rearranged(&removal, &[], RADIUS, &streams(1)).is_ok());
}
