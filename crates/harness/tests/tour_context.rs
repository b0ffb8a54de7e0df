//! Studies of `kind = "tour-context"` (docs/DECISIONS.md §15): with uniform moves the filter
//! answers as nearest case, the CSV is the same on 1 and 2 threads, tours under change keep
//! their poses and change their readings, and misplaced keys are refused.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::{
    experiment::{Experiment, Scale},
    files::load_environment,
    protocol::Measure,
    settings::{Settings, TourSettings},
    simulate::{Tour, simulate_tour},
    study::{RunOptions, StudyRunner, filtered_places},
};
use placelearn_learner::{
    NearestCase, PlaceFilter, PlaceTransitions, Registration, ScoreLikelihood,
};
use std::path::Path;

const STUDY: &str = r#"
kind = "tour-context"
[settings.sonar]
error = 0.15
[settings.protocol]
datasets = 2
[settings.tour]
stops = 10
[[sweep]]
key = "change.displacement_m"
values = [0.0, 1.0]
with = { "change.removal" = [0.0, 0.25] }
[[sweep]]
key = "learner.context"
values = ["none", "recent-places"]
[[contrasts]]
name = "context, no change"
a = { "change.displacement_m" = 0.0, "learner.context" = "recent-places" }
b = { "change.displacement_m" = 0.0, "learner.context" = "none" }
measure = "accuracy"
"#;

fn office_tours(change: bool) -> (Tour, Tour) {
    let env = load_environment(&common::office()).unwrap();
    let mut s = Settings::default();
    s.sonar.error = 0.15;
    if change {
        s.change.displacement_m = 1.0;
        s.change.removal = 0.25;
    }
    let settings = s.check_simulation().unwrap();
    let tour = TourSettings {
        stops: 12,
        ..TourSettings::default()
    };
    let places: Vec<usize> = (0..env.places().len()).collect();
    let t = |i| simulate_tour(&env, &settings, &tour, &places, 5, i).unwrap();
    (t(0), t(1))
}

#[test]
fn with_uniform_moves_the_filter_answers_as_nearest_case() {
    let (learning, test) = office_tours(false);
    let settings = Settings::default().check_simulation().unwrap();
    let (metric, window) = (settings.metric(), settings.window());
    let cases: Vec<_> = learning
        .stops
        .iter()
        .map(|s| metric.prepare(&s.grid))
        .collect();
    let scores: Vec<Vec<Option<Registration>>> = test
        .stops
        .iter()
        .map(|s| {
            let g = metric.prepare(&s.grid);
            cases
                .iter()
                .map(|c| Some(metric.register(&g, c, window).unwrap()))
                .collect()
        })
        .collect();
    let places = learning.stops.iter().map(|s| s.place).max().unwrap() + 1;
    let case_places = learning.true_places();
    for temperature in [1.0, 50.0, 1e4] {
        let mut filter = PlaceFilter::new(
            PlaceTransitions::uniform(places).unwrap(),
            ScoreLikelihood::new(temperature).unwrap(),
        );
        let filtered = filtered_places(&mut filter, &scores, &case_places).unwrap();
        let nearest: Vec<Option<usize>> = scores
            .iter()
            .map(|row| {
                let mut n = NearestCase::default();
                for (s, r) in row.iter().enumerate() {
                    n.offer(s, r.unwrap());
                }
                n.best().map(|(s, _)| case_places[s])
            })
            .collect();
        assert_eq!(filtered, nearest, "temperature {temperature}");
    }
    let nearest_answers = {
        let mut plain = PlaceFilter::new(
            PlaceTransitions::uniform(places).unwrap(),
            ScoreLikelihood::new(1e4).unwrap(),
        );
        filtered_places(&mut plain, &scores, &case_places).unwrap()
    };
    // Near-certain moves p → p + 1 against a near-flat likelihood steer the answers along the
    // cycle wherever the next place has a stored case.
    let wrong: Vec<usize> = (0..40).map(|i| i % places).collect();
    let mut filter = PlaceFilter::new(
        PlaceTransitions::from_tour(&wrong, places, 0.001).unwrap(),
        ScoreLikelihood::new(1e4).unwrap(),
    );
    let steered = filtered_places(&mut filter, &scores, &case_places).unwrap();
    assert_ne!(steered, nearest_answers);
    let along = steered
        .windows(2)
        .filter(|w| w[1] == w[0].map(|p| (p + 1) % places))
        .count();
    assert!(2 * along >= steered.len(), "{steered:?}");
}

#[test]
fn a_tour_under_change_keeps_its_poses_and_changes_its_readings() {
    let (a, _) = office_tours(false);
    let (b, _) = office_tours(true);
    assert_eq!(a.true_places(), b.true_places());
    assert!(a.stops.iter().zip(&b.stops).all(|(x, y)| x.plan == y.plan));
    assert!(a.stops.iter().zip(&b.stops).any(|(x, y)| x.grid != y.grid));
}

fn run_csv(exp: &Experiment, out: &Path, threads: usize) -> String {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let o = StudyRunner::new()
            .run_study(exp, out, RunOptions::default(), &Silent)
            .unwrap()
            .unwrap();
        o.results.to_csv()
    })
}

#[test]
fn the_study_is_the_same_on_one_and_two_threads_and_reports_its_contrast() {
    let dir = common::scratch("tour-context");
    let path = common::write_experiment(&dir, "ctx", STUDY);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let one = run_csv(&exp, &dir.join("a"), 1);
    let two = run_csv(&exp, &dir.join("b"), 2);
    assert_eq!(one, two);
    let o = StudyRunner::new()
        .run_study(&exp, &dir.join("c"), RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    for (c, rows) in &o.results.conditions {
        let has = |m: Measure| rows.iter().any(|r| r.dataset.is_none() && r.measure == m);
        let context = c.value("learner.context") == Some("recent-places");
        assert!(has(Measure::Accuracy));
        assert_eq!(has(Measure::ContextTemperature), context, "{}", c.label());
        assert_eq!(has(Measure::ContextPseudoCount), context);
        assert!(rows.iter().all(|r| r.n_train == 10));
    }
    let lines = placelearn_harness::report::run_summary(&exp, &o.results);
    assert!(
        lines.contains("context, no change: accuracy on the second tour"),
        "{lines}"
    );
}

#[test]
fn context_outside_a_tour_study_and_unsupported_settings_are_refused() {
    let dir = common::scratch("tour-context-bad");
    let cases = [
        (
            "[settings.learner]\ncontext = \"recent-places\"\n",
            "learner.context = \"recent-places\" needs kind = \"tour-context\"",
        ),
        (
            "kind = \"tour-context\"\n[settings.robot]\ncompass_error_deg = 5.0\n",
            "tour-context studies register translation only",
        ),
        (
            "kind = \"tour-context\"\n[settings.learner]\ntwo_level = \"prior\"\n",
            "not supported by tour-context studies",
        ),
        (
            "kind = \"tour-context\"\n[settings.learner]\ncontext = \"yesterday\"\n",
            "unknown variant `yesterday`",
        ),
    ];
    for (i, (body, want)) in cases.iter().enumerate() {
        let path = common::write_experiment(&dir, &format!("bad{i}"), body);
        let err = Experiment::load(&path, Scale::Full)
            .unwrap_err()
            .to_string();
        assert!(err.contains(want), "{body}: {err}");
    }
}
