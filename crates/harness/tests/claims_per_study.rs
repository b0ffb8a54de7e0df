//! A claim listed by two studies (the same prediction tested in two worlds) is judged on each,
//! in run order; a claim no study lists is "not run" once.

mod common;

use placelearn_harness::progress::Silent;
use placelearn_harness::{
    claims::{Claim, Verdict},
    experiment::{Experiment, Scale},
    report::check_claims,
    study::{RunOptions, StudyRunner},
};

const STUDY: &str = r#"
claims = ["1"]

[settings.protocol]
datasets = 2
grids_per_place = 3
runs = 5
n_train = 12
n_test = 3

[settings.strategy]
scans_per_position = 5
"#;

#[test]
fn a_claim_of_two_studies_gets_two_verdicts() {
    let dir = common::scratch("claims-per-study");
    let mut runner = StudyRunner::new();
    let outcomes: Vec<_> = ["first", "second"]
        .iter()
        .map(|name| {
            let path = common::write_experiment(&dir, name, STUDY);
            let exp = Experiment::load(&path, Scale::Full).unwrap();
            let o = runner
                .run_study(&exp, &dir.join("out"), RunOptions::default(), &Silent)
                .unwrap()
                .unwrap();
            (exp, o)
        })
        .collect();
    let checks = check_claims(&outcomes);
    let rises: Vec<_> = checks
        .iter()
        .filter(|c| c.claim == Claim::AccuracyRises)
        .map(|c| c.study.clone())
        .collect();
    assert_eq!(rises, vec![Some("first".into()), Some("second".into())]);
    let others: Vec<_> = checks
        .iter()
        .filter(|c| c.claim != Claim::AccuracyRises)
        .collect();
    assert_eq!(others.len(), Claim::ALL.len() - 1);
    // Claims the simulator cannot test say so; the others were not run.
    assert!(others.iter().all(|c| c.judgement.verdict
        == match c.claim.untestable() {
            Some(_) => Verdict::Untestable,
            None => Verdict::NotRun,
        }));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_study_that_explains_no_claim_states_its_contrasts_in_its_section() {
    let dir = common::scratch("report-contrasts");
    let body = r#"
[settings.protocol]
datasets = 2
grids_per_place = 3
runs = 5
n_train = 12
n_test = 3

[settings.strategy]
scans_per_position = 5

[[sweep]]
key = "sonar.error"
values = [0.0, 0.3]

[[contrasts]]
name = "quiet against noisy"
a = { "sonar.error" = 0.0 }
b = { "sonar.error" = 0.3 }
"#;
    let path = common::write_experiment(&dir, "noisy", body);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let o = StudyRunner::new()
        .run_study(&exp, &dir.join("out"), RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    placelearn_harness::report::write_report(&[(exp, o)], Scale::Full, &dir).unwrap();
    let studies = std::fs::read_to_string(dir.join("STUDIES.md")).unwrap();
    let section = &studies[studies.find("## ").expect("the study's section")..];
    assert!(
        section.contains("Paired comparisons") && section.contains("- quiet against noisy: "),
        "{section}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
