//! The paper's learning-curve protocol: random partitions into training and test grids, a random
//! storage order, and after each stored case the test accuracy and position error.

use crate::checked_settings::CheckedProtocol;
use crate::dataset::Dataset;
use crate::seeds::{STREAM_RUNS, rng_for};
use crate::settings::ProtocolSettings;
use crate::statistics::RunningStats;
use placelearn_grid::GridGeometry;
use placelearn_learner::{NearestCase, Registration, estimated_position};
use rand::seq::SliceRandom;

/// Statistics over runs at one number of training cases.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PointStats {
    /// Per-run test accuracy.
    pub accuracy: RunningStats,
    /// Per-run mean position error over the test cases, metres.
    pub position_error_m: RunningStats,
}

/// A learning curve: `points[k - 1]` holds the statistics after `k` stored cases.
#[derive(Debug, Clone, PartialEq)]
pub struct LearningCurve {
    /// One point per number of training cases, from 1.
    pub points: Vec<PointStats>,
    /// Per-run accuracy averaged over all training counts (area under the curve).
    pub accuracy_area: RunningStats,
}

/// All `k`-subsets of `0..n`, in lexicographic order.
pub fn subsets(n: usize, k: usize) -> Vec<Vec<usize>> {
    fn rec(start: usize, n: usize, k: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == k {
            out.push(cur.clone());
            return;
        }
        for i in start..n {
            if n - i < k - cur.len() {
                break;
            }
            cur.push(i);
            rec(i + 1, n, k, cur, out);
            cur.pop();
        }
    }
    let mut out = Vec::new();
    rec(0, n, k, &mut Vec::with_capacity(k), &mut out);
    out
}

/// The partition of one run: `(test, train in storage order)`.
///
/// # Panics
///
/// When the pool is smaller than `n_test + n_train`; [`crate::settings::Settings::check`]
/// rejects such settings before any work starts.
pub fn partition(
    pool: &[usize],
    protocol: &ProtocolSettings,
    seed: u64,
    subset: usize,
    run: usize,
) -> (Vec<usize>, Vec<usize>) {
    assert!(
        pool.len() >= protocol.n_test + protocol.n_train,
        "pool of {} grids is smaller than n_test + n_train = {} (unvalidated settings)",
        pool.len(),
        protocol.n_test + protocol.n_train
    );
    let mut order = pool.to_vec();
    order.shuffle(&mut rng_for(
        seed,
        &[STREAM_RUNS, subset as u64, run as u64],
    ));
    let test = order[..protocol.n_test].to_vec();
    let train = order[protocol.n_test..protocol.n_test + protocol.n_train].to_vec();
    (test, train)
}

/// What the learner answers for test grid `test` after each stored case of `train` (in storage
/// order): the winning dataset grid and its registration, by the learner's one recognition rule
/// ([`NearestCase`]). `register(test, stored)` gives the registration of dataset grid `test`
/// against stored grid `stored`.
pub fn recognition_trace(
    test: usize,
    train: &[usize],
    register: &dyn Fn(usize, usize) -> Registration,
) -> Vec<(usize, Registration)> {
    let mut nearest = NearestCase::default();
    train
        .iter()
        .map(|&stored| {
            nearest.offer(stored, register(test, stored));
            let (winner, reg) = nearest.best().expect("a case was offered");
            (winner, *reg)
        })
        .collect()
}

/// Runs the protocol. `register(test, stored)` gives the registration of dataset grid `test`
/// against stored grid `stored` (a lookup into a [`crate::ScoreMatrix`], or a fresh computation).
///
/// After each stored case every test grid is recognised by [`recognition_trace`]; the estimated
/// position is the learner's [`estimated_position`]. In subset mode every subset's runs are
/// pooled (equal runs per subset, so the mean is the average of the subsets' means).
pub fn run_protocol(
    dataset: &Dataset,
    geometry: &GridGeometry,
    protocol: &CheckedProtocol,
    seed: u64,
    register: &dyn Fn(usize, usize) -> Registration,
) -> LearningCurve {
    let place_sets = match protocol.subset_size {
        Some(k) => subsets(dataset.places.len(), k),
        None => vec![(0..dataset.places.len()).collect()],
    };
    let mut points = vec![PointStats::default(); protocol.n_train];
    let mut correct = vec![0usize; protocol.n_train];
    let mut error_sum = vec![0.0f64; protocol.n_train];
    let mut accuracy_area = RunningStats::default();
    for (s, places) in place_sets.iter().enumerate() {
        let pool = dataset.pool(places);
        for run in 0..protocol.runs {
            let (test, train) = partition(&pool, protocol, seed, s, run);
            correct.iter_mut().for_each(|c| *c = 0);
            error_sum.iter_mut().for_each(|e| *e = 0.0);
            for &t in &test {
                let truth = &dataset.grids[t];
                for (k, (winner, reg)) in recognition_trace(t, &train, register).iter().enumerate()
                {
                    let stored = &dataset.grids[*winner];
                    if stored.place == truth.place {
                        correct[k] += 1;
                    }
                    let estimate = estimated_position(stored.position, reg, geometry);
                    error_sum[k] += estimate.distance(truth.position);
                }
            }
            let n_test = test.len() as f64;
            for k in 0..protocol.n_train {
                points[k].accuracy.push(correct[k] as f64 / n_test);
                points[k].position_error_m.push(error_sum[k] / n_test);
            }
            let total: usize = correct.iter().sum();
            accuracy_area.push(total as f64 / (n_test * protocol.n_train as f64));
        }
    }
    LearningCurve {
        points,
        accuracy_area,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subsets_are_lexicographic_and_complete() {
        assert_eq!(
            subsets(4, 2),
            vec![
                vec![0, 1],
                vec![0, 2],
                vec![0, 3],
                vec![1, 2],
                vec![1, 3],
                vec![2, 3]
            ]
        );
        assert_eq!(subsets(6, 3).len(), 20);
        assert_eq!(subsets(6, 6).len(), 1);
    }

    #[test]
    fn partitions_are_disjoint_and_seeded() {
        let p = ProtocolSettings {
            n_train: 5,
            n_test: 2,
            ..ProtocolSettings::default()
        };
        let pool: Vec<usize> = (10..20).collect();
        let (test, train) = partition(&pool, &p, 9, 0, 3);
        assert_eq!((test.len(), train.len()), (2, 5));
        assert!(test.iter().all(|t| !train.contains(t)));
        assert_eq!(partition(&pool, &p, 9, 0, 3), (test.clone(), train.clone()));
        assert_ne!(partition(&pool, &p, 9, 0, 4), (test, train));
    }
}

#[cfg(test)]
mod unbiased_partitions {
    use super::*;

    /// With one stored case, accuracy depends only on the partitions: its expectation is
    /// (g − 1)/(N − 1) for g grids per place out of N. A biased shuffle or seed would show.
    #[test]
    fn one_case_accuracy_matches_its_expectation() {
        let p = ProtocolSettings {
            n_train: 33,
            n_test: 3,
            ..ProtocolSettings::default()
        };
        let pool: Vec<usize> = (0..36).collect();
        let runs = 40_000;
        let mut same = 0usize;
        for run in 0..runs {
            let (test, train) = partition(&pool, &p, 1995, 0, run);
            same += test.iter().filter(|&&t| t / 6 == train[0] / 6).count();
        }
        let rate = same as f64 / (runs * 3) as f64;
        let expected = 5.0 / 35.0;
        // Standard error ≈ 0.001 at 40 000 runs; allow 5 of them.
        assert!(
            (rate - expected).abs() < 0.005,
            "rate {rate}, expected {expected}"
        );
    }
}
