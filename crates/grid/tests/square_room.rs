//! Evidence grids built from exact synthetic readings in an empty square room.

use placelearn_grid::{
    EvidenceGrid, GridGeometry, Point2, SensingStrategy, SensorModel, SonarReading, build_grid,
};

const HALF: f64 = 2.0; // the room spans [-2, 2] × [-2, 2]

/// Distance from `o` along `bearing` to the walls of the square room.
fn wall_distance(o: Point2, bearing: f64) -> f64 {
    let (dx, dy) = (bearing.cos(), bearing.sin());
    let tx = if dx > 1e-12 {
        (HALF - o.x) / dx
    } else if dx < -1e-12 {
        (-HALF - o.x) / dx
    } else {
        f64::INFINITY
    };
    let ty = if dy > 1e-12 {
        (HALF - o.y) / dy
    } else if dy < -1e-12 {
        (-HALF - o.y) / dy
    } else {
        f64::INFINITY
    };
    tx.min(ty)
}

/// One-position readings at `centre`: 45 ring scans 1° apart, nearest wall along the beam axis.
fn readings(centre: Point2) -> Vec<SonarReading> {
    let strategy = SensingStrategy::one_position();
    let mut out = Vec::new();
    for heading in strategy.turret_headings(0.0) {
        for i in 0..16 {
            let bearing = heading + i as f64 * std::f64::consts::TAU / 16.0;
            let origin = Point2::new(
                centre.x + 0.225 * bearing.cos(),
                centre.y + 0.225 * bearing.sin(),
            );
            out.push(SonarReading {
                origin,
                bearing_rad: bearing,
                range_m: wall_distance(origin, bearing),
                halfcone_rad: 12.5f64.to_radians(),
                max_range_m: 6.477,
            });
        }
    }
    out
}

fn grid_at(centre: Point2, readings: &[SonarReading]) -> EvidenceGrid {
    build_grid(
        GridGeometry::default(),
        4.0,
        &SensorModel::default(),
        centre,
        readings,
    )
    .unwrap()
}

fn cell(grid: &EvidenceGrid, x: f64, y: f64) -> (usize, usize) {
    grid.geometry()
        .cell_of(grid.centre(), Point2::new(x, y))
        .unwrap()
}

const TAU_LOG_ODDS: f32 = 1.609_438; // ln 5: certainty 2/3

#[test]
fn walls_occupied_interior_empty_outside_unknown() {
    let centre = Point2::new(0.0, 0.0);
    let grid = grid_at(centre, &readings(centre));
    // Midpoints of the four walls, seen head-on.
    for (x, y) in [(HALF, 0.0), (-HALF, 0.0), (0.0, HALF), (0.0, -HALF)] {
        let (r, c) = cell(&grid, x - 0.01 * x.signum(), y - 0.01 * y.signum());
        assert!(
            grid.log_odds_at(r, c) > TAU_LOG_ODDS,
            "wall at ({x},{y}): {}",
            grid.log_odds_at(r, c)
        );
    }
    // Free space between robot and walls.
    for (x, y) in [(1.0, 0.0), (-1.0, 0.3), (0.2, 1.2), (0.7, -1.0), (1.0, 1.0)] {
        let (r, c) = cell(&grid, x, y);
        assert!(
            grid.log_odds_at(r, c) < -TAU_LOG_ODDS,
            "free at ({x},{y}): {}",
            grid.log_odds_at(r, c)
        );
    }
    // Beyond the walls nothing is known.
    for (x, y) in [(3.5, 0.0), (0.0, -3.5), (4.0, 4.0)] {
        let (r, c) = cell(&grid, x, y);
        assert_eq!(grid.log_odds_at(r, c), 0.0, "behind wall at ({x},{y})");
    }
}

#[test]
fn fusion_order_does_not_matter() {
    let centre = Point2::new(0.3, -0.4);
    let mut rs = readings(centre);
    let a = grid_at(centre, &rs);
    rs.reverse();
    let b = grid_at(centre, &rs);
    for (x, y) in a.log_odds().iter().zip(b.log_odds()) {
        assert!((x - y).abs() < 1e-3, "{x} vs {y}");
    }
}

#[test]
fn more_readings_make_cells_more_certain_and_clamp_holds() {
    let centre = Point2::new(0.0, 0.0);
    let all = readings(centre);
    let few = grid_at(centre, &all[..16]);
    let mut doubled = all[..16].to_vec();
    doubled.extend_from_slice(&all[..16]);
    let more = grid_at(centre, &doubled);
    for (a, b) in few.log_odds().iter().zip(more.log_odds()) {
        assert!(b.abs() >= a.abs() - 1e-6, "{a} -> {b}");
        assert!(b.abs() <= 4.0);
    }
    let strictly_more = few
        .log_odds()
        .iter()
        .zip(more.log_odds())
        .filter(|(a, b)| b.abs() > a.abs() + 0.1)
        .count();
    assert!(
        strictly_more > 100,
        "only {strictly_more} cells gained certainty"
    );
    let many: Vec<_> = all.iter().cycle().take(all.len() * 5).copied().collect();
    let saturated = grid_at(centre, &many);
    assert!(saturated.log_odds().iter().all(|l| l.abs() <= 4.0));
    assert!(saturated.log_odds().contains(&4.0));
}

#[test]
fn bad_readings_are_errors() {
    let centre = Point2::new(0.0, 0.0);
    let mut r = readings(centre)[0];
    for bad in [f64::NAN, -1.0, f64::INFINITY] {
        r.range_m = bad;
        let e = build_grid(
            GridGeometry::default(),
            4.0,
            &SensorModel::default(),
            centre,
            &[r],
        )
        .unwrap_err();
        assert!(e.to_string().contains("range"), "{e}");
    }
}

#[test]
fn bad_parameters_are_errors() {
    let zero = GridGeometry {
        rows: 0,
        ..GridGeometry::default()
    };
    assert!(build_grid(zero, 4.0, &SensorModel::default(), Point2::default(), &[]).is_err());
    let neg = GridGeometry {
        cell_m: -0.1,
        ..GridGeometry::default()
    };
    let e = build_grid(neg, 4.0, &SensorModel::default(), Point2::default(), &[]).unwrap_err();
    assert!(e.to_string().contains("invalid cell_m"), "{e}");
    let model = SensorModel {
        k_empty: 0.7,
        ..SensorModel::default()
    };
    let e = build_grid(GridGeometry::default(), 4.0, &model, Point2::default(), &[]).unwrap_err();
    assert!(e.to_string().contains("0 < k_empty < 0.5"), "{e}");
}
