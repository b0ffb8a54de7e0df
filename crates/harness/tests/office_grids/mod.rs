//! Evidence grids of the office of `configs/office.toml` built by a robot whose compass errs
//! (shared by the compass tests and the rotation benchmark): true poses are simulated, the
//! readings are expressed in the believed frame, and the grid is built from them.
#![allow(dead_code)]

use placelearn_grid::{EvidenceGrid, Point2, Pose, build_grid, readings_in_believed_frame};
use placelearn_harness::files::load_environment;
use placelearn_harness::seeds::rng_for;
use placelearn_harness::settings::Settings;
use placelearn_sim::{Compass, Environment, sample_nearby_position, sample_position};
use rand::RngExt;
use std::path::Path;

/// One simulated grid with its ground truth.
#[derive(Debug, Clone)]
pub struct OfficeGrid {
    /// Index into the settings' places.
    pub place: usize,
    /// Scan positions (the first is the grid's centre).
    pub positions: Vec<Point2>,
    /// The turret's base heading, radians.
    pub heading_rad: f64,
    /// The compass error the grid was built with, degrees.
    pub compass_error_deg: f64,
    /// The grid, in the believed frame.
    pub grid: EvidenceGrid,
}

/// The office environment.
pub fn office() -> Environment {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/office.toml");
    load_environment(&path).unwrap()
}

/// The grid the robot builds scanning from `positions` (turret base `heading_rad`) with its
/// compass off by `compass_error_deg`, sonar noise from `noise_seed`.
pub fn grid_at(
    env: &Environment,
    settings: &Settings,
    positions: &[Point2],
    heading_rad: f64,
    compass_error_deg: f64,
    noise_seed: u64,
) -> EvidenceGrid {
    let mut noise = rng_for(noise_seed, &[2]);
    let mut readings = Vec::new();
    for &position in positions {
        for heading_rad in settings.strategy.turret_headings(heading_rad) {
            let pose = Pose {
                position,
                heading_rad,
            };
            readings.extend(
                settings
                    .sonar
                    .scan_ring(env, &settings.robot, pose, &mut noise),
            );
        }
    }
    let believed =
        readings_in_believed_frame(&readings, positions[0], compass_error_deg.to_radians())
            .unwrap();
    build_grid(
        settings.grid.geometry(),
        settings.grid.clamp_log_odds,
        &settings.sensor_model,
        positions[0],
        &believed,
    )
    .unwrap()
}

/// `per_place` grids of each of the settings' places, poses and compass errors drawn from
/// `seed`.
pub fn office_grids(
    env: &Environment,
    settings: &Settings,
    per_place: usize,
    compass: Compass,
    seed: u64,
) -> Vec<OfficeGrid> {
    let mut out = Vec::new();
    for (place_index, name) in settings.protocol.places.iter().enumerate() {
        let place = env.place(name).unwrap();
        for i in 0..per_place {
            let mut rng = rng_for(seed, &[1, place_index as u64, i as u64]);
            let first = sample_position(env, &settings.robot, place, &mut rng).unwrap();
            let heading_rad = rng.random_range(0.0..std::f64::consts::TAU);
            let mut positions = vec![first];
            for _ in 1..settings.strategy.positions {
                positions.push(
                    sample_nearby_position(
                        env,
                        &settings.robot,
                        place,
                        first,
                        settings.strategy.nearby_radius_m,
                        &mut rng,
                    )
                    .unwrap(),
                );
            }
            let compass_error_deg = compass.draw_error_deg(&mut rng);
            let noise_seed = seed ^ (1 + place_index as u64 * 1000 + i as u64);
            let grid = grid_at(
                env,
                settings,
                &positions,
                heading_rad,
                compass_error_deg,
                noise_seed,
            );
            out.push(OfficeGrid {
                place: place_index,
                positions,
                heading_rad,
                compass_error_deg,
                grid,
            });
        }
    }
    out
}
