//! The real Willow Garage maps (configs/maps): both load as environments, noise-free simulated
//! ranges agree with distances measured on the raster, automatic places find the rooms, and an
//! experiment can name a bare map as its environment.

mod common;

use placelearn_grid::Point2;
use placelearn_harness::experiment::{Experiment, Scale};
use placelearn_harness::files::load_environment;
use placelearn_harness::files::load_occupancy_map;
use placelearn_harness::ops::{RoomChecks, write_automatic_places};
use placelearn_sim::{
    Environment, MapGeometryOptions, OccupancyMap, RobotSpec, SegmentationMethod,
    SegmentationParams, UnknownCells, sample_position,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

fn willow(name: &str) -> PathBuf {
    common::root().join(format!("configs/maps/{name}.yaml"))
}

const FULL: &str = "willow-full-0.10";
const SLAM: &str = "willow-2010-02-18-0.10";

#[test]
fn both_willow_maps_load_as_environments_with_rooms() {
    for (name, size) in [(FULL, (584, 526)), (SLAM, (566, 608))] {
        let env = load_environment(&willow(name)).unwrap();
        let (map, unknown) = env.occupancy_map().unwrap();
        assert_eq!((map.width(), map.height()), size, "{name}");
        assert_eq!(unknown, UnknownCells::Obstacle);
        assert_eq!(env.name(), name);
        // Thousands of traced wall segments, and the places of the automatic segmentation.
        assert!(
            (3000..12000).contains(&env.walls().len()),
            "{name}: {}",
            env.walls().len()
        );
        assert!(
            env.places().len() >= 30,
            "{name}: {} places",
            env.places().len()
        );
        assert!(env.places().iter().all(|p| p.name.starts_with("room-")));
        // The geometry lies on the map (origin 0, 0.1 m pixels).
        let (lo, hi) = env.bounds();
        assert!(lo.x >= 0.0 && lo.y >= 0.0, "{lo:?}");
        assert!(
            hi.x <= size.0 as f64 * 0.1 + 1e-6 && hi.y <= size.1 as f64 * 0.1 + 1e-6,
            "{hi:?}"
        );
    }
}

/// Distance along the ray from `o` at `bearing` to the first solid pixel of the raster (exact
/// grid traversal), or `None` within `max_m`.
fn raster_distance(map: &OccupancyMap, o: Point2, bearing: f64, max_m: f64) -> Option<f64> {
    let res = map.resolution();
    let (u, v) = map.world_to_image(o);
    // Image axes: u east, v south (unrotated map).
    let (du, dv) = (bearing.cos(), -bearing.sin());
    let (mut c, mut r) = (u.floor() as i64, v.floor() as i64);
    let step = |d: f64| if d > 0.0 { 1 } else { -1 };
    let (sc, sr) = (step(du), step(dv));
    let next = |p: f64, cell: i64, d: f64| {
        if d > 0.0 {
            (cell as f64 + 1.0 - p) / d
        } else if d < 0.0 {
            (p - cell as f64) / -d
        } else {
            f64::INFINITY
        }
    };
    let (mut tu, mut tv) = (next(u, c, du), next(v, r, dv));
    let (dtu, dtv) = (1.0 / du.abs(), 1.0 / dv.abs());
    let mut t = 0.0;
    while t * res <= max_m {
        if c < 0 || r < 0 || c >= map.width() as i64 || r >= map.height() as i64 {
            return None;
        }
        if UnknownCells::Obstacle.is_solid(map.cell(c as usize, r as usize)) {
            return Some(t * res);
        }
        if tu < tv {
            t = tu;
            tu += dtu;
            c += sc;
        } else {
            t = tv;
            tv += dtv;
            r += sr;
        }
    }
    None
}

/// Rays from random free poses in the map's rooms: (simulated distance, raster distance,
/// grazing angle) for every ray that hits within 6 m.
fn ray_pairs(env: &Environment, rays: usize) -> Vec<(f64, f64, f64)> {
    let (map, _) = env.occupancy_map().unwrap();
    let robot = RobotSpec::nomad_200();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut out = Vec::new();
    let places = env.places();
    while out.len() < rays {
        let place = &places[rng.random_range(0..places.len())];
        let Ok(p) = sample_position(env, &robot, place, &mut rng) else {
            continue;
        };
        for _ in 0..16 {
            let bearing = rng.random_range(0.0..std::f64::consts::TAU);
            let sim = env.cast_ray(p, bearing, 6.0);
            let raster = raster_distance(map, p, bearing, 6.0);
            if let (Some(s), Some(r)) = (sim, raster) {
                out.push((s.distance_m, r, s.grazing_rad));
            }
        }
    }
    out
}

/// The Willow map with walls simplified within `tolerance_px`, places found automatically.
fn willow_with_tolerance(tolerance_px: f64) -> Environment {
    let dir = common::scratch("willow-tolerance");
    let path = dir.join("willow.toml");
    let text = format!(
        "map = {:?}\nsimplify_tolerance_px = {tolerance_px}\n[segmentation]\nmethod = \"door-width\"\n",
        willow(FULL).display().to_string()
    );
    std::fs::write(&path, text).unwrap();
    load_environment(&path).unwrap()
}

#[test]
fn unsimplified_walls_are_exactly_the_raster() {
    let env = willow_with_tolerance(0.0);
    let pairs = ray_pairs(&env, 2000);
    let worst = pairs.iter().map(|p| (p.0 - p.1).abs()).fold(0.0, f64::max);
    assert!(
        worst < 1e-3,
        "worst |Δ| {worst} m over {} rays",
        pairs.len()
    );
}

#[test]
fn noise_free_ranges_agree_with_the_raster() {
    // The traced walls lie within the Douglas–Peucker tolerance (1 px) of the raster's solid
    // boundary: H = 0.1 m at 0.1 m pixels. A ray meeting a wall at grazing angle θ then differs
    // by about H / sin θ; for rays that echo (θ > 30°) at most 2H = 0.2 m.
    let env = load_environment(&willow(FULL)).unwrap();
    let h_m = MapGeometryOptions::default().simplify_tolerance_px * 0.1;
    let pairs = ray_pairs(&env, 4000);
    let echoing: Vec<&(f64, f64, f64)> =
        pairs.iter().filter(|p| p.2 > 30f64.to_radians()).collect();
    assert!(echoing.len() > 2000, "{}", echoing.len());
    let within = echoing
        .iter()
        .filter(|&&&(s, r, g)| (s - r).abs() <= h_m / g.sin() + 1e-3)
        .count();
    let mut errors: Vec<f64> = echoing.iter().map(|p| (p.0 - p.1).abs()).collect();
    errors.sort_by(f64::total_cmp);
    let median = errors[errors.len() / 2];
    let p95 = errors[errors.len() * 95 / 100];
    eprintln!(
        "{} echoing rays: {within} within H/sin θ; median |Δ| {median:.4} m, 95th percentile {p95:.4} m, max {:.4} m",
        echoing.len(),
        errors[errors.len() - 1]
    );
    // The few rays beyond the bound pass where simplification thinned a feature one or two
    // pixels wide (laser spray, chair legs) so that the ray slips through.
    assert!(
        within as f64 >= 0.97 * echoing.len() as f64,
        "{within} of {}",
        echoing.len()
    );
    assert!(median <= 0.03, "median {median}");
    assert!(p95 <= 2.0 * h_m, "95th percentile {p95}");
}

#[test]
fn automatic_places_find_the_willow_rooms_and_draw_them() {
    let dir = common::scratch("willow-places");
    let (toml_out, png_out) = (dir.join("places.toml"), dir.join("places.png"));
    let written = write_automatic_places(
        &willow(FULL),
        &SegmentationParams {
            method: SegmentationMethod::DoorWidth,
            ..Default::default()
        },
        1.0,
        &RoomChecks::default(),
        &toml_out,
        &png_out,
    )
    .unwrap();
    let found = &written.found;
    let rooms = found.segmentation.rooms.len();
    eprintln!("willow-full: {rooms} rooms");
    assert!((50..=80).contains(&rooms), "{rooms} rooms");
    // Neighbouring offices on the north side, and the corridor in front of them, are three
    // different rooms (pixel positions read off the map).
    let labels = &found.segmentation.labels;
    let at = |c: usize, r: usize| labels.labels[r * labels.width + c];
    let (office_a, office_b, corridor) = (at(140, 60), at(180, 65), at(160, 92));
    assert!(
        office_a != 0 && office_b != 0 && corridor != 0,
        "{office_a} {office_b} {corridor}"
    );
    assert!(office_a != office_b && office_b != corridor && office_a != corridor);
    // The TOML is an environment file naming the map: it loads, with the same places.
    let env = load_environment(&toml_out).unwrap();
    let kept = written.written.iter().filter(|w| **w).count();
    assert_eq!(env.places().len(), kept);
    assert_eq!(env.places()[0].name, "room-1");
    let png = std::fs::read(&png_out).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
}

#[test]
fn an_experiment_can_name_a_bare_map() {
    let dir = common::scratch("willow-experiment");
    let path = dir.join("willow.toml");
    std::fs::write(
        &path,
        format!(
            "name = \"willow\"\ntitle = \"t\"\nenvironment = {:?}\nseed = 1\n[settings.protocol]\nplaces = [\"room-2\", \"room-3\"]\ngrids_per_place = 2\nruns = 2\nn_train = 2\nn_test = 1\n",
            willow(FULL).display().to_string()
        ),
    )
    .unwrap();
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    assert_eq!(exp.environment.path(), Some(willow(FULL).as_path()));
    // Every place the segmentation found has a collision-free pose for the Nomad.
    let env = load_environment(exp.environment.path().unwrap()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for place in env.places() {
        sample_position(&env, &RobotSpec::nomad_200(), place, &mut rng)
            .unwrap_or_else(|e| panic!("{}: {e}", place.name));
    }
}

#[test]
fn the_slam_map_loads_directly_from_its_yaml() {
    let map = load_occupancy_map(&willow(SLAM)).unwrap();
    let (free, occupied, unknown) = map.counts();
    assert_eq!(free + occupied + unknown, 566 * 608);
    assert!(
        occupied > 0 && free > 100_000,
        "{free} {occupied} {unknown}"
    );
}
