//! The quick versions of the paper's studies (experiments/*.toml with their `[quick]`
//! overrides) keep the shapes that matter: curves rise, two-position grids are at least as good
//! as one-position grids at equal noise, accuracy ends well above chance, more places need more
//! cases.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::{
    experiment::{Experiment, Scale},
    protocol::{CurvePoint, Measure, curve},
    settings::CheckedSettings,
    study::{RunOptions, StudyResults, StudyRunner},
};

/// The `measure` curve of the first condition of `results` whose settings pass `select`.
fn curve_of(
    results: &StudyResults,
    select: impl Fn(&CheckedSettings) -> bool,
    measure: Measure,
) -> Vec<CurvePoint> {
    let (_, rows) = results
        .conditions
        .iter()
        .find(|(c, _)| select(&c.settings))
        .expect("a condition with these settings");
    curve(rows, measure)
}

/// Mean of a curve over its training counts.
fn area(curve: &[CurvePoint]) -> f64 {
    curve.iter().map(|p| p.mean).sum::<f64>() / curve.len() as f64
}

fn run(runner: &mut StudyRunner, name: &str) -> StudyResults {
    let path = common::root().join(format!("experiments/{name}.toml"));
    let exp = Experiment::load(&path, Scale::Quick).unwrap();
    let out = common::scratch(&format!("quick-{name}"));
    let o = runner
        .run_study(&exp, &out, RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    let _ = std::fs::remove_dir_all(out);
    o.results
}

#[test]
fn quick_studies_keep_the_paper_shapes() {
    let mut runner = StudyRunner::new();

    // Figure 3: the curve rises and ends well above chance (1/6).
    let fig3 = run(&mut runner, "fig3");
    let acc = curve_of(&fig3, |_| true, Measure::Accuracy);
    let (first, last) = (acc[0], *acc.last().unwrap());
    assert!(
        last.mean > first.mean + 0.3,
        "fig3 does not rise: {first:?} → {last:?}"
    );
    assert!(
        last.mean > 2.0 * (1.0 / 6.0) + 0.2,
        "fig3 ends near chance: {last:?}"
    );
    let err = curve_of(&fig3, |_| true, Measure::PositionErrorM);
    assert!(
        err.last().unwrap().mean < err[0].mean,
        "position error does not fall: {:?}",
        (err[0], err.last())
    );

    // Figure 4: at every noise level, two-position ≥ one-position at most training counts.
    let fig4 = run(&mut runner, "fig4");
    for e in [0.0, 0.15, 0.3, 0.45] {
        let at = |positions: usize| {
            curve_of(
                &fig4,
                |s| s.strategy().positions == positions && s.sonar().error == e,
                Measure::Accuracy,
            )
        };
        let (one, two) = (at(1), at(2));
        let at_least = one
            .iter()
            .zip(&two)
            .filter(|(a, b)| b.mean + 1e-12 >= a.mean)
            .count();
        assert!(
            at_least * 2 > one.len(),
            "error {e}: two-position ≥ one-position at only {at_least}/{} counts",
            one.len()
        );
        assert!(
            area(&two) >= area(&one) - 0.01,
            "error {e}: areas {} vs {}",
            area(&one),
            area(&two)
        );
    }

    // Figure 5: more places, slower learning, for both strategies.
    let fig5 = run(&mut runner, "fig5");
    for pos in [1, 2] {
        let areas: Vec<f64> = (2..=6)
            .map(|k| {
                area(&curve_of(
                    &fig5,
                    |s| s.strategy().positions == pos && s.protocol().subset_size == Some(k),
                    Measure::Accuracy,
                ))
            })
            .collect();
        assert!(
            areas[0] > areas[4] + 0.1,
            "{pos}-position: 2 places {} vs 6 places {}",
            areas[0],
            areas[4]
        );
        assert!(
            areas.windows(2).filter(|w| w[1] < w[0]).count() >= 3,
            "{pos}-position areas {areas:?}"
        );
    }
}
