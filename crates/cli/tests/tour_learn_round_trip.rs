//! The first thing a user tries: `placelearn tour ENV -o t.csv && placelearn learn t.csv`. The
//! recorded tour `tour` writes is the file `learn` reads, and learning on it gives the figures
//! the harness's unsupervised study computes for the same tour (experiments/unsupervised.toml,
//! dataset 0: the same seed, stops, drift and threshold).

#[macro_use]
mod common;

use common::{TempDir, fails, office, ok, workspace};
use placelearn_harness::{
    experiment::{Experiment, Scale},
    protocol::Measure,
    seeds::dataset_seed,
    simulate::dataset_places,
    study::{StudyRunner, unsupervised_rows},
};

/// The value printed after `label` on a line of `out`.
fn printed<'a>(out: &'a str, label: &str) -> &'a str {
    out.lines()
        .find_map(|l| l.find(label).map(|at| &l[at + label.len()..]))
        .unwrap_or_else(|| panic!("no {label:?} in {out}"))
        .split_whitespace()
        .next()
        .unwrap()
}

/// The figures of dataset 0 of the study's condition with these drift and threshold, and the
/// places its tours visit.
fn study_figures(drift: &str, threshold: &str) -> (Vec<(Measure, f64)>, Vec<String>) {
    let exp = Experiment::load(
        &workspace().join("experiments/unsupervised.toml"),
        Scale::Full,
    )
    .unwrap();
    let c = exp
        .conditions
        .iter()
        .find(|c| {
            c.value("tour.drift_translation") == Some(drift)
                && c.value("unsupervised.threshold") == Some(threshold)
        })
        .expect("the condition is in the study");
    let mut runner = StudyRunner::new();
    let tours = runner.tours(&exp, c, 0).unwrap();
    let figures = unsupervised_rows(&c.settings, &tours.0, &tours.1, 0)
        .unwrap()
        .into_iter()
        .map(|r| (r.measure, r.mean))
        .collect();
    let places = dataset_places(c.settings.protocol(), dataset_seed(exp.file.seed, 0));
    (figures, places)
}

fn value(figures: &[(Measure, f64)], m: Measure) -> f64 {
    figures.iter().find(|(k, _)| *k == m).unwrap().1
}

#[test]
fn tour_then_learn_reproduces_the_unsupervised_study() {
    let dir = TempDir::new("round-trip");
    let (tour, truth, map) = (dir.file("t.csv"), dir.file("truth.csv"), dir.file("m.json"));
    let seed = dataset_seed(1995, 0);
    let (study, places) = study_figures("0.05", "0.5");
    let places = places.join(",");
    ok(args!(
        "tour {} --stops 24 --places {} --seed {} --drift-translation 0.05 --drift-heading-deg 2 -o {} --truth {}",
        office(),
        places,
        seed,
        tour,
        truth
    ));
    let out = ok(args!("learn {} --threshold 0.5 --map {}", tour, map));
    assert_eq!(
        printed(&out, "places found: "),
        value(&study, Measure::PlacesFound).to_string(),
        "{out}"
    );
    assert_eq!(
        printed(&out, "(true places visited: ").trim_end_matches(')'),
        value(&study, Measure::TruePlaces).to_string()
    );
    assert_eq!(
        printed(&out, "purity: "),
        format!("{:.3}", value(&study, Measure::Purity)),
        "{out}"
    );
    assert_eq!(
        printed(&out, "adjusted Rand index: "),
        format!("{:.3}", value(&study, Measure::AdjustedRand)),
        "{out}"
    );
    assert_eq!(
        printed(&out, "registrations per stop: "),
        format!("{:.2}", value(&study, Measure::RegistrationsPerStop)),
        "{out}"
    );
    // With expectations the odometry columns matter: the study's guided figures.
    let guided = ok(args!("learn {} --threshold 0.5 --expectations", tour));
    assert_eq!(
        printed(&guided, "adjusted Rand index: "),
        format!("{:.3}", value(&study, Measure::AdjustedRandExpected)),
        "{guided}"
    );
    assert_eq!(
        printed(&guided, "registrations per stop: "),
        format!(
            "{:.2}",
            value(&study, Measure::RegistrationsPerStopExpected)
        ),
        "{guided}"
    );
    // The map has one node per place found, each with the stops it holds.
    let graph: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&map).unwrap()).unwrap();
    let nodes = graph["nodes"].as_array().unwrap();
    assert_eq!(nodes.len() as f64, value(&study, Measure::PlacesFound));
    // The truth table has a row per stop; the recorded tour a case per stop.
    let truth = std::fs::read_to_string(&truth).unwrap();
    assert_eq!(truth.lines().count(), 25);
    assert!(truth.starts_with("stop,place,x_m,y_m,heading_deg,path_m,"));
    // `learn ENV --tour` writes the same recorded tour as `tour` for the same settings.
    let again = dir.file("again.csv");
    ok(args!(
        "learn {} --stops 24 --places {} --seed {} --threshold 0.5 --tour {}",
        office(),
        places,
        seed,
        again
    ));
    assert_eq!(
        std::fs::read_to_string(&tour).unwrap(),
        std::fs::read_to_string(&again).unwrap()
    );
}

#[test]
fn learn_on_a_truth_table_says_what_it_is_and_what_to_run() {
    let dir = TempDir::new("truth-table");
    let (tour, truth) = (dir.file("t.csv"), dir.file("truth.csv"));
    ok(args!(
        "tour {} --stops 3 -o {} --truth {}",
        office(),
        tour,
        truth
    ));
    let e = fails(args!("learn {}", truth));
    assert!(
        e.contains("truth.csv:1:")
            && e.contains("truth table")
            && e.contains("placelearn tour ENV -o tour.csv"),
        "{e}"
    );
}

#[test]
fn tour_and_learn_take_places() {
    let dir = TempDir::new("tour-places");
    let tour = dir.file("t.csv");
    ok(args!(
        "tour {} --stops 4 --places lower-left-room,upper-left-room -o {}",
        office(),
        tour
    ));
    let text = std::fs::read_to_string(&tour).unwrap();
    let mut seen: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(7).unwrap())
        .collect();
    seen.sort_unstable();
    seen.dedup();
    assert_eq!(seen, ["lower-left-room", "upper-left-room"]);
    let out = ok(args!(
        "learn {} --stops 4 --places lower-left-room,upper-left-room --threshold 1.5",
        office()
    ));
    assert!(out.contains("(true places visited: 2)"), "{out}");
    let e = fails(args!("tour {} --places room-9 -o {}", office(), tour));
    assert!(e.contains("unknown place \"room-9\""), "{e}");
    let e = fails(args!("learn {} --places lower-left-room", tour));
    assert!(
        e.contains("--places chooses the places of a simulated tour"),
        "{e}"
    );
}
