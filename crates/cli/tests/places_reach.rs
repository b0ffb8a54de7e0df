//! `placelearn places` on the raw Willow SLAM map writes rooms `placelearn tour` reaches with no
//! hand edit (issue 26): the rooms the robot cannot reach are named in one warning and left
//! out (or, with --keep-unreachable, written under a comment, and then a tour that visits one
//! fails); the room table on stdout has area, centroid and flags; the TOML's polygons are
//! wrapped over lines and load to the segmentation's polygons.

#[macro_use]
mod common;

use common::{TempDir, fails, ok, placelearn, workspace};
use placelearn_harness::files::{load_environment, read_map_environment_file};
use std::path::Path;

const RAW_WILLOW: &str = "configs/maps/willow-2010-02-18-0.10.yaml";

fn raw_willow() -> String {
    workspace().join(RAW_WILLOW).display().to_string()
}

/// The room table's rows of `places` output: name, area, centroid, flags.
fn table(stdout: &str) -> Vec<(String, f64, f64, f64, String)> {
    let mut lines = stdout.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("room") && header.contains("area_m2") && header.contains("x_m"),
        "{stdout}"
    );
    let flags_at = header.find("flags").unwrap();
    lines
        .take_while(|l| l.starts_with("room-"))
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            let number = |i: usize| w[i].parse::<f64>().unwrap();
            let flags = l.get(flags_at..).unwrap_or("").trim().to_string();
            (w[0].to_string(), number(1), number(2), number(3), flags)
        })
        .collect()
}

#[test]
fn places_on_the_raw_willow_map_writes_rooms_every_one_of_which_a_tour_reaches() {
    let dir = TempDir::new("raw-willow-reach");
    let toml = dir.file("rooms.toml");
    let (code, stdout, stderr) = placelearn(&args!("places {} -o {}", raw_willow(), toml));
    assert_eq!(code, 0, "{stderr}");
    let rows = table(&stdout);
    assert!(rows.len() >= 20, "{stdout}");
    let unreachable: Vec<&str> = rows
        .iter()
        .filter(|r| r.4.contains("unreachable"))
        .map(|r| r.0.as_str())
        .collect();
    // This map has rooms behind gaps narrower than the robot: all of them in one warning line,
    // with their areas.
    assert!(!unreachable.is_empty(), "{stdout}");
    let warnings: Vec<&str> = stderr.lines().filter(|l| l.contains("warning")).collect();
    assert_eq!(warnings.len(), 1, "{stderr}");
    for name in &unreachable {
        assert!(
            warnings[0].contains(&format!("{name} (")),
            "{name}: {stderr}"
        );
    }
    assert!(
        warnings[0].contains(&format!(
            "{} of {} rooms cannot be reached",
            unreachable.len(),
            rows.len()
        )) && warnings[0].contains("m²")
            && warnings[0].contains("--keep-unreachable"),
        "{stderr}"
    );
    // Areas and centroids: positive areas, centroids inside the map's 60 m square.
    assert!(
        rows.iter()
            .all(|r| r.1 > 0.0 && (0.0..70.0).contains(&r.2) && (0.0..70.0).contains(&r.3)),
        "{stdout}"
    );
    // The file holds the others, under their names (no renumbering).
    let env = load_environment(Path::new(&toml)).unwrap();
    let names: Vec<&str> = env.places().iter().map(|p| p.name.as_str()).collect();
    let kept: Vec<&str> = rows
        .iter()
        .map(|r| r.0.as_str())
        .filter(|n| !unreachable.contains(n))
        .collect();
    assert_eq!(names, kept);
    // A tour of more stops than rooms visits every room (each next place is one of the least
    // visited): no hand edit, no failure.
    let tour = dir.file("tour.csv");
    let out = placelearn(&args!(
        "tour {} --stops {} --seed 3 -o {}",
        toml,
        kept.len() + 2,
        tour
    ));
    assert_eq!(out.0, 0, "{}", out.2);
    let text = std::fs::read_to_string(&tour).unwrap();
    for name in &kept {
        assert!(text.contains(&format!(",{name},")), "{name} not visited");
    }
    // Short tours from many starting rooms (the first stop is drawn at random).
    for seed in 1..=12 {
        ok(args!("tour {} --stops 3 --seed {} -o {}", toml, seed, tour));
    }

    // Kept, the unreachable rooms are marked in the file, and a tour into one fails: the
    // check and the tour's paths are one rule.
    let marked = dir.file("marked.toml");
    let (code, _, stderr) = placelearn(&args!(
        "places {} -o {} --keep-unreachable",
        raw_willow(),
        marked
    ));
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("under a comment"), "{stderr}");
    let text = std::fs::read_to_string(&marked).unwrap();
    assert_eq!(
        text.matches("# unreachable for the robot").count(),
        unreachable.len(),
        "{text}"
    );
    let into = format!("{},{}", kept[0], unreachable[0]);
    let e = fails(args!(
        "tour {} --places {} --stops 4 -o {}",
        marked,
        into,
        tour
    ));
    assert!(
        e.contains("no collision-free path") && e.contains(unreachable[0]),
        "{e}"
    );
}

#[test]
fn the_rooms_toml_wraps_its_points_and_loads_to_the_segmentations_polygons() {
    let dir = TempDir::new("raw-willow-wrap");
    let toml = dir.file("rooms.toml");
    let stdout = ok(args!(
        "places {} -o {} --keep-unreachable",
        raw_willow(),
        toml
    ));
    let text = std::fs::read_to_string(&toml).unwrap();
    // Editable: no line wider than a screen but those naming the map's path, points a few to
    // a line.
    let longest = text
        .lines()
        .filter(|l| !l.contains(RAW_WILLOW.trim_start_matches("configs/")))
        .map(|l| l.chars().count())
        .max()
        .unwrap();
    assert!(longest <= 100, "a line of {longest} characters");
    assert!(text.contains("polygon = [\n    ["), "{}", &text[..600]);
    // The polygons the file holds are those the segmentation traces (a bare map loads with the
    // same segmentation), to the millimetre the file rounds to.
    let written = read_map_environment_file(Path::new(&toml)).unwrap();
    let bare = load_environment(&workspace().join(RAW_WILLOW)).unwrap();
    assert_eq!(written.places.len(), bare.places().len(), "{stdout}");
    for (w, b) in written.places.iter().zip(bare.places()) {
        assert_eq!(w.name, b.name);
        let points = w.polygon.as_ref().unwrap();
        let vertices = b.region.vertices();
        assert_eq!(points.len(), vertices.len(), "{}", w.name);
        for (p, v) in points.iter().zip(vertices) {
            assert!(
                (p[0] - v.x).abs() <= 5e-4 && (p[1] - v.y).abs() <= 5e-4,
                "{}: {p:?} vs {v:?}",
                w.name
            );
        }
    }
    // Flags: the map's spray wedges and its merged corridor-and-lab areas are named.
    let rows = table(&stdout);
    assert!(
        rows.iter()
            .any(|r| r.4.contains("thin wedge: sensor spray?")),
        "{stdout}"
    );
    assert!(
        rows.iter()
            .any(|r| r.4.contains("corridor and open areas in one?") && r.1 > 300.0),
        "{stdout}"
    );
}

#[test]
fn a_truth_image_of_another_size_is_refused_before_anything_is_written() {
    let dir = TempDir::new("truth-size");
    let labels = dir.0.join("small.pgm");
    let mut pgm = b"P5\n4 3\n255\n".to_vec();
    pgm.extend([0u8; 12]);
    std::fs::write(&labels, pgm).unwrap();
    let toml = dir.file("rooms.toml");
    let e = fails(args!(
        "places {} -o {} --truth {}",
        raw_willow(),
        toml,
        labels.display()
    ));
    assert!(
        e.contains("small.pgm") && e.contains("4 × 3") && e.contains("566 × 608"),
        "{e}"
    );
    assert!(!Path::new(&toml).exists() && !dir.0.join("rooms.png").exists());
}

#[test]
fn the_hand_drawn_willow_rooms_score_every_method() {
    let dir = TempDir::new("truth-willow");
    let toml = dir.file("rooms.toml");
    let root = workspace();
    let map = root.join("configs/maps/willow-full-0.10.yaml");
    let truth = root.join("configs/maps/willow-full-rooms.png");
    // (method, the line's figures: docs/DECISIONS.md §11).
    for (method, figures) in [
        (
            "door-width",
            "48 true rooms, 62 found, 40 matched at IoU ≥ 0.5: recall 0.833, precision 0.645",
        ),
        (
            "auto",
            "48 true rooms, 46 found, 24 matched at IoU ≥ 0.5: recall 0.500, precision 0.522",
        ),
        (
            "two-scale",
            "48 true rooms, 68 found, 42 matched at IoU ≥ 0.5: recall 0.875, precision 0.618",
        ),
    ] {
        let out = ok(args!(
            "places {} -o {} --method {} --truth {}",
            map.display(),
            toml,
            method,
            truth.display()
        ));
        assert!(out.contains(figures), "{method}: {out}");
    }
}
