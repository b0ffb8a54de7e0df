//! The two-level learner (`learner.two_level`, docs/DECISIONS.md §14) in the protocol: "off" is
//! the paper's learner exactly, each mode reduces to it where the generalised grids can add
//! nothing (one case per place; a prior that keeps every place), the extra case wins where the
//! union of two encounters explains a test grid better than either, and a study of every mode
//! runs, deterministically, with "off" giving the rows of a study without the key.

mod common;

use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
use placelearn_harness::experiment::{Experiment, Scale};
use placelearn_harness::progress::Silent;
use placelearn_harness::protocol::{
    GeneralisedScores, ScoreMatrix, TwoLevelAnswers, partition, run_protocol, run_protocol_answers,
};
use placelearn_harness::simulate::{Dataset, LabelledGrid};
use placelearn_harness::study::StudyRunner;
use placelearn_learner::{Metric, RegistrationWindow, TwoLevelMode};
use std::sync::Arc;

/// The tiny study's second condition (sonar error 0.3): 3 places × 4 grids, its dataset and
/// score matrix.
fn tiny() -> (Experiment, Dataset, ScoreMatrix) {
    let dir = common::scratch("two-level");
    let path = common::write_experiment(&dir, "tiny", common::TINY_STUDY);
    let (exp, dataset) = common::second_condition_dataset(&path);
    let c = &exp.conditions[1];
    let matrix =
        ScoreMatrix::compute(&dataset, c.settings.metric(), c.settings.window(), &Silent).unwrap();
    (exp, dataset, matrix)
}

fn learner<'a>(
    exp: &Experiment,
    dataset: &'a Dataset,
    matrix: &'a ScoreMatrix,
    mode: TwoLevelMode,
    prior_places: usize,
) -> TwoLevelAnswers<'a> {
    sharing(exp, dataset, matrix, mode, prior_places, Arc::default())
}

/// [`learner`] remembering its registrations in `scores`.
fn sharing<'a>(
    exp: &Experiment,
    dataset: &'a Dataset,
    matrix: &'a ScoreMatrix,
    mode: TwoLevelMode,
    prior_places: usize,
    scores: Arc<GeneralisedScores>,
) -> TwoLevelAnswers<'a> {
    let s = &exp.conditions[1].settings;
    TwoLevelAnswers::new(
        dataset,
        (matrix, scores),
        (s.metric(), s.window()),
        (mode, prior_places, s.learner().tau),
        s.geometry(),
    )
}

/// "off" through the two-level answers is the paper's learner, curve for curve; so is a prior
/// that keeps every place.
#[test]
fn off_and_an_all_places_prior_are_the_papers_learner() {
    let (exp, dataset, matrix) = tiny();
    let s = &exp.conditions[1].settings;
    let seed = exp.file.seed;
    let paper = run_protocol(
        &dataset,
        &s.geometry(),
        s.protocol(),
        seed,
        &|t: usize, j: usize| matrix.get(t, j),
    );
    for (mode, keep) in [(TwoLevelMode::Off, 2), (TwoLevelMode::Prior, 3)] {
        let two = learner(&exp, &dataset, &matrix, mode, keep);
        let curve =
            run_protocol_answers(&dataset, s.protocol(), seed, &|t, j| two.answers(t, j)).unwrap();
        assert_eq!(curve, paper, "{mode:?}");
    }
}

/// With one stored case per place, every generalised grid is its one case: an extra case only
/// ties its case (and the case wins the tie), a prior keeps the best places of the same scores,
/// and attention drops only cells its own case is unsure of. So every mode answers as "off".
#[test]
fn with_one_case_per_place_every_mode_answers_as_off() {
    let (exp, dataset, matrix) = tiny();
    let places = dataset.places.len();
    let per = dataset.grids.len() / places;
    let mut compared = 0;
    for first in 0..per {
        let train: Vec<usize> = (0..places).map(|p| p * per + first).collect();
        let test: Vec<usize> = (0..dataset.grids.len())
            .filter(|i| !train.contains(i))
            .collect();
        let off = learner(&exp, &dataset, &matrix, TwoLevelMode::Off, 2)
            .answers(&test, &train)
            .unwrap();
        for mode in [TwoLevelMode::ExtraCase, TwoLevelMode::Attention] {
            let answers = learner(&exp, &dataset, &matrix, mode, 2)
                .answers(&test, &train)
                .unwrap();
            assert_eq!(answers, off, "{mode:?}, frame grids {first}");
            compared += 1;
        }
        // The prior ranks the places by their generalised grids, here their cases' own
        // scores, so the nearest case's place is always kept.
        let prior = learner(&exp, &dataset, &matrix, TwoLevelMode::Prior, 2)
            .answers(&test, &train)
            .unwrap();
        assert_eq!(prior, off, "prior, frame grids {first}");
    }
    assert_eq!(compared, 2 * per);
}

/// Modes that use the generalised grids give other answers than "off" on a real run (the
/// study measures which is better), every answer names a place and a position, and a rerun
/// gives the same answers, whether the remembered registrations are fresh or shared by every
/// run and mode before it.
#[test]
fn the_modes_differ_from_off_and_repeat() {
    let (exp, dataset, matrix) = tiny();
    let s = &exp.conditions[1].settings;
    let pool: Vec<usize> = (0..dataset.grids.len()).collect();
    let mut differs = [false; 5];
    let shared = Arc::new(GeneralisedScores::new());
    for run in 0..10 {
        let (test, train) = partition(&pool, s.protocol(), exp.file.seed, 0, run);
        let off = learner(&exp, &dataset, &matrix, TwoLevelMode::Off, 1)
            .answers(&test, &train)
            .unwrap();
        for (m, mode) in TwoLevelMode::ALL.into_iter().enumerate() {
            let two = learner(&exp, &dataset, &matrix, mode, 1);
            let answers = two.answers(&test, &train).unwrap();
            assert_eq!(answers, two.answers(&test, &train).unwrap());
            let remembering = sharing(&exp, &dataset, &matrix, mode, 1, shared.clone());
            assert_eq!(remembering.answers(&test, &train).unwrap(), answers);
            for a in &answers {
                assert_eq!(a.answers.len(), train.len());
                assert!(
                    a.answers
                        .iter()
                        .all(|x| x.place.is_some() && x.position.is_some())
                );
            }
            differs[m] |= answers != off;
        }
    }
    assert_eq!(
        differs,
        [false, true, true, true, true],
        "modes against off"
    );
    assert!(!shared.is_empty());
}

/// A fixed pseudo-random texture of occupied and free cells, so that only the true alignment
/// of two views matches well.
fn texture(r: usize, c: usize) -> f32 {
    let mut h = (r * 64 + c) as u32;
    h = h.wrapping_mul(0x9E37_79B1);
    h ^= h >> 15;
    h = h.wrapping_mul(0x85EB_CA77);
    h ^= h >> 13;
    if h & 1 == 1 { 4.0 } else { -4.0 }
}

/// A 16 × 16 grid of rows 2–13 and columns `cols` of the textured world, drawn `shift` columns
/// further east (the robot stood elsewhere), the cells of `hidden` unseen.
fn view(cols: std::ops::Range<usize>, shift: usize, hidden: &[(usize, usize)]) -> EvidenceGrid {
    let g = GridGeometry {
        rows: 16,
        cols: 16,
        cell_m: 0.25,
    };
    let mut cells = vec![0.0f32; 256];
    for r in 2..14 {
        for c in cols.clone() {
            if !hidden.contains(&(r, c)) {
                cells[r * 16 + c + shift] = texture(r, c);
            }
        }
    }
    EvidenceGrid::from_log_odds(g, Point2::new(0.0, 0.0), 4.0, cells).unwrap()
}

/// A golden case of the extra case and the prior: place 0's two encounters each saw a part of
/// it (columns 2–9 and 6–13, the second from a robot a cell further west), place 1's one
/// encounter all of a like place but 20 cells. The test grid sees all of place 0: off answers
/// place 1 (124 against 96), place 0's generalised grid (the two parts registered into one
/// frame: their union) wins as the extra case (144), and as a prior it ranks place 0 first, so
/// only place 0's cases compete.
#[test]
fn the_union_of_two_encounters_wins_as_an_extra_case() {
    let labelled = |place, grid: EvidenceGrid| LabelledGrid {
        place,
        position: Point2::new(0.0, 0.0),
        scan_positions: vec![Point2::new(0.0, 0.0)],
        grid,
        compass_error_deg: 0.0,
    };
    let hidden: Vec<(usize, usize)> = (2..4).flat_map(|r| (2..12).map(move |c| (r, c))).collect();
    let dataset = Dataset {
        places: vec!["a".into(), "b".into()],
        grids: vec![
            labelled(0, view(2..10, 0, &[])),
            labelled(0, view(6..14, 1, &[])),
            labelled(1, view(2..14, 0, &hidden)),
            labelled(0, view(2..14, 0, &[])),
        ],
    };
    let geometry = *dataset.grids[0].grid.geometry();
    let window = RegistrationWindow::half_grid(&geometry);
    let metric = Metric::default();
    let matrix = ScoreMatrix::compute(&dataset, metric, window, &Silent).unwrap();
    assert_eq!(
        (matrix.get(1, 0).shift_rows, matrix.get(1, 0).shift_cols),
        (0, -1),
        "the second part registers onto the first"
    );
    let scores: Vec<f64> = (0..3).map(|j| matrix.get(3, j).score).collect();
    assert_eq!(scores, [96.0, 96.0, 124.0]);
    let (train, test) = ([0, 1, 2], [3]);
    let answer = |mode| {
        TwoLevelAnswers::new(
            &dataset,
            (&matrix, Arc::new(GeneralisedScores::new())),
            (metric, window),
            (mode, 1, placelearn_learner::DEFAULT_TAU),
            geometry,
        )
        .answers(&test, &train)
        .unwrap()[0]
            .answers[2]
    };
    assert_eq!(answer(TwoLevelMode::Off).place, Some(1));
    let extra = answer(TwoLevelMode::ExtraCase);
    assert_eq!(extra.place, Some(0));
    assert_eq!(extra.position, Some(Point2::new(0.0, 0.0)));
    assert_eq!(answer(TwoLevelMode::Prior).place, Some(0));
    // The upper level alone: place a's generalised grid, at its frame case's position.
    assert_eq!(answer(TwoLevelMode::GeneralisedOnly), extra);
    // Attention: the parts agree wherever both saw, so nothing is dropped and it answers as off.
    assert_eq!(answer(TwoLevelMode::Attention), answer(TwoLevelMode::Off));
}

/// Through the study runner: every mode runs, "off" gives the rows of the study without the
/// key, and the rows repeat on a fresh runner.
#[test]
fn a_study_of_every_mode_runs_and_off_is_unchanged() {
    let dir = common::scratch("two-level-study");
    let body = |sweep: &str| {
        format!(
            "{}{sweep}",
            common::TINY_STUDY.replace("values = [0.0, 0.3]", "values = [0.3]")
        )
    };
    let plain = common::write_experiment(&dir, "plain", &body(""));
    let modes = common::write_experiment(
        &dir,
        "modes",
        &body(
            "\n[[sweep]]\nkey = \"learner.two_level\"\nvalues = [\"off\", \"extra-case\", \"prior\", \"attention\", \"generalised-only\"]\n",
        ),
    );
    let plain = Experiment::load(&plain, Scale::Full).unwrap();
    let modes = Experiment::load(&modes, Scale::Full).unwrap();
    assert_eq!(modes.conditions.len(), 5);
    let mut runner = StudyRunner::new();
    let rows = |runner: &mut StudyRunner, exp: &Experiment, i: usize| {
        runner
            .run_condition(exp, &exp.conditions[i], &Silent)
            .unwrap()
    };
    let base = rows(&mut runner, &plain, 0);
    assert_eq!(rows(&mut runner, &modes, 0), base);
    let all: Vec<_> = (0..5).map(|i| rows(&mut runner, &modes, i)).collect();
    let mut fresh = StudyRunner::new();
    for (i, r) in all.iter().enumerate() {
        assert_eq!(&rows(&mut fresh, &modes, i), r);
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// Modes the protocol cannot honour are refused before any work.
#[test]
fn two_level_is_refused_where_it_cannot_apply() {
    let dir = common::scratch("two-level-refused");
    let with = |extra: &str| {
        common::write_experiment(&dir, "refused", &format!("{extra}\n{}", common::TINY_STUDY))
    };
    let rotation = with("[settings.learner]\ntwo_level = \"prior\"\nrotation_window_deg = 5.0\n");
    let e = Experiment::load(&rotation, Scale::Full)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("learner.two_level = prior") && e.contains("translation-only"),
        "{e}"
    );
    let tour = with("kind = \"unsupervised\"\n[settings.learner]\ntwo_level = \"attention\"\n");
    let e = Experiment::load(&tour, Scale::Full)
        .unwrap_err()
        .to_string();
    assert!(e.contains("not supported by unsupervised studies"), "{e}");
    let places = with("[settings.learner]\nprior_places = 0\n");
    let e = Experiment::load(&places, Scale::Full)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("learner.prior_places = 0: allowed range is 1 to 10000"),
        "{e}"
    );
}
