//! `cargo xtask bench --baselines`: wall time per recognition of every method of
//! `experiments/baselines.toml` against the size of its library, on one thread (the study's CSV
//! holds no times: they depend on the machine and its load).

use placelearn_harness::{
    bench::time_recognitions,
    experiment::{Experiment, Scale},
    study::StudyRunner,
};
use std::path::Path;

/// Library sizes timed (those above the study's `n_train` are skipped).
const SIZES: [usize; 4] = [6, 12, 24, 33];

pub fn run(root: &Path, reps: usize, smoke: bool) -> anyhow::Result<()> {
    let path = root.join("experiments/baselines.toml");
    let scale = if smoke { Scale::Quick } else { Scale::Full };
    let exp = Experiment::load(&path, scale)?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let timings =
        pool.install(|| time_recognitions(&mut StudyRunner::new(), &exp, &SIZES, reps))?;
    let first = exp.conditions.first().map_or("base".into(), |c| {
        c.values[1..]
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(", ")
    });
    println!(
        "time per recognition, one thread, median of {reps} (dataset 0 of {}, {first}):",
        path.display()
    );
    println!("| method | cases stored | µs per recognition |\n|---|---|---|");
    for t in &timings {
        println!(
            "| {} | {} | {:.1} |",
            t.words,
            t.library_size,
            t.per_recognition.as_secs_f64() * 1e6
        );
    }
    Ok(())
}
