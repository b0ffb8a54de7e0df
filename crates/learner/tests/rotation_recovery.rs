//! Registration over rotation recovers a known compass error and the robot's displacement on
//! sonar grids of a rectangular room built in the believed frame (readings of `common::Room`).

mod common;

use common::{Room, SplitMix64};
use placelearn_grid::{
    EvidenceGrid, GridGeometry, Point2, SensorModel, build_grid, readings_in_believed_frame,
};
use placelearn_learner::{Metric, PlaceLibrary, RegistrationWindow, RotationWindow};

const ROOM: Room = Room {
    x0: 0.0,
    y0: 0.0,
    x1: 6.3,
    y1: 4.2,
};

/// The room seen from `robot` (range noise 0.15, seeded) by a robot whose compass is off by
/// `error_deg`.
fn believed_grid(room: Room, robot: Point2, error_deg: f64, seed: u64) -> EvidenceGrid {
    let readings = room.noisy_readings(robot, 0.15, &mut SplitMix64(seed));
    let believed = readings_in_believed_frame(&readings, robot, error_deg.to_radians()).unwrap();
    build_grid(geometry(), 4.0, &SensorModel::default(), robot, &believed).unwrap()
}

fn geometry() -> GridGeometry {
    GridGeometry {
        rows: 64,
        cols: 64,
        cell_m: 0.15,
    }
}

/// θ and the position estimate (stored position plus the shift, stored grid world-aligned) of
/// the short-term grid against the stored one.
fn register(
    short: &EvidenceGrid,
    stored: &EvidenceGrid,
    stored_at: Point2,
    window_deg: f64,
) -> (f64, Point2, f64) {
    let metric = Metric::default();
    let window = RegistrationWindow::half_grid(&geometry());
    let rotations = RotationWindow::new(window_deg, 1.0);
    let reg = metric
        .register_rotated(
            &metric.prepare_rotations(short, &rotations).unwrap(),
            &metric.prepare(stored),
            window,
        )
        .unwrap();
    let (dx, dy) = reg.registration.shift_m(&geometry());
    let plain = metric.register_grids(short, stored, window).unwrap();
    assert!(plain.score <= reg.score());
    (
        reg.rotation_deg(),
        Point2::new(stored_at.x + dx, stored_at.y + dy),
        reg.score() - plain.score,
    )
}

#[test]
fn a_known_compass_error_is_recovered_within_one_step() {
    let at = Point2::new(2.1, 1.8);
    let stored = believed_grid(ROOM, at, 0.0, 1);
    for (i, error_deg) in [6.0, -4.5, 8.3, -9.6, 2.2, 0.0].into_iter().enumerate() {
        // The same spot, other range noise, the compass off by `error_deg`.
        let short = believed_grid(ROOM, at, error_deg, 10 + i as u64);
        let (theta, estimate, gain) = register(&short, &stored, at, 10.0);
        // θ undoes the error: the short-term grid turned by θ lines up with the world.
        assert!(
            (theta + error_deg).abs() <= 1.0,
            "error {error_deg}°: θ = {theta}"
        );
        assert!(
            estimate.distance(at) <= 0.15,
            "error {error_deg}°: {estimate:?}"
        );
        if error_deg.abs() > 2.0 {
            assert!(gain > 0.0, "error {error_deg}°: rotation gained nothing");
        }
    }
}

#[test]
fn displaced_views_recover_the_heading_to_a_few_degrees_and_the_position() {
    // Views from all over the room: the grids differ in what they saw, so the best rotation is
    // less sharp than for one spot (measured on these 12 views: mean |error| 1.0°, worst 2.8°).
    let stored_at = Point2::new(2.1, 1.8);
    let stored = believed_grid(ROOM, stored_at, 0.0, 1);
    let mut errors = Vec::new();
    for i in 0..12 {
        let short_at = Point2::new(1.0 + (0.37 * i as f64) % 4.3, 0.9 + (0.29 * i as f64) % 2.4);
        let error_deg = -9.0 + 1.6 * i as f64;
        let seed = 20 + i;
        let (theta, estimate, _) = register(
            &believed_grid(ROOM, short_at, error_deg, seed),
            &stored,
            stored_at,
            12.0,
        );
        errors.push((theta + error_deg).abs());
        // The position is as good as translation-only registration's with a perfect compass
        // (the same readings), within one cell.
        let (_, perfect, _) = register(
            &believed_grid(ROOM, short_at, 0.0, seed),
            &stored,
            stored_at,
            0.0,
        );
        assert!(
            estimate.distance(short_at) <= perfect.distance(short_at) + 0.15,
            "{short_at:?}, error {error_deg}°: {estimate:?}, perfect compass {perfect:?}"
        );
    }
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    let worst = errors.iter().copied().fold(0.0, f64::max);
    assert!(mean <= 1.5 && worst <= 3.5, "heading errors {errors:?}");
}

#[test]
fn with_both_grids_rotated_the_correction_is_the_difference_and_the_shift_turns_with_the_case() {
    let (stored_at, stored_error_deg) = (Point2::new(2.1, 1.8), 10.0);
    let (short_at, short_error_deg) = (Point2::new(3.9, 2.6), -5.0);
    let stored = believed_grid(ROOM, stored_at, stored_error_deg, 1);
    let short = believed_grid(ROOM, short_at, short_error_deg, 2);
    let (theta, unturned, _) = register(&short, &stored, stored_at, 20.0);
    assert!(
        (theta - (stored_error_deg - short_error_deg)).abs() <= 2.0,
        "θ = {theta}"
    );
    // The shift is along the stored grid's axes, turned by its error against the world:
    // turning it back by that error finds the robot, adding it as it is does not.
    let (sx, sy) = (unturned.x - stored_at.x, unturned.y - stored_at.y);
    let (sin, cos) = (-stored_error_deg.to_radians()).sin_cos();
    let world = Point2::new(
        stored_at.x + cos * sx - sin * sy,
        stored_at.y + sin * sx + cos * sy,
    );
    assert!(world.distance(short_at) < 0.2, "{world:?}");
    assert!(unturned.distance(short_at) > 0.25, "{unturned:?}");
}

#[test]
fn the_library_recognises_with_position_and_heading_estimates() {
    let g = geometry();
    let mut library =
        PlaceLibrary::new(Metric::default(), RegistrationWindow::half_grid(&g)).unwrap();
    // A square room elsewhere, and the oblong one.
    let square = Room {
        x0: 20.0,
        y0: 0.0,
        x1: 24.5,
        y1: 4.5,
    };
    let square_at = Point2::new(22.0, 2.0);
    library
        .add(
            "square",
            square_at,
            believed_grid(square, square_at, 0.0, 3),
        )
        .unwrap();
    let at = Point2::new(2.1, 1.8);
    library
        .add("oblong", at, believed_grid(ROOM, at, 0.0, 4))
        .unwrap();
    let found = library
        .recognize_rotated(
            &believed_grid(ROOM, at, -7.0, 5),
            &RotationWindow::new(10.0, 1.0),
        )
        .unwrap();
    assert_eq!((found.place.as_str(), found.case_index), ("oblong", 1));
    assert!(
        (found.heading_correction_deg - 7.0).abs() <= 1.0,
        "{found:?}"
    );
    assert!(found.estimated_position.distance(at) <= 0.15, "{found:?}");
    assert_eq!(found.score, found.registration.score());
    assert_eq!(
        found.heading_correction_deg,
        found.registration.rotation_deg()
    );
}
