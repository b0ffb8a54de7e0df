//! Malformed environments are errors that name the entry and the problem.

use placelearn_sim::{EnvironmentSpec, PlaceSpec, RectSpec, ShapeSpec, WallSpec};

fn base() -> EnvironmentSpec {
    EnvironmentSpec {
        name: "t".into(),
        description: String::new(),
        walls: vec![WallSpec {
            points: vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]],
            closed: true,
        }],
        obstacles: vec![],
        places: vec![PlaceSpec {
            name: "a".into(),
            polygon: None,
            rect: Some(RectSpec {
                min: [1.0, 1.0],
                max: [2.0, 2.0],
            }),
        }],
    }
}

fn err(spec: EnvironmentSpec) -> String {
    spec.build().unwrap_err().to_string()
}

#[test]
fn valid_base_builds() {
    assert_eq!(base().build().unwrap().places().len(), 1);
}

/// An obstacle without the flag stays put; the flag is carried into the built environment and
/// left out when a fixed obstacle is written.
#[test]
fn moveable_defaults_to_false_and_is_kept() {
    let fixed: ShapeSpec =
        serde_json::from_str(r#"{"name": "pillar", "rect": {"min": [1, 1], "max": [1.5, 1.5]}}"#)
            .unwrap();
    assert!(!fixed.moveable);
    assert!(!serde_json::to_string(&fixed).unwrap().contains("moveable"));
    let mut s = base();
    s.obstacles.push(fixed);
    s.obstacles.push(ShapeSpec {
        name: "desk".into(),
        rect: Some(RectSpec {
            min: [2.5, 2.5],
            max: [3.5, 3.0],
        }),
        moveable: true,
        ..Default::default()
    });
    let env = s.build().unwrap();
    let flags: Vec<bool> = env.obstacles().iter().map(|o| o.moveable).collect();
    assert_eq!(flags, [false, true]);
}

#[test]
fn polygon_with_two_points_is_rejected() {
    let mut s = base();
    s.obstacles.push(ShapeSpec {
        name: "sliver".into(),
        polygon: Some(vec![[1.0, 1.0], [2.0, 2.0]]),
        ..Default::default()
    });
    let e = err(s);
    assert!(
        e.contains("obstacles[0]") && e.contains("at least 3 points"),
        "{e}"
    );
}

#[test]
fn place_polygon_with_two_points_is_rejected() {
    let mut s = base();
    s.places[0].rect = None;
    s.places[0].polygon = Some(vec![[1.0, 1.0], [2.0, 2.0]]);
    let e = err(s);
    assert!(
        e.contains("places[0]") && e.contains("at least 3 points"),
        "{e}"
    );
}

#[test]
fn concave_obstacle_is_rejected() {
    let mut s = base();
    s.obstacles.push(ShapeSpec {
        polygon: Some(vec![
            [0.5, 0.5],
            [2.0, 0.5],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.5, 2.0],
        ]),
        ..Default::default()
    });
    assert!(err(s).contains("convex"));
}

#[test]
fn place_outside_walls_is_rejected() {
    let mut s = base();
    s.places[0].rect = Some(RectSpec {
        min: [3.0, 3.0],
        max: [6.0, 6.0],
    });
    let e = err(s);
    assert!(e.contains("outside the walls"), "{e}");
}

#[test]
fn duplicate_place_names_are_rejected() {
    let mut s = base();
    s.places.push(s.places[0].clone());
    let e = err(s);
    assert!(e.contains("places[1]") && e.contains("duplicate"), "{e}");
}

#[test]
fn empty_place_name_is_rejected() {
    let mut s = base();
    s.places[0].name = "  ".into();
    assert!(err(s).contains("non-empty name"));
}

#[test]
fn shape_with_two_kinds_is_rejected() {
    let mut s = base();
    s.obstacles.push(ShapeSpec {
        polygon: Some(vec![[1.0, 1.0], [2.0, 1.0], [2.0, 2.0]]),
        rect: Some(RectSpec {
            min: [1.0, 1.0],
            max: [2.0, 2.0],
        }),
        ..Default::default()
    });
    assert!(err(s).contains("exactly one"));
}

#[test]
fn wall_with_one_point_and_nan_are_rejected() {
    let mut s = base();
    s.walls.push(WallSpec {
        points: vec![[1.0, 1.0]],
        closed: false,
    });
    assert!(err(s).contains("at least 2 points"));
    let mut s = base();
    s.walls.push(WallSpec {
        points: vec![[1.0, f64::NAN], [2.0, 2.0]],
        closed: false,
    });
    assert!(err(s).contains("finite"));
}

#[test]
fn empty_environment_is_rejected() {
    let mut s = base();
    s.walls.clear();
    assert!(err(s).contains("no walls"));
}
