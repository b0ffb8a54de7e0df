//! The paper's learning-curve protocol: random partitions into training and test grids, a random
//! storage order, and after each stored case the test accuracy and position error.

use crate::protocol::deciding_offers::{PairRegistrations, deciding_offers};
use crate::protocol::measure::{Measure, NEAREST_BINS, nearest_bin_of};
use crate::protocol::statistics::RunningStats;
use crate::seeds::{STREAM_RUNS, rng_for};
use crate::settings::checked::CheckedProtocol;
use crate::settings::raw::ProtocolSettings;
use crate::simulate::dataset::Dataset;
use placelearn_grid::{GridGeometry, Point2};
use placelearn_learner::{NearestCase, Registration, estimated_position};
use rand::seq::SliceRandom;
use rayon::prelude::*;

/// Statistics over runs at one number of training cases: one [`RunningStats`] per measure of
/// [`Measure::CURVE`], in that order.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PointStats {
    /// Per-run values of each curve measure.
    pub measures: [RunningStats; Measure::CURVE.len()],
}

impl PointStats {
    /// The statistics of `measure` (a curve measure).
    pub fn get(&self, measure: Measure) -> Option<&RunningStats> {
        Measure::CURVE
            .iter()
            .position(|&m| m == measure)
            .map(|i| &self.measures[i])
    }
}

/// A learning curve: `points[k - 1]` holds the statistics after `k` stored cases.
#[derive(Debug, Clone, PartialEq)]
pub struct LearningCurve {
    /// One point per number of training cases, from 1.
    pub points: Vec<PointStats>,
    /// Per-run accuracy averaged over all training counts (area under the curve).
    pub accuracy_area: RunningStats,
    /// Per distance bin ([`crate::protocol::measure::NEAREST_BIN_EDGES_M`]): whether each test grid was
    /// recognised after the last stored case (1 or 0), binned by the distance from its position
    /// to the nearest stored case of its own place.
    pub accuracy_nearest: [RunningStats; NEAREST_BINS],
    /// Per place of the dataset (studies with `protocol.coverage`; empty otherwise): whether
    /// each of its test grids was recognised after the last stored case (1 or 0).
    pub accuracy_by_place: Vec<RunningStats>,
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
/// When the pool is smaller than `n_test + n_train`; [`crate::settings::raw::Settings::check`]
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

/// What the learner answers after each stored case, given the registration of the test grid
/// against each stored case in storage order: the winning case and its registration, by the
/// learner's one recognition rule ([`NearestCase`]).
pub fn recognition_trace(offers: &[(usize, Registration)]) -> Vec<(usize, Registration)> {
    recognition_trace_among(offers.iter().copied().map(Some))
}

/// [`recognition_trace`] when some stored cases do not compete ([`competing_cases`]), or cannot
/// change the answer ([`deciding_offers`]): `None`
/// for a stored case that is not offered, and the answer after it is the one before.
///
/// # Panics
///
/// When the first stored case does not compete: [`competing_cases`] and [`deciding_offers`]
/// always offer it.
pub fn recognition_trace_among(
    offers: impl IntoIterator<Item = Option<(usize, Registration)>>,
) -> Vec<(usize, Registration)> {
    let mut nearest = NearestCase::default();
    offers
        .into_iter()
        .map(|offer| {
            if let Some((case, reg)) = offer {
                nearest.offer(case, reg);
            }
            let (winner, reg) = nearest.best().expect("the first stored case competes");
            (winner, *reg)
        })
        .collect()
}

/// The stored cases that compete for a test grid ([`ProtocolSettings::competing_cases`]):
/// every case of its own place (`own(case)`) and the first `cap` of the other places', in
/// storage order; `None` for the others. Every case competes when `cap` is `None`.
pub fn competing_cases(
    cases: &[usize],
    own: impl Fn(usize) -> bool,
    cap: Option<usize>,
) -> Vec<Option<usize>> {
    let mut others = 0usize;
    cases
        .iter()
        .map(|&case| {
            if own(case) {
                return Some(case);
            }
            others += 1;
            (cap.is_none_or(|cap| others <= cap)).then_some(case)
        })
        .collect()
}

/// One answer of a learner about one test grid: the place it names (an index into
/// [`Dataset::places`]; `None` when it cannot answer, which counts as wrong) and where it puts
/// the robot, when the method says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Answer {
    /// The recognised place.
    pub place: Option<usize>,
    /// The estimated position, metres.
    pub position: Option<Point2>,
}

/// What a learner answers about one test grid of a run, after each stored case.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TestAnswers {
    /// `answers[k]`: the answer after `k + 1` stored cases (one per training case).
    pub answers: Vec<Answer>,
    /// `true_place[k]`: the position estimate after `k + 1` stored cases when only the stored
    /// cases of the test grid's own place compete (`None` until one is stored). Empty when the
    /// method gives no such estimate.
    pub true_place: Vec<Option<Point2>>,
    /// `heading_error[k]`: the heading error ([`heading_error_deg`]) of the answer after
    /// `k + 1` stored cases when it is correct and the learner estimates a heading; empty when
    /// the method estimates none.
    pub heading_error: Vec<Option<f64>>,
    /// `margin[k]`: after `k + 1` stored cases, the score of the best stored case of the test
    /// grid's own place minus that of the best case of any other place ([`Measure::Margin`]);
    /// `None` until both are stored. Empty unless the protocol records coverage and the method
    /// scores its cases.
    pub margin: Vec<Option<f64>>,
}

/// The answers of one run: `answers(test, train)` gives, for each test grid in `test` order,
/// what the learner answers after each case of `train` is stored in that order (or why it
/// could not).
pub type RunAnswers<'a, E> =
    dyn Fn(&[usize], &[usize]) -> std::result::Result<Vec<TestAnswers>, E> + Sync + 'a;

/// Per-run sums at each training count, reset for every run.
struct RunSums {
    correct: Vec<usize>,
    /// (sum, count) of the position error over every test grid with an estimate, over
    /// correctly and wrongly recognised ones, and against the true place's cases only.
    error: Vec<(f64, usize)>,
    correct_error: Vec<(f64, usize)>,
    wrong_error: Vec<(f64, usize)>,
    true_place_error: Vec<(f64, usize)>,
    /// (sum, count) of the heading error over correctly recognised test grids.
    heading_error: Vec<(f64, usize)>,
    /// (sum, count) of the distance to the nearest stored same-place case, and of the margin.
    coverage: Vec<(f64, usize)>,
    margin: Vec<(f64, usize)>,
}

impl RunSums {
    fn new(n: usize) -> Self {
        Self {
            correct: vec![0; n],
            error: vec![(0.0, 0); n],
            correct_error: vec![(0.0, 0); n],
            wrong_error: vec![(0.0, 0); n],
            true_place_error: vec![(0.0, 0); n],
            heading_error: vec![(0.0, 0); n],
            coverage: vec![(0.0, 0); n],
            margin: vec![(0.0, 0); n],
        }
    }
}

/// Adds `value` to a `(sum, count)`.
fn add(sum: &mut (f64, usize), value: f64) {
    *sum = (sum.0 + value, sum.1 + 1);
}

/// Pushes `sum / count` when any test grid contributed.
fn push_mean(stats: &mut RunningStats, (sum, count): (f64, usize)) {
    if count > 0 {
        stats.push(sum / count as f64);
    }
}

/// `|a − b|` for two angles in degrees, wrapped to `[0, 180]`.
pub fn angle_difference_deg(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// The heading error of a correct recognition ([`Measure::HeadingErrorDeg`]): the estimated
/// heading correction against the true one, `e_case − e_test` (the compass errors the winning
/// case's and the test grid's grids were built with).
pub fn heading_error_deg(
    estimated_correction_deg: f64,
    case_error_deg: f64,
    test_error_deg: f64,
) -> f64 {
    angle_difference_deg(estimated_correction_deg, case_error_deg - test_error_deg)
}

/// A registration's heading correction, degrees: `heading(test, stored)`.
pub type HeadingLookup<'a> = &'a (dyn Fn(usize, usize) -> f64 + Sync);

/// The margin after each offer ([`TestAnswers::margin`]): the best score among the offers of the
/// own place so far (`own(case)`) minus the best among the others so far; `None` until both
/// exist. A stored case that does not compete ([`competing_cases`]) is `None` and changes nothing.
pub fn margins_among(
    offers: impl IntoIterator<Item = Option<(usize, Registration)>>,
    own: impl Fn(usize) -> bool,
) -> Vec<Option<f64>> {
    let (mut best_own, mut best_other) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    offers
        .into_iter()
        .map(|offer| {
            if let Some((case, reg)) = offer {
                let best = match own(case) {
                    true => &mut best_own,
                    false => &mut best_other,
                };
                *best = best.max(reg.score);
            }
            (best_own.is_finite() && best_other.is_finite()).then_some(best_own - best_other)
        })
        .collect()
}

/// Runs the protocol with no heading to estimate (a perfect compass, translation-only
/// registration): [`run_protocol_with_heading`] without heading errors.
pub fn run_protocol(
    dataset: &Dataset,
    geometry: &GridGeometry,
    protocol: &CheckedProtocol,
    seed: u64,
    register: &dyn PairRegistrations,
) -> LearningCurve {
    run_protocol_with_heading(dataset, geometry, protocol, seed, register, None)
}

/// Runs the protocol with the paper's learner. `register` gives the registration of dataset grid
/// `test` against stored grid `stored` (a [`ScoreMatrix`](crate::protocol::ScoreMatrix), or a
/// closure that registers afresh); only the registrations that can change an answer are asked
/// for exactly ([`deciding_offers`]).
///
/// After each stored case every test grid is recognised by [`recognition_trace`] among the
/// stored cases that compete ([`competing_cases`]: all, unless `protocol.competing_cases`
/// caps the other places' cases); the estimated
/// position is the learner's [`estimated_position`]; the true-place estimate is the same rule
/// restricted to the test grid's own place's stored cases. With `heading = Some(h)`,
/// `h(test, stored)` is the heading correction of that registration (degrees; 0 when no
/// rotation is searched) and the curve also records the heading error of the correctly
/// recognised test grids ([`heading_error_deg`]); the position estimate is the same rule, with
/// the shift of the rotated registration. The rest is [`run_protocol_answers`].
pub fn run_protocol_with_heading(
    dataset: &Dataset,
    geometry: &GridGeometry,
    protocol: &CheckedProtocol,
    seed: u64,
    register: &dyn PairRegistrations,
    heading: Option<HeadingLookup<'_>>,
) -> LearningCurve {
    let answers = |test: &[usize], train: &[usize]| {
        let answered: Vec<TestAnswers> = test
            .iter()
            .map(|&t| {
                let truth = dataset.grids[t].place;
                let answer = |winner: usize, reg: &Registration| Answer {
                    place: Some(dataset.grids[winner].place),
                    position: Some(estimated_position(
                        dataset.grids[winner].position,
                        reg,
                        geometry,
                    )),
                };
                let own = |j: usize| dataset.grids[j].place == truth;
                // Every own case competes, so the own place's nearest case is among them.
                let competing = deciding_offers(
                    register,
                    t,
                    competing_cases(train, own, protocol.competing_cases),
                    own,
                    protocol.coverage,
                );
                let mut own_place = NearestCase::default();
                let true_place = competing
                    .iter()
                    .map(|offer| {
                        if let Some((stored, reg)) = *offer
                            && own(stored)
                        {
                            own_place.offer(stored, reg);
                        }
                        own_place.best().and_then(|(w, r)| answer(w, r).position)
                    })
                    .collect();
                let trace = recognition_trace_among(competing.iter().copied());
                let margin = match protocol.coverage {
                    true => margins_among(competing.iter().copied(), own),
                    false => Vec::new(),
                };
                let heading_error = match heading {
                    Some(h) => trace
                        .iter()
                        .map(|(w, _)| {
                            (dataset.grids[*w].place == truth).then(|| {
                                heading_error_deg(
                                    h(t, *w),
                                    dataset.grids[*w].compass_error_deg,
                                    dataset.grids[t].compass_error_deg,
                                )
                            })
                        })
                        .collect(),
                    None => Vec::new(),
                };
                TestAnswers {
                    answers: trace.iter().map(|(w, r)| answer(*w, r)).collect(),
                    true_place,
                    heading_error,
                    margin,
                }
            })
            .collect();
        Ok::<_, std::convert::Infallible>(answered)
    };
    match run_protocol_answers(dataset, protocol, seed, &answers) {
        Ok(curve) => curve,
        Err(never) => match never {},
    }
}

/// Runs the protocol with any learner: the partitions and storage orders of [`partition`] (the
/// same for every learner, so comparisons are paired), the learner's answers from `answers`
/// (computed for the runs in parallel), and the measures. Fails with a run's error when the
/// answers of any run fail.
///
/// Besides accuracy and position error over every test grid (over those with an estimate, when
/// the method does not always give one), the curve records the position error of correctly and
/// of wrongly recognised test grids, the error against the own place's stored cases only (when
/// the answers give it), and after the last stored case the accuracy by the distance to the
/// nearest stored case of the test grid's place. In subset mode every subset's runs are pooled
/// (equal runs per subset, so the mean is the average of the subsets' means).
pub fn run_protocol_answers<E: Send>(
    dataset: &Dataset,
    protocol: &CheckedProtocol,
    seed: u64,
    answers: &RunAnswers<'_, E>,
) -> std::result::Result<LearningCurve, E> {
    let place_sets = match protocol.subset_size {
        Some(k) => subsets(dataset.places.len(), k),
        None => vec![(0..dataset.places.len()).collect()],
    };
    let n_train = protocol.n_train;
    let mut points = vec![PointStats::default(); n_train];
    let mut accuracy_area = RunningStats::default();
    let mut accuracy_nearest = [RunningStats::default(); NEAREST_BINS];
    let mut accuracy_by_place = match protocol.coverage {
        true => vec![RunningStats::default(); dataset.places.len()],
        false => Vec::new(),
    };
    for (s, places) in place_sets.iter().enumerate() {
        let pool = dataset.pool(places);
        let runs = (0..protocol.runs)
            .into_par_iter()
            .map(|run| {
                let (test, train) = partition(&pool, protocol, seed, s, run);
                let answered = answers(&test, &train)?;
                Ok((test, train, answered))
            })
            .collect::<std::result::Result<Vec<_>, E>>()?;
        for (test, train, answered) in runs {
            assert_eq!(answered.len(), test.len(), "one answer list per test grid");
            let mut sums = RunSums::new(n_train);
            for (&t, test_answers) in test.iter().zip(&answered) {
                let truth = &dataset.grids[t];
                let error_of = |at: Option<Point2>| at.map(|p| p.distance(truth.position));
                for (k, answer) in test_answers.answers.iter().enumerate() {
                    let right = answer.place == Some(truth.place);
                    if right {
                        sums.correct[k] += 1;
                    }
                    if let Some(error) = error_of(answer.position) {
                        add(&mut sums.error[k], error);
                        let split = match right {
                            true => &mut sums.correct_error[k],
                            false => &mut sums.wrong_error[k],
                        };
                        add(split, error);
                    }
                }
                for (k, &at) in test_answers.true_place.iter().enumerate() {
                    if let Some(error) = error_of(at) {
                        add(&mut sums.true_place_error[k], error);
                    }
                }
                for (k, e) in test_answers.heading_error.iter().enumerate() {
                    if let Some(e) = e {
                        add(&mut sums.heading_error[k], *e);
                    }
                }
                for (k, m) in test_answers.margin.iter().enumerate() {
                    if let Some(m) = m {
                        add(&mut sums.margin[k], *m);
                    }
                }
                if protocol.coverage {
                    let mut nearest = f64::INFINITY;
                    for (k, &j) in train.iter().enumerate() {
                        if dataset.grids[j].place == truth.place {
                            nearest =
                                nearest.min(dataset.grids[j].position.distance(truth.position));
                        }
                        if nearest.is_finite() {
                            add(&mut sums.coverage[k], nearest);
                        }
                    }
                }
                let nearest = train
                    .iter()
                    .filter(|&&j| dataset.grids[j].place == truth.place)
                    .map(|&j| dataset.grids[j].position.distance(truth.position))
                    .min_by(f64::total_cmp);
                if let (Some(d), Some(last)) = (nearest, test_answers.answers.last()) {
                    let right = last.place == Some(truth.place);
                    accuracy_nearest[nearest_bin_of(d)].push(f64::from(u8::from(right)));
                }
                if let (Some(place), Some(last)) = (
                    accuracy_by_place.get_mut(truth.place),
                    test_answers.answers.last(),
                ) {
                    place.push(f64::from(u8::from(last.place == Some(truth.place))));
                }
            }
            let n_test = test.len() as f64;
            for (k, point) in points.iter_mut().enumerate() {
                let [
                    acc,
                    err,
                    err_right,
                    err_wrong,
                    err_true,
                    heading,
                    coverage,
                    margin,
                ] = &mut point.measures;
                acc.push(sums.correct[k] as f64 / n_test);
                push_mean(err, sums.error[k]);
                push_mean(err_right, sums.correct_error[k]);
                push_mean(err_wrong, sums.wrong_error[k]);
                push_mean(err_true, sums.true_place_error[k]);
                push_mean(heading, sums.heading_error[k]);
                push_mean(coverage, sums.coverage[k]);
                push_mean(margin, sums.margin[k]);
            }
            let total: usize = sums.correct.iter().sum();
            accuracy_area.push(total as f64 / (n_test * n_train as f64));
        }
    }
    Ok(LearningCurve {
        points,
        accuracy_area,
        accuracy_nearest,
        accuracy_by_place,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A registration of `score` at no shift.
    fn reg(score: f64) -> Registration {
        Registration {
            score,
            shift_rows: 0,
            shift_cols: 0,
            overlap_cells: 1,
        }
    }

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
    fn margins_follow_the_best_own_and_other_scores() {
        // Cases 0 and 2 are of the own place.
        let offers = [(1, reg(5.0)), (0, reg(3.0)), (3, reg(4.0)), (2, reg(9.0))];
        assert_eq!(
            margins_among(offers.iter().copied().map(Some), |c| c % 2 == 0),
            vec![None, Some(-2.0), Some(-2.0), Some(4.0)]
        );
        assert!(margins_among([], |_| true).is_empty());
    }

    #[test]
    fn a_cap_on_competing_cases_keeps_the_own_place_and_the_first_others() {
        // Even cases are of the own place; the later others score higher than the own place.
        let offers = [(1, reg(2.0)), (0, reg(3.0)), (3, reg(9.0)), (2, reg(4.0))];
        let own = |c: usize| c.is_multiple_of(2);
        let cases: Vec<usize> = offers.iter().map(|o| o.0).collect();
        let competing = |cap| -> Vec<Option<(usize, Registration)>> {
            competing_cases(&cases, own, cap)
                .into_iter()
                .zip(&offers)
                .map(|(c, &o)| c.map(|_| o))
                .collect()
        };
        let capped = competing(Some(1));
        assert_eq!(
            capped.iter().map(Option::is_some).collect::<Vec<_>>(),
            [true, true, false, true]
        );
        let winners: Vec<usize> = recognition_trace_among(capped.iter().copied())
            .iter()
            .map(|w| w.0)
            .collect();
        assert_eq!(winners, [1, 0, 0, 2]);
        assert_eq!(
            margins_among(capped.iter().copied(), own),
            vec![None, Some(1.0), Some(1.0), Some(2.0)]
        );
        // Uncapped, the third case wins, as in the plain trace.
        let all = competing(None);
        assert!(all.iter().all(Option::is_some));
        assert_eq!(
            recognition_trace_among(all.iter().copied()),
            recognition_trace(&offers)
        );
        assert_eq!(
            margins_among(all.iter().copied(), own),
            margins_among(offers.iter().copied().map(Some), own)
        );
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

    #[test]
    fn angle_differences_wrap_to_half_a_turn() {
        assert_eq!(angle_difference_deg(10.0, 4.0), 6.0);
        assert_eq!(angle_difference_deg(-3.0, 4.0), 7.0);
        assert_eq!(angle_difference_deg(179.0, -179.0), 2.0);
        assert_eq!(angle_difference_deg(90.0, -90.0), 180.0);
        // The true correction of a case built with error 2 against a test grid built with 7.
        assert_eq!(heading_error_deg(-5.0, 2.0, 7.0), 0.0);
        assert_eq!(heading_error_deg(0.0, 2.0, 7.0), 5.0);
    }
}
