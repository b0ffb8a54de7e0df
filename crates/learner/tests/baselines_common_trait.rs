//! Every method, built from its configuration, runs the same way through `PlaceRecognizer`:
//! store labelled cases, recognise test cases; on clearly different rooms each is right, and the
//! position estimates are what each method promises.

mod common;

use placelearn_grid::GridGeometry;
use placelearn_learner::{
    PlaceGuess, PlaceRecognizer, RecognizerSpec, RegistrationWindow, SensedCase,
    baselines::RECOGNIZER_KINDS,
};

fn run(
    spec: RecognizerSpec,
    window: RegistrationWindow,
    train: &[(String, &SensedCase)],
    test: &[&SensedCase],
) -> Vec<PlaceGuess> {
    let mut recognizer: Box<dyn PlaceRecognizer> = spec.build(window).unwrap();
    for (place, case) in train {
        recognizer.store(place, case).unwrap();
    }
    assert_eq!(recognizer.stored_cases(), train.len());
    test.iter()
        .map(|case| recognizer.recognize(case).unwrap())
        .collect()
}

#[test]
fn every_method_runs_through_the_trait_and_recognises_distinct_rooms() {
    let geometry = GridGeometry::default();
    let window = RegistrationWindow::half_grid(&geometry);
    let data = common::distinct_rooms(geometry, 6, 0.3, 0.15, 8);
    let train: Vec<(String, &SensedCase)> = data
        .iter()
        .step_by(2)
        .map(|(p, c)| (format!("room-{p}"), c))
        .collect();
    let test: Vec<&(usize, SensedCase)> = data.iter().skip(1).step_by(2).collect();
    let test_cases: Vec<&SensedCase> = test.iter().map(|(_, c)| c).collect();
    let mut by_kind = Vec::new();
    for kind in RECOGNIZER_KINDS {
        let spec: RecognizerSpec = toml::from_str(&format!("kind = {kind:?}")).unwrap();
        assert_eq!(spec.needs_readings(), kind.starts_with("elden"));
        let guesses = run(spec, window, &train, &test_cases);
        // Deterministic: the same answers again.
        assert_eq!(guesses, run(spec, window, &train, &test_cases), "{kind}");
        for ((place, case), guess) in test.iter().zip(&guesses) {
            assert_eq!(guess.place, format!("room-{place}"), "{kind}");
            match (kind, guess.estimated_position) {
                ("elden", None) => {}
                ("evidence-grid" | "fft-correlation", Some(at)) => {
                    // Registration corrects the stored case's position to within a cell or two.
                    let error = at.distance(case.position());
                    assert!(error < 0.35, "{kind}: position error {error} m");
                }
                (_, Some(at)) => {
                    // Retrieval: the stored case's position, within the rooms' jitter.
                    let stored = guess.case_index.unwrap();
                    assert_eq!(at, train[stored].1.position(), "{kind}");
                }
                other => panic!("{kind}: unexpected {other:?}"),
            }
        }
        by_kind.push(guesses);
    }
    // F by FFT is the evidence-grid library with F: identical guesses.
    assert_eq!(by_kind[0], by_kind[4]);
}
