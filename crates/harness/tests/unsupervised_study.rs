//! Studies of `kind = "unsupervised"`: the threshold's extremes, determinism, the map as
//! node-link JSON and over the floor plan, and checked keys.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::{
    experiment::{Experiment, Scale},
    files::{map_json, read_map_json},
    ops::run_experiment,
    protocol::Measure,
    study::{RunOptions, StudyRunner, learn_tour},
};
use std::path::Path;

const STUDY: &str = r#"
kind = "unsupervised"
[settings.protocol]
datasets = 2
[settings.tour]
stops = 6
[[sweep]]
key = "unsupervised.threshold"
values = [-1.5, 0.5, 1.5]
"#;

fn value(rows: &[placelearn_harness::protocol::CurveRow], d: Option<usize>, m: Measure) -> f64 {
    rows.iter()
        .find(|r| r.dataset == d && r.measure == m)
        .unwrap_or_else(|| panic!("no {} row", m.name()))
        .mean
}

#[test]
fn the_threshold_extremes_give_one_place_or_one_per_stop_and_reruns_agree() {
    let dir = common::scratch("unsupervised");
    let path = common::write_experiment(&dir, "unsup", STUDY);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let run = |out: &Path| {
        StudyRunner::new()
            .run_study(&exp, out, RunOptions::default(), &Silent)
            .unwrap()
            .unwrap()
    };
    let o = run(&dir.join("a"));
    let again = run(&dir.join("b"));
    assert_eq!(o.results.to_csv(), again.results.to_csv());
    let rows = |i: usize| &o.results.conditions[i].1;
    for d in [Some(0), Some(1)] {
        // Threshold −1.5: every stop matches, one place.
        assert_eq!(value(rows(0), d, Measure::PlacesFound), 1.0);
        assert_eq!(value(rows(0), d, Measure::AdjustedRand), 0.0);
        // Threshold 1.5: every stop is new; each place pure.
        assert_eq!(value(rows(2), d, Measure::PlacesFound), 6.0);
        assert_eq!(value(rows(2), d, Measure::Purity), 1.0);
        // Registrations without expectations: 0 + 1 + … + 5 over 6 stops, whatever the threshold.
        for i in 0..3 {
            assert_eq!(value(rows(i), d, Measure::RegistrationsPerStop), 15.0 / 6.0);
        }
        // With a threshold no score reaches, expectations only add registrations.
        assert!(
            value(rows(2), d, Measure::RegistrationsPerStopExpected)
                >= value(rows(2), d, Measure::RegistrationsPerStop)
        );
        let ari = value(rows(1), d, Measure::AdjustedRand);
        assert!((-1.0..=1.0).contains(&ari), "{ari}");
    }
    // Pooled rows: the mean over the two datasets.
    let pooled = value(rows(1), None, Measure::Purity);
    let mean =
        (value(rows(1), Some(0), Measure::Purity) + value(rows(1), Some(1), Measure::Purity)) / 2.0;
    assert!((pooled - mean).abs() < 1e-12);
}

#[test]
fn the_map_is_node_link_json_that_parses_back() {
    let dir = common::scratch("unsupervised-map");
    let path = common::write_experiment(&dir, "unsup", STUDY);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let mut runner = StudyRunner::new();
    let c = &exp.conditions[1];
    let tours = runner.tours(&exp, c, 0).unwrap();
    let (learner, outcomes) = learn_tour(&c.settings, &tours.0, false).unwrap();
    assert_eq!(outcomes.len(), 6);
    let text = map_json(learner.map(), &[]);
    let graph = read_map_json(Path::new("map.json"), &text).unwrap();
    assert!(!graph.directed && !graph.multigraph);
    assert_eq!(graph.nodes.len(), learner.places());
    assert_eq!(graph.nodes.iter().map(|n| n.cases).sum::<usize>(), 6);
    // Every consecutive pair of stops is a move along some link.
    assert_eq!(graph.links.iter().map(|l| l.count).sum::<usize>(), 5);
    for w in outcomes.windows(2) {
        let (a, b) = (w[0].place.min(w[1].place), w[0].place.max(w[1].place));
        assert!(graph.links.iter().any(|l| (l.source, l.target) == (a, b)));
    }
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(value["graph"], serde_json::json!({}));
    assert!(value["links"][0]["source"].is_u64());
    let e = read_map_json(Path::new("map.json"), "{\n \"nodes\": 3").unwrap_err();
    assert!(e.to_string().contains("map.json: line 2"), "{e}");
}

const MAP_FIGURE: &str = r#"
[[figures]]
file = "learned"
title = "Learned map"
kind = "learned-map"
filter = { "unsupervised.threshold" = 0.5 }
"#;

#[test]
fn the_study_draws_its_learned_map_over_the_floor_plan() {
    let dir = common::scratch("unsupervised-figure");
    let path = common::write_experiment(&dir, "unsup", &format!("{STUDY}{MAP_FIGURE}"));
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let out = dir.join("out");
    run_experiment(
        &mut StudyRunner::new(),
        &exp,
        &out,
        RunOptions::default(),
        &Silent,
    )
    .unwrap()
    .unwrap();
    let png = std::fs::read(out.join("learned.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert!(png.len() > 20_000, "{} bytes", png.len());
    let svg = std::fs::read_to_string(out.join("learned.svg")).unwrap();
    // The legend in words, the floor plan's place names, and one numbered disc per place.
    assert!(svg.contains("blue discs: the learned places"), "legend");
    assert!(svg.contains("moves between stops in two learned places"));
    assert!(svg.contains("lower-left-room"), "floor plan");
    assert!(svg.matches("<circle").count() >= 2, "nodes");
}

#[test]
fn a_learned_map_figure_must_pick_one_condition_of_an_unsupervised_study() {
    let dir = common::scratch("unsupervised-figure-bad");
    let unfiltered = MAP_FIGURE.replace("filter = { \"unsupervised.threshold\" = 0.5 }\n", "");
    let path = common::write_experiment(&dir, "bad", &format!("{STUDY}{unfiltered}"));
    let e = Experiment::load(&path, Scale::Full)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad.toml") && e.contains("figures[0] (learned)") && e.contains("picks 3"),
        "{e}"
    );
    let curves = format!(
        "{}{}",
        common::TINY_STUDY,
        MAP_FIGURE.replace("unsupervised.threshold\" = 0.5", "sonar.error\" = 0.3")
    );
    let path = common::write_experiment(&dir, "bad", &curves);
    let e = Experiment::load(&path, Scale::Full)
        .unwrap_err()
        .to_string();
    assert!(e.contains("needs kind = \"unsupervised\""), "{e}");
}

#[test]
fn tour_and_unsupervised_keys_are_checked() {
    let dir = common::scratch("unsupervised-keys");
    for (body, key) in [
        ("[settings.tour]\nstops = 0\n", "tour.stops = 0"),
        (
            "[settings.tour]\ndrift_translation = 2.0\n",
            "tour.drift_translation = 2",
        ),
        (
            "[settings.unsupervised]\nthreshold = 9.0\n",
            "unsupervised.threshold = 9",
        ),
    ] {
        let path =
            common::write_experiment(&dir, "bad", &format!("kind = \"unsupervised\"\n{body}"));
        let e = Experiment::load(&path, Scale::Full)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("bad.toml") && e.contains(key) && e.contains("allowed"),
            "{e}"
        );
    }
    let path = common::write_experiment(&dir, "bad", "[settings.tour]\nstop = 3\n");
    let e = Experiment::load(&path, Scale::Full)
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.toml") && e.contains("stop"), "{e}");
}
