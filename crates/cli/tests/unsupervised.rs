//! `placelearn tour` and `placelearn learn`: outputs that parse and make sense; bad input gives
//! one-line errors naming the key and its allowed range.

#[macro_use]
mod common;

use common::{TempDir, fails, office, ok};

#[test]
fn tour_writes_a_truth_table_of_one_row_per_stop_with_pose_and_odometry() {
    let dir = TempDir::new("tour");
    let (recorded, csv) = (dir.file("recorded.csv"), dir.file("tour.csv"));
    ok(args!(
        "tour {} --stops 5 --seed 3 -o {} --truth {}",
        office(),
        recorded,
        csv
    ));
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "stop,place,x_m,y_m,heading_deg,path_m,odometry_dx_m,odometry_dy_m"
    );
    assert_eq!(lines.len(), 6);
    let first: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(
        (first[0], first[5], first[6], first[7]),
        ("0", "0", "0", "0")
    );
    for l in &lines[2..] {
        let path: f64 = l.split(',').nth(5).unwrap().parse().unwrap();
        assert!(path > 0.0, "{l}");
    }
    // Same seed, same tour.
    let again = dir.file("again.csv");
    ok(args!(
        "tour {} --stops 5 --seed 3 -o {} --truth {}",
        office(),
        dir.file("recorded-again.csv"),
        again
    ));
    assert_eq!(text, std::fs::read_to_string(&again).unwrap());
}

#[test]
fn learn_writes_a_node_link_map_and_prints_the_evaluation() {
    let dir = TempDir::new("learn");
    let map = dir.file("map.json");
    let plot = dir.file("map.svg");
    let out = ok(args!(
        "learn {} --stops 6 --seed 2 --threshold 1.5 --map {} --plot {}",
        office(),
        map,
        plot
    ));
    assert!(out.contains("wall time per stop: "), "{out}");
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(
        svg.contains("blue discs: the learned places"),
        "legend in words"
    );
    assert!(svg.contains("Map learned on a tour of 6 stops (threshold 1.5)"));
    // One disc per place: six places, each numbered.
    assert!(svg.matches("<circle").count() >= 6, "{}", svg.len());
    // Threshold above every normalised score: every stop is a place of its own.
    assert!(out.contains("places found: 6"), "{out}");
    assert!(out.contains("purity: 1.000"), "{out}");
    let graph: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&map).unwrap()).unwrap();
    assert_eq!(graph["directed"], serde_json::json!(false));
    assert_eq!(graph["nodes"].as_array().unwrap().len(), 6);
    assert_eq!(graph["links"].as_array().unwrap().len(), 5);
    let one = ok(args!(
        "learn {} --stops 6 --seed 2 --threshold -1.5 --expectations",
        office()
    ));
    assert!(one.contains("places found: 1 "), "{one}");
}

#[test]
fn bad_tour_and_learning_values_are_one_line_errors() {
    let dir = TempDir::new("learn-bad");
    let e = fails(args!(
        "tour {} --stops 0 -o {}",
        office(),
        dir.file("t.csv")
    ));
    assert!(
        e.contains("tour.stops = 0") && e.contains("1 to 100000"),
        "{e}"
    );
    let e = fails(args!("learn {} --drift-translation 3", office()));
    assert!(
        e.contains("tour.drift_translation = 3") && e.contains("allowed"),
        "{e}"
    );
    let e = fails(args!("learn {} --threshold 7", office()));
    assert!(e.contains("unsupervised.threshold = 7"), "{e}");
    let e = fails(args!("learn {}", dir.file("missing.toml")));
    assert!(e.contains("missing.toml"), "{e}");
}

/// `configs/example-readings.csv` (9 cases, 3 places) as a recorded tour: each row gains the
/// odometry of its stop (the true displacement from the previous case's first scan), the
/// place column kept (`labelled`) or emptied.
fn recorded_tour(labelled: bool) -> String {
    let text =
        std::fs::read_to_string(common::workspace().join("configs/example-readings.csv")).unwrap();
    let mut lines = text.lines();
    let mut out = format!("{},odometry_dx_m,odometry_dy_m\n", lines.next().unwrap());
    let (mut case, mut here, mut previous) = (None, (0.0, 0.0), None::<(f64, f64)>);
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        if case != Some(f[0]) {
            case = Some(f[0]);
            let at = (f[2].parse::<f64>().unwrap(), f[3].parse::<f64>().unwrap());
            here = previous.map_or((0.0, 0.0), |p| (at.0 - p.0, at.1 - p.1));
            previous = Some(at);
        }
        let place = if labelled { f[7] } else { "" };
        out.push_str(&format!(
            "{},{place},{},{}\n",
            f[..7].join(","),
            here.0,
            here.1
        ));
    }
    out
}

#[test]
fn learn_runs_on_a_recorded_tour_and_writes_a_library() {
    let dir = TempDir::new("learn-recorded");
    let (tour, lib, map) = (
        dir.file("tour.csv"),
        dir.file("lib.plb"),
        dir.file("map.json"),
    );
    std::fs::write(&tour, recorded_tour(true)).unwrap();
    let out = ok(args!(
        "learn {} -o {} --map {} --expectations",
        tour,
        lib,
        map
    ));
    assert!(out.contains("(true places visited: 3)"), "{out}");
    assert!(
        out.contains("purity: ") && out.contains("adjusted Rand index: "),
        "{out}"
    );
    assert!(out.contains("wall time per stop: "), "{out}");
    let graph: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&map).unwrap()).unwrap();
    let cases: u64 = graph["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["cases"].as_u64().unwrap())
        .sum();
    assert_eq!(cases, 9);
    // The library holds the learned places, named in the order found; it recognises its own
    // stops (the readings columns of the tour).
    let recognised = ok(args!("recognize {} --readings {}", lib, tour));
    assert!(recognised.contains("place place-0"), "{recognised}");
    // Without labels: learned, not evaluated.
    std::fs::write(&tour, recorded_tour(false)).unwrap();
    let out = ok(args!("learn {}", tour));
    assert!(
        out.contains("not evaluated") && !out.contains("purity"),
        "{out}"
    );
}

#[test]
fn map_nodes_carry_their_dead_reckoned_position_and_read_back() {
    let dir = TempDir::new("learn-positions");
    let (tour, map) = (dir.file("tour.csv"), dir.file("map.json"));
    let text = recorded_tour(true);
    std::fs::write(&tour, &text).unwrap();
    // Threshold above every normalised score: each of the 9 stops is a place of its own, so
    // node i stands where stop i was dead-reckoned; the odometry is the true displacement
    // between first scans, so that is case i's first scan position.
    ok(args!("learn {} --threshold 1.5 --map {}", tour, map));
    let mut firsts: Vec<(f64, f64)> = Vec::new();
    let mut case = None;
    for l in text.lines().skip(1) {
        let f: Vec<&str> = l.split(',').collect();
        if case != Some(f[0]) {
            case = Some(f[0]);
            firsts.push((f[2].parse().unwrap(), f[3].parse().unwrap()));
        }
    }
    let written = std::fs::read_to_string(&map).unwrap();
    let graph =
        placelearn_harness::files::read_map_json(std::path::Path::new(&map), &written).unwrap();
    assert_eq!(graph.nodes.len(), 9);
    for (node, &(x, y)) in graph.nodes.iter().zip(&firsts) {
        let (nx, ny) = (node.x_m.unwrap(), node.y_m.unwrap());
        assert!(
            (nx - x).abs() < 1e-9 && (ny - y).abs() < 1e-9,
            "{node:?} against {x}, {y}"
        );
    }
    // What was read writes a file that reads back the same graph (positions to rounding).
    let again = placelearn_harness::files::read_map_json(
        std::path::Path::new("again.json"),
        &serde_json::to_string_pretty(&graph).unwrap(),
    )
    .unwrap();
    assert_eq!((&again.links, again.nodes.len()), (&graph.links, 9));
    for (a, b) in again.nodes.iter().zip(&graph.nodes) {
        assert_eq!((a.id, a.cases), (b.id, b.cases));
        assert!(
            (a.x_m.unwrap() - b.x_m.unwrap()).abs() < 1e-12,
            "{a:?} {b:?}"
        );
        assert!(
            (a.y_m.unwrap() - b.y_m.unwrap()).abs() < 1e-12,
            "{a:?} {b:?}"
        );
    }
    // A file without positions (the format before) still reads, without them.
    let value: serde_json::Value = serde_json::from_str(&written).unwrap();
    let mut old = value.clone();
    for n in old["nodes"].as_array_mut().unwrap() {
        let n = n.as_object_mut().unwrap();
        n.remove("x_m");
        n.remove("y_m");
    }
    let old = serde_json::to_string_pretty(&old).unwrap();
    let graph =
        placelearn_harness::files::read_map_json(std::path::Path::new("old.json"), &old).unwrap();
    assert!(
        graph
            .nodes
            .iter()
            .all(|n| n.x_m.is_none() && n.y_m.is_none())
    );
    assert_eq!(graph.nodes.len(), 9);
}

/// `text` with field `field` of data line `row` (1-based, after the header) set to `value`.
fn nth_field_replaced(text: &str, row: usize, field: usize, value: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            if i == row {
                let mut f: Vec<&str> = l.split(',').collect();
                f[field] = value;
                format!("{}\n", f.join(","))
            } else {
                format!("{l}\n")
            }
        })
        .collect()
}

#[test]
fn bad_recorded_tours_name_file_line_and_column() {
    let dir = TempDir::new("learn-recorded-bad");
    let tour = dir.file("tour.csv");
    let text = recorded_tour(true);
    let head = text.lines().next().unwrap().to_string();
    let cases = [
        // No stops.
        (format!("{head}\n"), "tour.csv:1:", "no readings"),
        // Odometry columns missing.
        (
            std::fs::read_to_string(common::workspace().join("configs/example-readings.csv"))
                .unwrap(),
            "tour.csv:1:",
            "missing column \"odometry_dx_m\"",
        ),
        // A non-finite odometry value on the second data line.
        (
            text.replacen(",0,0\n", ",0,NaN\n", 2)
                .replacen(",0,NaN\n", ",0,0\n", 1),
            "tour.csv:3:",
            "column odometry_dy_m: found \"NaN\"",
        ),
        // A NaN range on the fourth data line (line 5).
        (
            nth_field_replaced(&text, 4, 6, "NaN"),
            "tour.csv:5:",
            "column range_m: found \"NaN\"",
        ),
        // One odometry column missing from the header.
        (
            text.replacen(",odometry_dy_m\n", "\n", 1)
                .lines()
                .enumerate()
                .map(|(i, l)| {
                    if i == 0 {
                        format!("{l}\n")
                    } else {
                        format!("{}\n", &l[..l.rfind(',').unwrap()])
                    }
                })
                .collect(),
            "tour.csv:1:",
            "missing column \"odometry_dy_m\"",
        ),
    ];
    for (body, at, what) in cases {
        std::fs::write(&tour, body).unwrap();
        let e = fails(args!("learn {}", tour));
        assert!(e.contains(at) && e.contains(what), "{e}");
    }
    std::fs::write(&tour, &text).unwrap();
    let e = fails(args!("learn {} --plot m.png", tour));
    assert!(e.contains("--plot needs a simulated tour"), "{e}");
}
