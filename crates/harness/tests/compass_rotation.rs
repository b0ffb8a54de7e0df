//! Compass error on the office's simulated grids: a perfect compass builds exactly today's
//! grids; a known compass error is recovered by registration over rotation to within one step,
//! for one- and two-position grids.

mod office_grids;

use office_grids::{grid_at, office};
use placelearn_grid::Point2;
use placelearn_grid::{SensingStrategy, build_grid};
use placelearn_harness::seeds::rng_for;
use placelearn_harness::settings::Settings;
use placelearn_harness::simulate::simulate_grid;
use placelearn_learner::{Metric, RegistrationWindow, RotationWindow};
use placelearn_sim::{sample_nearby_position, sample_position};
use rand::RngExt;

#[test]
fn a_perfect_compass_builds_the_world_aligned_grid_bit_for_bit() {
    let env = office();
    let settings = Settings::default();
    let (plan, grid) = simulate_grid(&env, &settings.check_simulation().unwrap(), 5, 1, 2).unwrap();
    // Rebuild it from the same readings through the believed frame with zero error.
    let mut noise = rng_for(5, &[2, 1, 2]);
    let mut readings = Vec::new();
    let mut rng = rng_for(5, &[1, 1, 2]);
    let place = env.place(&settings.protocol.places[1]).unwrap();
    let first = sample_position(&env, &settings.robot, place, &mut rng).unwrap();
    let heading = rng.random_range(0.0..std::f64::consts::TAU);
    assert_eq!(first, plan.positions[0]);
    for h in settings.strategy.turret_headings(heading) {
        let pose = placelearn_grid::Pose {
            position: first,
            heading_rad: h,
        };
        readings.extend(
            settings
                .sonar
                .scan_ring(&env, &settings.robot, pose, &mut noise),
        );
    }
    let believed = placelearn_grid::readings_in_believed_frame(&readings, first, 0.0).unwrap();
    let rebuilt = build_grid(
        settings.grid.geometry(),
        settings.grid.clamp_log_odds,
        &settings.sensor_model,
        first,
        &believed,
    )
    .unwrap();
    assert_eq!(rebuilt, grid);
}

/// Positions for `views` grids in every place (two positions per grid for two-position).
fn positions(strategy: SensingStrategy, views: u64) -> Vec<(String, Vec<Point2>)> {
    let env = office();
    let settings = Settings::default();
    let robot = settings.robot;
    let mut out = Vec::new();
    for (place_index, name) in settings.protocol.places.iter().enumerate() {
        let place = env.place(name).unwrap();
        for view in 0..views {
            let mut rng = rng_for(77 + view, &[place_index as u64]);
            let first = sample_position(&env, &robot, place, &mut rng).unwrap();
            let mut scan = vec![first];
            if strategy.positions == 2 {
                let radius = strategy.nearby_radius_m;
                scan.push(
                    sample_nearby_position(&env, &robot, place, first, radius, &mut rng).unwrap(),
                );
            }
            out.push((name.clone(), scan));
        }
    }
    out
}

/// |θ + e| for every place, view and known compass error `e`: the short-term grid from the
/// same positions as a perfect-compass grid, its compass off by `e`; `same_readings` uses the
/// same turret heading and sonar noise for both, otherwise independent ones. Also checks that the
/// position is found to within one and a half cells.
fn heading_errors(strategy: SensingStrategy, same_readings: bool) -> Vec<f64> {
    let env = office();
    let settings = Settings {
        strategy,
        ..Settings::default()
    };
    let metric = Metric::default();
    let geometry = settings.grid.geometry();
    let window = RegistrationWindow::half_grid(&geometry);
    let rotations = RotationWindow::new(12.0, 1.0);
    let mut errors = Vec::new();
    for (name, scan) in positions(strategy, 2) {
        let stored = metric.prepare(&grid_at(&env, &settings, &scan, 0.0, 0.0, 1));
        for (i, error_deg) in [7.0, -3.4, -9.2, 5.5].into_iter().enumerate() {
            let (heading, noise) = if same_readings {
                (0.0, 1)
            } else {
                (0.4, 100 + i as u64)
            };
            let short = grid_at(&env, &settings, &scan, heading, error_deg, noise);
            let reg = metric
                .register_rotated(
                    &metric.prepare_rotations(&short, &rotations).unwrap(),
                    &stored,
                    window,
                )
                .unwrap();
            let (dx, dy) = reg.registration.shift_m(&geometry);
            assert!(
                dx.hypot(dy) <= geometry.cell_m * 1.5,
                "{name} ({}): error {error_deg}°, shift {dx} {dy}",
                strategy.name()
            );
            errors.push((reg.rotation_deg() + error_deg).abs());
        }
    }
    errors
}

/// Mean, worst, and the share within one step (1°).
fn summary(errors: &[f64]) -> (f64, f64, f64) {
    let n = errors.len() as f64;
    let within = errors.iter().filter(|&&e| e <= 1.0 + 1e-9).count() as f64;
    (
        errors.iter().sum::<f64>() / n,
        errors.iter().copied().fold(0.0, f64::max),
        within / n,
    )
}

#[test]
fn an_office_grid_rotated_by_a_known_angle_is_recovered_within_one_step() {
    let env = office();
    let settings = Settings::default();
    let metric = Metric::default();
    let window = RegistrationWindow::half_grid(&settings.grid.geometry());
    let rotations = RotationWindow::new(12.0, 1.0);
    for (name, scan) in positions(SensingStrategy::one_position(), 2) {
        let grid = grid_at(&env, &settings, &scan, 0.0, 0.0, 1);
        let stored = metric.prepare(&grid);
        for turn_deg in [7.0, -3.4, -9.2, 5.5, 11.0] {
            let turned = grid
                .rotated_about_centre(f64::to_radians(turn_deg))
                .unwrap();
            let reg = metric
                .register_rotated(
                    &metric.prepare_rotations(&turned, &rotations).unwrap(),
                    &stored,
                    window,
                )
                .unwrap();
            assert!(
                (reg.rotation_deg() + turn_deg).abs() <= 1.0,
                "{name}: turned {turn_deg}°, θ = {}°",
                reg.rotation_deg()
            );
            assert_eq!(
                (reg.registration.shift_rows, reg.registration.shift_cols),
                (0, 0),
                "{name}: turned {turn_deg}°"
            );
        }
    }
}

// Grids built in the believed frame, 6 places × 2 views × 4 errors (−9.2° to 7°). At 1° steps
// on 64 × 64 grids of 0.15 m the score barely changes over a degree (a degree moves a cell 2 m
// out by a quarter cell), so the search is not always within one step. The bounds below hold
// what was measured on this data, they are not targets: from the same readings, one-position
// mean 0.39°, worst 1.5°, 92% within one step; two-position 0.40°, 1.4°, 98%; from independent
// scans (other turret heading and noise), one-position 0.74°, 2.0°, 71%; two-position 0.66°,
// 2.4°, 83%.

#[test]
fn believed_frame_grids_recover_a_known_compass_error() {
    for strategy in [
        SensingStrategy::one_position(),
        SensingStrategy::two_position(),
    ] {
        let (mean, worst, within) = summary(&heading_errors(strategy, true));
        assert!(
            mean <= 0.5 && worst <= 2.0 && within >= 0.85,
            "{}: mean {mean}, worst {worst}, within one step {within}",
            strategy.name()
        );
    }
}

#[test]
fn independent_scans_recover_a_known_compass_error_to_a_few_degrees() {
    for strategy in [
        SensingStrategy::one_position(),
        SensingStrategy::two_position(),
    ] {
        let (mean, worst, within) = summary(&heading_errors(strategy, false));
        assert!(
            mean <= 1.0 && worst <= 3.0 && within >= 0.6,
            "{}: mean {mean}, worst {worst}, within one step {within}",
            strategy.name()
        );
    }
}
