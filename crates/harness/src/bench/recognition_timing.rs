//! Wall time per recognition of each method of a baselines study against the size of its
//! library: what `cargo xtask bench --baselines` prints. Wall times depend on the machine and
//! its load, so they never enter a study's CSV.
//!
//! Each method is timed on dataset 0 of its first sweep condition: its library holds the first
//! `N` training cases of run 0's storage order (the protocol's [`partition`]), and every test case
//! of that run is recognised with the method's own `recognize`, as a robot would.

use crate::bench::durations::median_duration;
use crate::error::{HarnessError, Result};
use crate::experiment::file::Experiment;
use crate::experiment::words::method_words;
use crate::progress::Silent;
use crate::protocol::learning_curve::partition;
use crate::seeds::dataset_seed;
use crate::study::runner::StudyRunner;
use std::time::{Duration, Instant};

/// The time of one recognition by one method against one library size.
#[derive(Debug, Clone, PartialEq)]
pub struct RecognitionTiming {
    /// The method's name (the study's `method` column).
    pub method: String,
    /// The method in words.
    pub words: String,
    /// Cases stored.
    pub library_size: usize,
    /// Median over repetitions of the mean wall time of one recognition.
    pub per_recognition: Duration,
}

/// Times every method of `exp` (a baselines study) against each library size in `sizes` (sizes
/// above the protocol's `n_train` are skipped), `reps` repetitions each (the median is given).
///
/// Errors when `exp` has no methods or a method fails on the cases.
pub fn time_recognitions(
    runner: &mut StudyRunner,
    exp: &Experiment,
    sizes: &[usize],
    reps: usize,
) -> Result<Vec<RecognitionTiming>> {
    let first = exp.conditions.first().ok_or_else(|| {
        HarnessError::config(&exp.path, "the study has no conditions".to_string())
    })?;
    // The first condition of each method: the first sweep combination.
    let others = |c: &crate::experiment::file::Condition| c.values[1..].to_vec();
    let mut out = Vec::new();
    for c in exp.conditions.iter().filter(|c| others(c) == others(first)) {
        let Some(method) = &c.method else {
            return Err(HarnessError::config(
                &exp.path,
                "timing recognitions needs a baselines study (kind = \"baselines\")",
            ));
        };
        let cases = runner.sensed_dataset(exp, c, 0, &Silent)?;
        let protocol = c.settings.protocol();
        let pool: Vec<usize> = (0..cases.cases.len()).collect();
        let (test, train) = partition(&pool, protocol, dataset_seed(exp.file.seed, 0), 0, 0);
        let failed = |e: placelearn_learner::LearnerError| HarnessError::Method {
            method: method.name.clone(),
            message: e.to_string(),
        };
        let mut library = method.spec.build(c.settings.window()).map_err(failed)?;
        for &n in sizes.iter().filter(|&&n| n >= 1 && n <= train.len()) {
            for &j in &train[library.stored_cases()..n] {
                let case = &cases.cases[j];
                library
                    .store(&cases.places[case.place], &case.case)
                    .map_err(failed)?;
            }
            let mut times = Vec::with_capacity(reps.max(1));
            for _ in 0..reps.max(1) {
                let start = Instant::now();
                for &t in &test {
                    std::hint::black_box(library.recognize(&cases.cases[t].case).map_err(failed)?);
                }
                times.push(start.elapsed() / test.len() as u32);
            }
            out.push(RecognitionTiming {
                method: method.name.clone(),
                words: method_words(&method.spec),
                library_size: n,
                per_recognition: median_duration(&times),
            });
        }
    }
    Ok(out)
}
