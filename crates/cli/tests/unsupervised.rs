//! `placelearn tour` and `placelearn learn`: outputs that parse and make sense; bad input gives
//! one-line errors naming the key and its allowed range.

#[macro_use]
mod common;

use common::{TempDir, fails, office, ok};

#[test]
fn tour_writes_one_row_per_stop_with_truth_and_odometry() {
    let dir = TempDir::new("tour");
    let csv = dir.file("tour.csv");
    ok(args!("tour {} --stops 5 --seed 3 -o {}", office(), csv));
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
    ok(args!("tour {} --stops 5 --seed 3 -o {}", office(), again));
    assert_eq!(text, std::fs::read_to_string(&again).unwrap());
}

#[test]
fn learn_writes_a_node_link_map_and_prints_the_evaluation() {
    let dir = TempDir::new("learn");
    let map = dir.file("map.json");
    let out = ok(args!(
        "learn {} --stops 6 --seed 2 --threshold 1.5 --map {}",
        office(),
        map
    ));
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
