//! Tours through the office: deterministic for a seed, collision-free stops, and odometry that
//! is the true displacement without drift.

mod common;

use placelearn_harness::{
    files::load_environment,
    settings::{Settings, TourSettings},
    simulate::simulate_tour,
};

fn office_tour(
    stops: usize,
    seed: u64,
    index: u64,
) -> (
    placelearn_sim::Environment,
    placelearn_harness::simulate::Tour,
) {
    let env = load_environment(&common::office()).unwrap();
    let settings = Settings::default().check_simulation().unwrap();
    let tour = TourSettings {
        stops,
        ..TourSettings::default()
    };
    let places: Vec<usize> = (0..env.places().len()).collect();
    let t = simulate_tour(&env, &settings, &tour, &places, seed, index).unwrap();
    (env, t)
}

#[test]
fn a_tour_is_deterministic_for_its_seed_and_index() {
    let (_, a) = office_tour(6, 11, 0);
    let (_, b) = office_tour(6, 11, 0);
    let (_, c) = office_tour(6, 11, 1);
    assert_eq!(a.true_places(), b.true_places());
    for (x, y) in a.stops.iter().zip(&b.stops) {
        assert_eq!(x.plan, y.plan);
        assert_eq!(x.path_m.to_bits(), y.path_m.to_bits());
        assert_eq!(x.grid, y.grid);
    }
    let d = TourSettings::default();
    assert_eq!(a.odometry(&d), b.odometry(&d));
    assert_ne!(
        a.stops.iter().map(|s| s.position()).collect::<Vec<_>>(),
        c.stops.iter().map(|s| s.position()).collect::<Vec<_>>()
    );
}

#[test]
fn stops_are_collision_free_in_their_place_and_the_route_moves() {
    let (env, t) = office_tour(10, 3, 0);
    let radius = placelearn_sim::RobotSpec::nomad_200().radius_m;
    assert_eq!(t.stops.len(), 10);
    for (i, s) in t.stops.iter().enumerate() {
        let p = s.position();
        assert!(env.disc_is_free(p, radius), "stop {i} at {p:?}");
        assert!(env.places()[s.place].region.contains(p), "stop {i}");
        if i > 0 {
            assert_ne!(s.place, t.stops[i - 1].place, "the route stays at stop {i}");
            // Never shorter than the straight line (less the raster's end allowance).
            let straight = p.distance(t.stops[i - 1].position());
            assert!(
                s.path_m > straight - 0.15,
                "stop {i}: {} < {straight}",
                s.path_m
            );
        }
    }
    let mut seen: Vec<usize> = t.true_places();
    seen.sort();
    seen.dedup();
    assert!(seen.len() >= 5, "{seen:?}");
}

#[test]
fn zero_drift_is_the_true_displacement_and_drift_grows_with_its_setting() {
    let (_, t) = office_tour(6, 5, 0);
    let none = TourSettings {
        drift_translation: 0.0,
        drift_heading_deg: 0.0,
        ..TourSettings::default()
    };
    let error = |drift: &TourSettings| -> f64 {
        let odo = t.odometry(drift);
        t.stops
            .iter()
            .enumerate()
            .skip(1)
            .map(|(i, s)| {
                let (a, b) = (t.stops[i - 1].position(), s.position());
                let (dx, dy) = odo[i];
                ((b.x - a.x - dx).powi(2) + (b.y - a.y - dy).powi(2)).sqrt()
            })
            .sum()
    };
    let odo = t.odometry(&none);
    for (i, s) in t.stops.iter().enumerate().skip(1) {
        let a = t.stops[i - 1].position();
        assert_eq!(odo[i], (s.position().x - a.x, s.position().y - a.y));
    }
    assert_eq!(odo[0], (0.0, 0.0));
    let small = error(&TourSettings {
        drift_translation: 0.05,
        drift_heading_deg: 0.0,
        ..none
    });
    let large = error(&TourSettings {
        drift_translation: 0.15,
        drift_heading_deg: 0.0,
        ..none
    });
    assert!(small > 0.0);
    // The same deviates scaled: three times the drift, three times the error.
    assert!((large / small - 3.0).abs() < 1e-9, "{small} {large}");
}

#[test]
fn a_tour_of_the_real_willow_floor_redraws_stops_it_cannot_drive_to() {
    // The rooms found on the Willow Garage map hold pockets the Nomad's disc cannot reach from
    // the corridors; a stop drawn in one is drawn again, so a long tour through many rooms gets
    // a collision-free path for every leg.
    let map = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs/maps/willow-full-0.10.yaml");
    let env = load_environment(&map).unwrap();
    let settings = Settings::default().check_simulation().unwrap();
    let tour = TourSettings {
        stops: 40,
        ..TourSettings::default()
    };
    let places: Vec<usize> = (0..env.places().len())
        .filter(|&p| env.places()[p].name != "room-54")
        .step_by(3)
        .collect();
    let t = simulate_tour(&env, &settings, &tour, &places, 2027, 0).unwrap();
    assert_eq!(t.stops.len(), 40);
    for (i, s) in t.stops.iter().enumerate().skip(1) {
        assert!(s.path_m.is_finite() && s.path_m > 0.0, "stop {i}");
        assert!(
            env.places()[s.place].region.contains(s.position()),
            "stop {i}"
        );
    }
}

#[test]
fn a_tours_readings_rebuild_its_grids_and_read_back_as_a_recorded_tour() {
    use placelearn_harness::files::parse_recorded_tour;
    use placelearn_harness::simulate::recorded_tour_text;
    let (env, t) = office_tour(4, 5, 0);
    let settings = Settings::default().check_simulation().unwrap();
    let readings = t.readings(&env, &settings);
    for (stop, r) in t.stops.iter().zip(&readings) {
        assert_eq!(stop.plan.grid(&settings, r).unwrap(), stop.grid);
    }
    let drift = TourSettings::default();
    let text = recorded_tour_text(&env, &settings, &t, &drift);
    let stops = parse_recorded_tour(
        std::path::Path::new("t.csv"),
        text.as_bytes(),
        settings.robot(),
        settings.sonar(),
    )
    .unwrap();
    assert_eq!(stops.len(), 4);
    for ((stop, recorded), odometry) in t.stops.iter().zip(&stops).zip(t.odometry(&drift)) {
        // Odometry in full precision; readings to six decimals.
        assert_eq!(recorded.odometry_m, odometry);
        assert_eq!(
            recorded.case.place.as_deref(),
            Some(env.places()[stop.place].name.as_str())
        );
        assert!(recorded.case.first_position.distance(stop.position()) < 1e-6);
        let grid = settings
            .build_grid(recorded.case.first_position, &recorded.case.readings)
            .unwrap();
        let diff = grid
            .log_odds()
            .iter()
            .zip(stop.grid.log_odds())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        assert!(diff < 1e-4, "stop grid differs by {diff}");
    }
}
