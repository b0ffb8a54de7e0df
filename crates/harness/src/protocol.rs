//! The paper's learning-curve protocol: random partitions into training and test grids, a random
//! storage order, and after each stored case the test accuracy and position error.

use crate::dataset::Dataset;
use crate::seeds::{STREAM_RUNS, rng_for};
use crate::settings::ProtocolSettings;
use crate::statistics::RunningStats;
use placelearn_grid::{GridGeometry, Point2};
use placelearn_learner::Registration;
use rand::seq::SliceRandom;

/// Statistics over runs at one number of training cases.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CurvePoint {
    /// Per-run test accuracy.
    pub accuracy: RunningStats,
    /// Per-run mean position error over the test cases, metres.
    pub position_error_m: RunningStats,
}

/// A learning curve: `points[k - 1]` holds the statistics after `k` stored cases.
#[derive(Debug, Clone, PartialEq)]
pub struct LearningCurve {
    /// One point per number of training cases, from 1.
    pub points: Vec<CurvePoint>,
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
/// When the pool is smaller than `n_test + n_train`; [`crate::settings::Settings::validate`]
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

/// Runs the protocol. `register(test, stored)` gives the registration of dataset grid `test`
/// against stored grid `stored` (a lookup into a [`crate::ScoreMatrix`], or a fresh computation).
///
/// Recognition is nearest neighbour over the cases stored so far: the highest score wins, ties
/// go to the case stored first. The estimated position is the winning case's position plus the
/// registration shift. In subset mode every subset's runs are pooled (equal runs per subset, so
/// the mean is the average of the subsets' means).
pub fn run_protocol(
    dataset: &Dataset,
    geometry: &GridGeometry,
    protocol: &ProtocolSettings,
    seed: u64,
    register: &dyn Fn(usize, usize) -> Registration,
) -> LearningCurve {
    let place_sets = match protocol.subset_size {
        Some(k) => subsets(dataset.places.len(), k),
        None => vec![(0..dataset.places.len()).collect()],
    };
    let mut points = vec![CurvePoint::default(); protocol.n_train];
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
                let mut best: Option<(Registration, usize)> = None;
                for (k, &j) in train.iter().enumerate() {
                    let reg = register(t, j);
                    if best.as_ref().is_none_or(|(b, _)| reg.score > b.score) {
                        best = Some((reg, j));
                    }
                    let (reg, j) = best.as_ref().expect("set above");
                    let stored = &dataset.grids[*j];
                    if stored.place == truth.place {
                        correct[k] += 1;
                    }
                    let (dx, dy) = reg.shift_m(geometry);
                    let estimate = Point2::new(stored.position.x + dx, stored.position.y + dy);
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
