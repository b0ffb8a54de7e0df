//! Synthetic test grids: sonar scans of rectangular rooms, ray-cast analytically.
#![allow(dead_code)]

use placelearn_grid::{EvidenceGrid, GridGeometry, Point2, SensorModel, SonarReading, build_grid};
use placelearn_learner::SensedCase;

/// An axis-aligned rectangular room, metres.
#[derive(Debug, Clone, Copy)]
pub struct Room {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Room {
    /// Distance from `p` (inside) along bearing `theta` to the nearest wall.
    pub fn ray(&self, p: Point2, theta: f64) -> f64 {
        let (dx, dy) = (theta.cos(), theta.sin());
        let mut t = f64::INFINITY;
        if dx > 1e-12 {
            t = t.min((self.x1 - p.x) / dx);
        } else if dx < -1e-12 {
            t = t.min((self.x0 - p.x) / dx);
        }
        if dy > 1e-12 {
            t = t.min((self.y1 - p.y) / dy);
        } else if dy < -1e-12 {
            t = t.min((self.y0 - p.y) / dy);
        }
        t
    }

    /// The paper's one-position strategy: 45 ring scans of 16 sonars, turret turned 1° apart.
    pub fn readings(&self, robot: Point2) -> Vec<SonarReading> {
        self.noisy_readings(robot, 0.0, &mut SplitMix64(0))
    }

    /// As [`Room::readings`], each range multiplied by `1 + noise·u`, u uniform in [−1, 1].
    pub fn noisy_readings(
        &self,
        robot: Point2,
        noise: f64,
        rng: &mut SplitMix64,
    ) -> Vec<SonarReading> {
        let max_range = 6.477;
        let mut out = Vec::with_capacity(720);
        for scan in 0..45 {
            for sensor in 0..16 {
                let bearing = (scan as f64 + sensor as f64 * 22.5).to_radians();
                let origin =
                    Point2::new(robot.x + 0.2 * bearing.cos(), robot.y + 0.2 * bearing.sin());
                let range =
                    (self.ray(origin, bearing) * (1.0 + noise * rng.symmetric())).min(max_range);
                out.push(SonarReading {
                    origin,
                    bearing_rad: bearing,
                    range_m: range,
                    halfcone_rad: 12.5f64.to_radians(),
                    max_range_m: max_range,
                });
            }
        }
        out
    }

    /// An evidence grid of this room seen from `robot`.
    pub fn grid(&self, geometry: GridGeometry, robot: Point2) -> EvidenceGrid {
        build_grid(
            geometry,
            4.0,
            &SensorModel::default(),
            robot,
            &self.readings(robot),
        )
        .unwrap()
    }
}

/// A small deterministic generator (SplitMix64).
#[derive(Debug, Clone)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [−1, 1).
    pub fn symmetric(&mut self) -> f64 {
        2.0 * self.unit() - 1.0
    }
}

/// `places × per_place` noisy one-position grids of random rectangular rooms (seeded): returns
/// (place index, robot position, grid).
pub fn dataset(
    geometry: GridGeometry,
    places: usize,
    per_place: usize,
    noise: f64,
    seed: u64,
) -> Vec<(usize, Point2, EvidenceGrid)> {
    sensed_dataset(geometry, places, per_place, noise, seed)
        .into_iter()
        .map(|(place, case)| (place, case.position(), case.grid().clone()))
        .collect()
}

/// As [`dataset`], each case with the readings its grid was built from: (place index, case).
pub fn sensed_dataset(
    geometry: GridGeometry,
    places: usize,
    per_place: usize,
    noise: f64,
    seed: u64,
) -> Vec<(usize, SensedCase)> {
    let mut rng = SplitMix64(seed);
    let mut out = Vec::new();
    for place in 0..places {
        let (w, h) = (3.0 + 4.0 * rng.unit(), 3.0 + 4.0 * rng.unit());
        let x0 = 20.0 * place as f64;
        let room = Room {
            x0,
            y0: 0.0,
            x1: x0 + w,
            y1: h,
        };
        for _ in 0..per_place {
            let robot = Point2::new(
                x0 + 0.5 + (w - 1.0) * rng.unit(),
                0.5 + (h - 1.0) * rng.unit(),
            );
            let readings = room.noisy_readings(robot, noise, &mut rng);
            let grid =
                build_grid(geometry, 4.0, &SensorModel::default(), robot, &readings).unwrap();
            out.push((place, SensedCase::new(grid, readings).unwrap()));
        }
    }
    out
}

/// A synthetic room pattern laid directly in log-odds: walls (+3) around an empty (−3) interior
/// with top-left corner (top, left), `h × w` cells; prior elsewhere.
pub fn pattern(geometry: GridGeometry, top: i64, left: i64, h: i64, w: i64) -> EvidenceGrid {
    let (rows, cols) = (geometry.rows as i64, geometry.cols as i64);
    let mut v = vec![0.0f32; geometry.cells()];
    for r in top..top + h {
        for c in left..left + w {
            if r < 0 || c < 0 || r >= rows || c >= cols {
                continue;
            }
            let wall = r == top || r == top + h - 1 || c == left || c == left + w - 1;
            // A pillar makes the pattern asymmetric.
            let pillar = r == top + 2 && c == left + 3;
            v[(r * cols + c) as usize] = if wall || pillar { 3.0 } else { -3.0 };
        }
    }
    EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, v).unwrap()
}

/// Four clearly different rooms (2.5 × 2.5, 6 × 3, 3.5 × 6 and 5 × 5 m, 20 m apart), each seen
/// `per_place` times from within `jitter_m` of its centre with range noise `noise`: (place
/// index, case), place-major.
pub fn distinct_rooms(
    geometry: GridGeometry,
    per_place: usize,
    jitter_m: f64,
    noise: f64,
    seed: u64,
) -> Vec<(usize, SensedCase)> {
    let sizes = [(2.5, 2.5), (6.0, 3.0), (3.5, 6.0), (5.0, 5.0)];
    let mut rng = SplitMix64(seed);
    let mut out = Vec::new();
    for (place, (w, h)) in sizes.into_iter().enumerate() {
        let x0 = 20.0 * place as f64;
        let room = Room {
            x0,
            y0: 0.0,
            x1: x0 + w,
            y1: h,
        };
        for _ in 0..per_place {
            let robot = Point2::new(
                x0 + w / 2.0 + jitter_m * rng.symmetric(),
                h / 2.0 + jitter_m * rng.symmetric(),
            );
            let readings = room.noisy_readings(robot, noise, &mut rng);
            let grid =
                build_grid(geometry, 4.0, &SensorModel::default(), robot, &readings).unwrap();
            out.push((place, SensedCase::new(grid, readings).unwrap()));
        }
    }
    out
}
