//! Every place-recognition method of issue 16 on simulated office cases, run the way a study
//! will run them: one recogniser per method, built from its `RecognizerSpec`, the same
//! training cases stored in the same order, the same test cases recognised. F by FFT must give
//! exactly the evidence-grid library's answers; every answer must name a place of the dataset.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::{
    files::load_environment, settings::Settings, simulate::build_sensed_dataset,
};
use placelearn_learner::baselines::RECOGNIZER_KINDS;
use placelearn_learner::{PlaceGuess, RecognizerSpec};

#[test]
fn every_method_runs_on_office_cases_and_fft_equals_the_library() {
    let env = load_environment(&common::office()).unwrap();
    let mut settings = Settings::default();
    settings.protocol.grids_per_place = 4;
    (settings.protocol.n_train, settings.protocol.n_test) = (20, 4);
    let checked = settings.check_in(&env).unwrap();
    let data = build_sensed_dataset(&env, &checked, 16, &Silent).unwrap();
    let window = checked.window();
    let per = settings.protocol.grids_per_place;
    // Store cases 1.. of every place, recognise case 0 of every place.
    let (test, train): (Vec<usize>, Vec<usize>) = (0..data.cases.len()).partition(|i| i % per == 0);
    let mut answers: Vec<Vec<PlaceGuess>> = Vec::new();
    for kind in RECOGNIZER_KINDS {
        let spec: RecognizerSpec = toml::from_str(&format!("kind = {kind:?}")).unwrap();
        let mut recognizer = spec.build(window).unwrap();
        for &i in &train {
            let case = &data.cases[i];
            recognizer
                .store(&data.places[case.place], &case.case)
                .unwrap();
        }
        let guesses: Vec<PlaceGuess> = test
            .iter()
            .map(|&t| recognizer.recognize(&data.cases[t].case).unwrap())
            .collect();
        let correct = test
            .iter()
            .zip(&guesses)
            .filter(|&(&t, g)| g.place == data.places[data.cases[t].place])
            .count();
        eprintln!(
            "{}: {correct} of {} correct",
            recognizer.label(),
            test.len()
        );
        for guess in &guesses {
            assert!(data.places.contains(&guess.place), "{kind}: {guess:?}");
            assert!(guess.score.is_finite(), "{kind}: {guess:?}");
            if let Some(at) = guess.estimated_position {
                assert!(at.x.is_finite() && at.y.is_finite(), "{kind}: {guess:?}");
            }
        }
        answers.push(guesses);
    }
    assert_eq!(
        answers[0], answers[4],
        "fft-correlation differs from evidence-grid"
    );
}
