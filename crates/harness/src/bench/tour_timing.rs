//! Wall time per stop of unsupervised place learning, without and with the map's expectations:
//! what `cargo xtask bench --tour` prints. Wall times depend on the machine and its load, so
//! they never enter a study's CSV (which counts registrations instead).
//!
//! Each condition of an unsupervised study is timed on the learning tours of its first
//! datasets (the tours the study learns on): per dataset, the median over repetitions of the
//! wall time of [`learn_tour`] divided by the stops; the grids are simulated before the clock
//! starts, so the time is the learner's alone (preparing each stop's grid, registering it,
//! updating the map).

use crate::bench::durations::{mean_duration, median_duration};
use crate::error::{HarnessError, Result};
use crate::experiment::file::{Experiment, StudyKind};
use crate::experiment::words::condition_words;
use crate::study::runner::StudyRunner;
use crate::study::unsupervised::learn_tour;
use std::time::{Duration, Instant};

/// The cost of learning one condition's tours, without and with expectations.
#[derive(Debug, Clone, PartialEq)]
pub struct TourTiming {
    /// The condition in words.
    pub condition: String,
    /// Stops of each learning tour.
    pub stops: usize,
    /// Datasets timed.
    pub datasets: usize,
    /// Per dataset, the median wall time per stop without expectations.
    pub without: Vec<Duration>,
    /// Per dataset, the median wall time per stop with expectations.
    pub with: Vec<Duration>,
    /// Registrations per stop without expectations, mean over the datasets.
    pub registrations_without: f64,
    /// Registrations per stop with expectations, mean over the datasets.
    pub registrations_with: f64,
}

impl TourTiming {
    /// Mean over datasets of the time per stop without expectations divided by the time with
    /// them: above 1 when expectations save time.
    pub fn speed_up(&self) -> f64 {
        mean_duration(&self.without).as_secs_f64() / mean_duration(&self.with).as_secs_f64()
    }
}

/// Times every condition of `exp` (an unsupervised study) on the learning tours of its first
/// `datasets` datasets (at most the study's), `reps` repetitions each (the median is kept).
///
/// Errors when `exp` is not an unsupervised study or a tour cannot be simulated.
pub fn time_tour_learning(
    runner: &mut StudyRunner,
    exp: &Experiment,
    datasets: usize,
    reps: usize,
) -> Result<Vec<TourTiming>> {
    if exp.file.kind != StudyKind::Unsupervised {
        return Err(HarnessError::config(
            &exp.path,
            "timing tours needs an unsupervised study (kind = \"unsupervised\")",
        ));
    }
    let mut out = Vec::new();
    for c in &exp.conditions {
        let count = datasets.min(c.settings.protocol().datasets).max(1);
        let mut timing = TourTiming {
            condition: condition_words(c),
            stops: c.settings.tour().stops,
            datasets: count,
            without: Vec::new(),
            with: Vec::new(),
            registrations_without: 0.0,
            registrations_with: 0.0,
        };
        for d in 0..count {
            let tours = runner.tours(exp, c, d)?;
            let stops = tours.0.stops.len().max(1);
            for expectations in [false, true] {
                let mut times = Vec::with_capacity(reps.max(1));
                let mut registrations = 0;
                for _ in 0..reps.max(1) {
                    let start = Instant::now();
                    let (_, outcomes) = learn_tour(&c.settings, &tours.0, expectations)?;
                    times.push(start.elapsed() / stops as u32);
                    registrations = outcomes.iter().map(|o| o.registrations).sum::<usize>();
                }
                let per_stop = registrations as f64 / stops as f64 / count as f64;
                if expectations {
                    timing.with.push(median_duration(&times));
                    timing.registrations_with += per_stop;
                } else {
                    timing.without.push(median_duration(&times));
                    timing.registrations_without += per_stop;
                }
            }
        }
        out.push(timing);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_speed_up_is_the_ratio_of_mean_times_per_stop() {
        let ms = |v: u64| Duration::from_millis(v);
        let t = TourTiming {
            condition: "c".into(),
            stops: 2,
            datasets: 2,
            without: vec![ms(4), ms(8)],
            with: vec![ms(2), ms(4)],
            registrations_without: 1.0,
            registrations_with: 1.0,
        };
        assert_eq!(t.speed_up(), 2.0);
    }
}
