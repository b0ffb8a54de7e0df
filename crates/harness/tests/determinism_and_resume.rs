//! Same file and seed → byte-identical CSV for any thread count and on a rerun; an interrupted
//! sweep keeps its finished conditions and resumes to the same final CSV.

mod common;

use placelearn_grid::Pose;
use placelearn_harness::files::load_environment;
use placelearn_harness::progress::Silent;
use placelearn_harness::study::partial_dir;
use placelearn_harness::{
    experiment::{Experiment, Scale},
    study::{RunOptions, StudyRunner},
};
use placelearn_sim::{RobotSpec, SonarParams};
use std::path::Path;

fn run_csv(exp: &Experiment, out: &Path, threads: usize) -> String {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut runner = StudyRunner::new();
        let o = runner
            .run_study(exp, out, RunOptions::default(), &Silent)
            .unwrap()
            .unwrap();
        let csv = std::fs::read_to_string(out.join(format!("{}.csv", exp.name()))).unwrap();
        assert_eq!(csv, o.results.to_csv());
        csv
    })
}

#[test]
fn csv_is_identical_for_one_and_two_threads_and_reruns() {
    let dir = common::scratch("determinism");
    let path = common::write_experiment(&dir, "tiny", common::TINY_STUDY);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let one = run_csv(&exp, &dir.join("t1"), 1);
    let two = run_csv(&exp, &dir.join("t2"), 2);
    let again = run_csv(&exp, &dir.join("t3"), 2);
    assert_eq!(one, two);
    assert_eq!(two, again);
    // Both conditions, each with the rows of its 2 datasets and its pooled rows.
    for error in ["0.0", "0.3"] {
        for dataset in ["0", "1", "all"] {
            assert!(
                one.contains(&format!("tiny,{error},{dataset},6,accuracy_area,")),
                "{error} {dataset}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// Runs `exp` in a fresh workbench and stops it after one freshly computed unit (the first
/// dataset of the first condition), as an interruption would.
fn interrupt_after_first_unit(
    exp: &Experiment,
    out: &Path,
) -> Option<placelearn_harness::study::StudyOutcome> {
    let options = RunOptions {
        force: false,
        stop_after: Some(1),
    };
    StudyRunner::new()
        .run_study(exp, out, options, &Silent)
        .unwrap()
}

#[test]
fn interrupted_sweep_resumes_to_the_same_csv() {
    let dir = common::scratch("resume");
    let path = common::write_experiment(&dir, "tiny", common::TINY_STUDY);
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let reference = run_csv(&exp, &dir.join("whole"), 2);

    let out = dir.join("interrupted");
    let stopped = interrupt_after_first_unit(&exp, &out);
    assert!(stopped.is_none(), "the run should stop after one unit");
    let partial = partial_dir(&out, "tiny");
    let finished: Vec<_> = std::fs::read_dir(&partial)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(finished.len(), 1, "{finished:?}");
    assert!(
        !out.join("tiny.csv").exists(),
        "no final CSV before the study completes"
    );
    let first_part = std::fs::read_to_string(&finished[0]).unwrap();
    assert!(reference.contains(first_part.lines().nth(1).unwrap()));

    // A fresh process (new workbench) resumes: one unit read back, the other three computed.
    let mut runner = StudyRunner::new();
    let o = runner
        .run_study(&exp, &out, RunOptions::default(), &Silent)
        .unwrap()
        .unwrap();
    assert_eq!(o.resumed, 1);
    assert_eq!(
        std::fs::read_to_string(out.join("tiny.csv")).unwrap(),
        reference
    );
    assert!(
        !partial.exists(),
        "partial results are removed once the study is complete"
    );

    // --force ignores leftovers of an interrupted run.
    interrupt_after_first_unit(&exp, &out);
    let mut runner = StudyRunner::new();
    let o = runner
        .run_study(
            &exp,
            &out,
            RunOptions {
                force: true,
                stop_after: None,
            },
            &Silent,
        )
        .unwrap()
        .unwrap();
    assert_eq!(o.resumed, 0);
    let _ = std::fs::remove_dir_all(dir);
}

/// FNV-1a over the bit patterns of the readings.
fn digest(values: impl Iterator<Item = f64>) -> u64 {
    values.fold(0xcbf2_9ce4_8422_2325u64, |h, v| {
        v.to_bits()
            .to_le_bytes()
            .iter()
            .fold(h, |h, b| (h ^ *b as u64).wrapping_mul(0x100_0000_01b3))
    })
}

#[test]
fn golden_digest_of_simulated_readings() {
    // Pins the simulator: a change to geometry, ray casting, noise or quantisation shows here.
    // To re-bless after an intended change, print the new digest and replace GOLDEN.
    const GOLDEN: u64 = 0xd15f_a51f_453b_5ab6;
    let env = load_environment(&common::office()).unwrap();
    let sonar = SonarParams::default();
    let robot = RobotSpec::nomad_200();
    let mut rng = placelearn_harness::seeds::rng_for(1995, &[42]);
    let mut ranges = Vec::new();
    for i in 0..10 {
        let pose = Pose::new(2.5, 2.0, i as f64 * 0.1);
        ranges.extend(
            sonar
                .scan_ring(&env, &robot, pose, &mut rng)
                .iter()
                .map(|r| r.range_m),
        );
    }
    let d = digest(ranges.iter().copied());
    assert_eq!(d, GOLDEN, "simulator readings changed: digest {d:#018x}");
}
