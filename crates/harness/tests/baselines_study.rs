//! The baselines study (issue 16) on a tiny office config: every method gives rows under every
//! sonar error; F by FFT gives exactly the ternary library's accuracy; the ternary library's
//! rows are those of the paper's learning-curve study on the same settings (same datasets,
//! partitions and storage orders); the pair-score replay gives the answers of storing and
//! recognising; the CSV does not depend on the thread count, nor on sharding.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::{
    experiment::{Experiment, Scale},
    ops::merge_experiment,
    protocol::{CurveRow, Measure, MethodAnswers, partition},
    report::{summarise, write_report},
    study::{RunOptions, Shard, StudyResults, StudyRunner},
};
use placelearn_learner::baselines::RECOGNIZER_KINDS;
use std::path::Path;
use std::sync::Arc;

const SETTINGS: &str = "\
[settings.protocol]
datasets = 2
grids_per_place = 3
runs = 6
n_train = 12
n_test = 2

[[sweep]]
key = \"sonar.error\"
values = [0.0, 0.45]
";

/// One `[[methods]]` table per kind (defaults), plus Moravec/Blackwell and a prefiltered Scan
/// Context.
fn methods() -> String {
    let mut text = String::new();
    for kind in RECOGNIZER_KINDS {
        text.push_str(&format!("[[methods]]\nkind = {kind:?}\n\n"));
    }
    text.push_str(
        "[[methods]]\nname = \"MB\"\nkind = \"evidence-grid\"\nmetric = \"moravec-blackwell\"\n\n",
    );
    text.push_str("[[methods]]\nname = \"sc-prefilter\"\nkind = \"scan-context\"\ncandidates = 4\nmax_turn_sectors = 2\n\n");
    text.push_str(F_ROTATION);
    text
}

/// The ternary library searching rotations of ±4° in steps of 2° (3 rotations: cheap).
const F_ROTATION: &str = "[[methods]]\nname = \"F-rot\"\nkind = \"evidence-grid\"\nrotation_window_deg = 4.0\nrotation_step_deg = 2.0\n\n";

fn run(dir: &Path, name: &str, body: &str) -> (Experiment, StudyResults) {
    let path = common::write_experiment(dir, name, body);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let out = dir.join(format!("{name}-out"));
    let outcome = StudyRunner::new()
        .run_study(&exp, &out, RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    (exp, outcome.results)
}

fn rows<'a>(results: &'a StudyResults, values: &[&str]) -> &'a [CurveRow] {
    results
        .conditions
        .iter()
        .find(|(c, _)| {
            c.values
                .iter()
                .map(|(_, v)| v.as_str())
                .eq(values.iter().copied())
        })
        .map(|(_, rows)| rows.as_slice())
        .unwrap_or_else(|| panic!("no condition {values:?}"))
}

fn of(rows: &[CurveRow], measure: Measure) -> Vec<&CurveRow> {
    rows.iter().filter(|r| r.measure == measure).collect()
}

#[test]
fn every_method_gives_rows_and_fft_equals_the_ternary_library() {
    let dir = common::scratch("baselines-study");
    let (exp, results) = run(
        &dir,
        "tiny",
        &format!("kind = \"baselines\"\n{SETTINGS}\n{}", methods()),
    );
    assert_eq!(exp.sweep_keys(), ["method", "sonar.error"]);
    let names: Vec<&str> = RECOGNIZER_KINDS
        .iter()
        .copied()
        .chain(["MB", "sc-prefilter", "F-rot"])
        .collect();
    assert_eq!(results.conditions.len(), names.len() * 2);
    for name in names {
        for error in ["0.0", "0.45"] {
            let rows = rows(&results, &[name, error]);
            let accuracy = of(rows, Measure::Accuracy);
            // 12 training counts × (2 datasets + the pooled row).
            assert_eq!(accuracy.len(), 36, "{name} {error}");
            let pooled = accuracy
                .iter()
                .find(|r| r.dataset.is_none() && r.n_train == 12);
            let pooled = pooled.unwrap_or_else(|| panic!("{name} {error}: no pooled row"));
            assert_eq!(pooled.n, 2);
            assert!((0.0..=1.0).contains(&pooled.mean), "{name}: {pooled:?}");
            // Position error wherever the method estimates one: not for ELDEN-style means.
            let positions = of(rows, Measure::PositionErrorM);
            assert_eq!(positions.is_empty(), name == "elden", "{name} {error}");
        }
    }
    for error in ["0.0", "0.45"] {
        let f = rows(&results, &["evidence-grid", error]);
        let fft = rows(&results, &["fft-correlation", error]);
        for m in [Measure::Accuracy, Measure::AccuracyArea] {
            assert_eq!(of(f, m), of(fft, m), "{m:?} at error {error}");
        }
    }
    // The methods do differ: ELDEN-style means are not the grid library.
    assert_ne!(
        of(rows(&results, &["evidence-grid", "0.0"]), Measure::Accuracy),
        of(rows(&results, &["elden", "0.0"]), Measure::Accuracy)
    );

    // The paper's study on the same settings: the ternary library's rows, row for row.
    let (_, paper) = run(&dir, "paper", SETTINGS);
    for error in ["0.0", "0.45"] {
        assert_eq!(
            rows(&results, &["evidence-grid", error]),
            rows(&paper, &[error]),
            "error {error}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_csv_is_the_same_on_one_and_two_threads() {
    let dir = common::scratch("baselines-threads");
    let body = format!(
        "kind = \"baselines\"\n{}\n[[methods]]\nkind = \"elden\"\n\n[[methods]]\nkind = \"scan-context\"\ncandidates = 3\n",
        SETTINGS.replace("values = [0.0, 0.45]", "values = [0.15]")
    );
    let csv = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| run(&dir, &format!("t{threads}"), &body).1)
            .to_csv()
            .replace(&format!("t{threads},"), "t,")
    };
    assert_eq!(csv(1), csv(2));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn replaying_pair_scores_answers_as_storing_and_recognising() {
    let dir = common::scratch("baselines-replay");
    let path = common::write_experiment(
        &dir,
        "replay",
        &format!("kind = \"baselines\"\n{SETTINGS}\n{}", methods()),
    );
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let mut runner = StudyRunner::new();
    let c = &exp.conditions[1]; // sonar error 0.45
    let cases = runner.sensed_dataset(&exp, c, 0, &Silent).unwrap();
    let (_, dataset) = runner.dataset(&exp, c, 0, &Silent).unwrap();
    let pool: Vec<usize> = (0..cases.cases.len()).collect();
    let mut replayed = 0;
    // Each method once (its conditions alternate sonar error 0 and 0.45).
    for m in exp
        .conditions
        .iter()
        .step_by(2)
        .filter_map(|c| c.method.as_ref())
    {
        let window = c.settings.window();
        let fast = MethodAnswers::new(&m.spec, window, Arc::clone(&cases)).unwrap();
        fast.check_aligned(&dataset).unwrap();
        let slow = MethodAnswers::incremental(&m.spec, window, Arc::clone(&cases)).unwrap();
        let prefiltered = m.name == "elden" || m.name == "sc-prefilter";
        assert_eq!(fast.replays_pairs(), !prefiltered, "{}", m.name);
        if !fast.replays_pairs() {
            continue;
        }
        replayed += 1;
        for run in 0..3 {
            let (test, train) = partition(&pool, c.settings.protocol(), 5, 0, run);
            let a = fast.answers(&test, &train).unwrap();
            let b = slow.answers(&test, &train).unwrap();
            for (x, y) in a.iter().zip(&b) {
                assert_eq!(x.answers, y.answers, "{} run {run}", m.name);
                assert_eq!(x.true_place.len(), train.len());
            }
        }
    }
    // All 11 methods but two score each stored case: not the prefiltered Scan Context, and not
    // ELDEN's per-place means (no stored case to score).
    assert_eq!(replayed, 9);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_rotating_library_gives_the_rows_of_the_paper_study_searching_the_same_rotations() {
    let dir = common::scratch("baselines-rotation");
    let compass = SETTINGS
        .replace("sonar.error", "robot.compass_error_deg")
        .replace("values = [0.0, 0.45]", "values = [6.0]");
    let (_, baselines) = run(
        &dir,
        "rotating",
        &format!(
            "kind = \"baselines\"\n{compass}\n[[methods]]\nname = \"F\"\nkind = \"evidence-grid\"\n\n{F_ROTATION}"
        ),
    );
    let study = |name: &str, window: &str| {
        let settings = format!(
            "[settings.learner]\nrotation_window_deg = {window}\nrotation_step_deg = 2.0\n{compass}"
        );
        run(&dir, name, &settings).1
    };
    let (searching, fixed) = (study("searching", "4.0"), study("fixed", "0.0"));
    assert_eq!(
        rows(&baselines, &["F-rot", "6.0"]),
        rows(&searching, &["6.0"])
    );
    assert_eq!(rows(&baselines, &["F", "6.0"]), rows(&fixed, &["6.0"]));
    // The search changes the answers (the test can fail), and heading errors are recorded.
    assert_ne!(
        of(
            rows(&baselines, &["F-rot", "6.0"]),
            Measure::HeadingErrorDeg
        ),
        of(rows(&baselines, &["F", "6.0"]), Measure::HeadingErrorDeg)
    );
    assert!(
        !of(
            rows(&baselines, &["F-rot", "6.0"]),
            Measure::HeadingErrorDeg
        )
        .is_empty()
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn three_shards_merge_into_the_unsharded_csv() {
    let dir = common::scratch("baselines-shards");
    let body = format!(
        "kind = \"baselines\"\n{}\n[[methods]]\nkind = \"evidence-grid\"\n\n[[methods]]\nkind = \"elden\"\n",
        SETTINGS.replace("values = [0.0, 0.45]", "values = [0.15]")
    );
    let path = common::write_experiment(&dir, "split", &body);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let whole = dir.join("whole");
    StudyRunner::new()
        .run_study(&exp, &whole, RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    let parts = dir.join("parts");
    for index in 1..=3 {
        StudyRunner::new()
            .run_shard(
                &exp,
                format!("{index}/3").parse::<Shard>().unwrap(),
                &parts,
                RunOptions::default(),
                &Silent,
            )
            .unwrap()
            .unwrap();
    }
    let merged = dir.join("merged");
    merge_experiment(&exp, &parts, &merged).unwrap();
    assert_eq!(
        std::fs::read(merged.join("split.csv")).unwrap(),
        std::fs::read(whole.join("split.csv")).unwrap()
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_report_table_names_every_method_in_words() {
    let dir = common::scratch("baselines-report");
    let body = format!(
        "kind = \"baselines\"\n{}\n[[methods]]\nkind = \"evidence-grid\"\n\n[[methods]]\nkind = \"scan-context\"\nrings = 10\nsectors = 36\n",
        SETTINGS.replace("values = [0.0, 0.45]", "values = [0.15]")
    );
    let path = common::write_experiment(&dir, "words", &body);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let outcome = StudyRunner::new()
        .run_study(&exp, &dir, RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    let labels: Vec<String> = summarise(&exp, &outcome.results)
        .into_iter()
        .map(|s| s.label)
        .collect();
    assert_eq!(
        labels,
        [
            "evidence-grid library, ternary F, sonar error 0.15",
            "Scan Context (10 rings × 36 sectors, no prefilter, every rotation), sonar error 0.15"
        ]
    );
    write_report(&[(exp, outcome)], Scale::Full, &dir).unwrap();
    let report = std::fs::read_to_string(dir.join("STUDIES.md")).unwrap();
    assert!(
        report.contains("| Scan Context (10 rings × 36 sectors"),
        "{report}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
