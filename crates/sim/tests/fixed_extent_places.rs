//! Places of one fixed extent: every region cut to the part within a radius of its centre.

use placelearn_grid::Point2;
use placelearn_sim::{EnvironmentSpec, PlaceSpec, RectSpec, WallSpec};

fn rooms() -> EnvironmentSpec {
    EnvironmentSpec {
        name: "t".into(),
        description: String::new(),
        walls: vec![WallSpec {
            points: vec![[0.0, 0.0], [10.0, 0.0], [10.0, 4.0], [0.0, 4.0]],
            closed: true,
        }],
        obstacles: vec![],
        places: vec![
            PlaceSpec {
                name: "big".into(),
                polygon: None,
                rect: Some(RectSpec {
                    min: [0.0, 0.0],
                    max: [8.0, 4.0],
                }),
            },
            PlaceSpec {
                name: "narrow".into(),
                polygon: None,
                rect: Some(RectSpec {
                    min: [8.0, 0.0],
                    max: [9.0, 4.0],
                }),
            },
        ],
    }
}

#[test]
fn each_place_is_its_region_within_the_radius_of_its_centre() {
    let env = rooms().build().unwrap();
    let fixed = env.with_places_within(1.0).unwrap();
    let big = &fixed.places()[0].region;
    // A 32-gon of radius 1 inside the big room: its area, about π.
    let area = big.signed_area().abs();
    assert!((area - 3.121_445).abs() < 1e-5, "{area}");
    assert!(big.contains(Point2::new(4.0, 2.0)) && big.contains(Point2::new(4.9, 2.0)));
    assert!(!big.contains(Point2::new(5.1, 2.0)) && !big.contains(Point2::new(1.0, 1.0)));
    // The narrow room keeps only its own width: 1 m wide, at most 2 m long.
    let narrow = &fixed.places()[1].region;
    let area = narrow.signed_area().abs();
    assert!(area < 2.0 && area > 1.8, "{area}");
    let (lo, hi) = narrow.bounds();
    assert!(lo.x >= 8.0 - 1e-12 && hi.x <= 9.0 + 1e-12, "{lo:?} {hi:?}");
    // Walls, obstacles and names are the environment's.
    assert_eq!(fixed.walls(), env.walls());
    assert_eq!(fixed.places()[1].name, "narrow");
}
