//! The quick versions of the paper's studies (experiments/*.toml with their `[quick]`
//! overrides) keep the shapes that matter: curves rise, two-position grids are at least as good
//! as one-position grids at equal noise, accuracy ends well above chance, more places need more
//! cases.

mod common;

use placelearn_harness::environment_file::place_names;
use placelearn_harness::experiment::Measure;
use placelearn_harness::progress::Silent;
use placelearn_harness::report::{area, curve};
use placelearn_harness::{Experiment, RunOptions, Scale, StudyResults, Workbench};

fn run(wb: &mut Workbench, name: &str) -> StudyResults {
    let path = common::root().join(format!("experiments/{name}.toml"));
    let exp = Experiment::load(&path, Scale::Quick, place_names).unwrap();
    let out = common::scratch(&format!("quick-{name}"));
    let o = wb
        .run_study(&exp, &out, RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    let _ = std::fs::remove_dir_all(out);
    o.results
}

#[test]
fn quick_studies_keep_the_paper_shapes() {
    let mut wb = Workbench::new();

    // Figure 3: the curve rises and ends well above chance (1/6).
    let fig3 = run(&mut wb, "fig3");
    let acc = curve(&fig3, &[], Measure::Accuracy).unwrap();
    let (first, last) = (acc[0], *acc.last().unwrap());
    assert!(
        last.1 > first.1 + 0.3,
        "fig3 does not rise: {first:?} → {last:?}"
    );
    assert!(
        last.1 > 2.0 * (1.0 / 6.0) + 0.2,
        "fig3 ends near chance: {last:?}"
    );
    let err = curve(&fig3, &[], Measure::PositionErrorM).unwrap();
    assert!(
        err.last().unwrap().1 < err[0].1,
        "position error does not fall: {:?}",
        (err[0], err.last())
    );

    // Figure 4: at every noise level, two-position ≥ one-position at most training counts.
    let fig4 = run(&mut wb, "fig4");
    for e in ["0.0", "0.15", "0.3", "0.45"] {
        let one = curve(
            &fig4,
            &[("strategy.positions", "1"), ("sonar.error", e)],
            Measure::Accuracy,
        );
        let two = curve(
            &fig4,
            &[("strategy.positions", "2"), ("sonar.error", e)],
            Measure::Accuracy,
        );
        let (one, two) = (
            one.unwrap_or_else(|| panic!("no one-position curve at {e}")),
            two.unwrap(),
        );
        let at_least = one
            .iter()
            .zip(&two)
            .filter(|(a, b)| b.1 + 1e-12 >= a.1)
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
    let fig5 = run(&mut wb, "fig5");
    for pos in ["1", "2"] {
        let areas: Vec<f64> = (2..=6)
            .map(|k| {
                area(
                    &curve(
                        &fig5,
                        &[
                            ("strategy.positions", pos),
                            ("protocol.subset_size", &k.to_string()),
                        ],
                        Measure::Accuracy,
                    )
                    .unwrap(),
                )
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
