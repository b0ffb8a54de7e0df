//! `cargo xtask bench --tour`: wall time per stop of unsupervised place learning without and
//! with the map's expectations, on the learning tours of every unsupervised study of
//! `experiments/` (the office's, and the other buildings' when their files are there). The
//! studies' CSVs count registrations only: wall times depend on the machine and its load.

use placelearn_harness::{
    bench::{mean_duration, median_duration, time_tour_learning},
    experiment::{Experiment, Scale, StudyKind},
    ops::experiment_files,
    study::StudyRunner,
};
use std::path::Path;
use std::time::Duration;

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

pub fn run(root: &Path, datasets: usize, reps: usize, smoke: bool) -> anyhow::Result<()> {
    let scale = if smoke { Scale::Quick } else { Scale::Full };
    let mut runner = StudyRunner::new();
    for file in experiment_files(&root.join("experiments"))? {
        let exp = Experiment::load(&file, scale)?;
        if exp.file.kind != StudyKind::Unsupervised {
            continue;
        }
        let timings = time_tour_learning(&mut runner, &exp, datasets, reps)?;
        let Some(first) = timings.first() else {
            continue;
        };
        println!(
            "\n{} ({}): {} stops per learning tour, {} datasets, median of {reps} per dataset, {} threads",
            exp.name(),
            file.display(),
            first.stops,
            first.datasets,
            rayon::current_num_threads()
        );
        println!(
            "| condition | ms per stop without (median / mean over datasets) | ms per stop with | registrations per stop without | with | speed-up from expectations |"
        );
        println!("|---|---|---|---|---|---|");
        for t in &timings {
            println!(
                "| {} | {:.2} / {:.2} | {:.2} / {:.2} | {:.1} | {:.1} | {:.2}× |",
                t.condition,
                ms(median_duration(&t.without)),
                ms(mean_duration(&t.without)),
                ms(median_duration(&t.with)),
                ms(mean_duration(&t.with)),
                t.registrations_without,
                t.registrations_with,
                t.speed_up()
            );
        }
        let all = |f: fn(&placelearn_harness::bench::TourTiming) -> &Vec<Duration>| {
            timings
                .iter()
                .flat_map(|t| f(t).iter().copied())
                .collect::<Vec<_>>()
        };
        let (without, with) = (all(|t| &t.without), all(|t| &t.with));
        println!(
            "all conditions: {:.2} ms per stop without expectations, {:.2} ms with (means over conditions and datasets): speed-up {:.2}×",
            ms(mean_duration(&without)),
            ms(mean_duration(&with)),
            mean_duration(&without).as_secs_f64() / mean_duration(&with).as_secs_f64()
        );
    }
    Ok(())
}
