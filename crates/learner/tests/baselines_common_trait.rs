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
                ("scan-context-translation", Some(at)) => {
                    // The centre search moves the stored case's position by its best centre
                    // (steps of 2 cells, 0.3 m, of a coarse 20 × 60 polar descriptor): within
                    // 0.75 m here (0.62 m at worst on these rooms).
                    let error = at.distance(case.position());
                    assert!(error < 0.75, "{kind}: position error {error} m");
                }
                ("evidence-grid" | "fft-correlation" | "log-odds-correlation", Some(at)) => {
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

#[test]
fn pairwise_methods_recognise_the_first_highest_of_their_pair_scores() {
    let geometry = GridGeometry::default();
    let window = RegistrationWindow::half_grid(&geometry);
    // Random rooms, the robot anywhere: many wrong answers, so the argmax is exercised.
    let data = common::sensed_dataset(geometry, 4, 5, 0.15, 12);
    let specs = [
        ("kind = \"evidence-grid\"", true),
        (
            "kind = \"evidence-grid\"\nmetric = \"moravec-blackwell\"",
            true,
        ),
        ("kind = \"fft-correlation\"", true),
        ("kind = \"elden-nearest\"", true),
        ("kind = \"scan-context\"\ncandidates = 10", false),
        (
            "kind = \"scan-context\"\nmax_turn_sectors = 3\ncandidates = 10",
            false,
        ),
        ("kind = \"elden\"", false),
    ];
    let scan_context_all = RecognizerSpec::ScanContext(Default::default());
    let mut specs: Vec<(RecognizerSpec, bool)> = specs
        .iter()
        .map(|(text, pairwise)| (toml::from_str(text).unwrap(), *pairwise))
        .collect();
    if let RecognizerSpec::ScanContext(mut p) = scan_context_all {
        p.candidates = None;
        specs.push((RecognizerSpec::ScanContext(p), true));
        p.max_turn_sectors = Some(0);
        specs.push((RecognizerSpec::ScanContext(p), true));
    }
    for (spec, pairwise) in specs {
        let mut recognizer = spec.build(window).unwrap();
        let mut labels = Vec::new();
        for (place, case) in data.iter().step_by(2) {
            labels.push(format!("room-{place}"));
            recognizer.store(&labels[labels.len() - 1], case).unwrap();
        }
        for (_, case) in data.iter().skip(1).step_by(2) {
            let guess = recognizer.recognize(case).unwrap();
            let Some(scores) = recognizer.pair_scores(case) else {
                assert!(!pairwise, "{spec:?} gives no pair scores");
                continue;
            };
            assert!(pairwise, "{spec:?} gives pair scores");
            let scores = scores.unwrap();
            assert_eq!(scores.len(), labels.len());
            let mut best = 0;
            for (i, s) in scores.iter().enumerate() {
                if s.score > scores[best].score {
                    best = i;
                }
            }
            assert_eq!(guess.case_index, Some(best), "{spec:?}");
            assert_eq!(guess.place, labels[best], "{spec:?}");
            assert_eq!(guess.score, scores[best].score, "{spec:?}");
            assert_eq!(guess.estimated_position, scores[best].estimated_position);
        }
    }
}
