//! Taking each claim's evidence from a study's results: conditions are found by their checked
//! settings (strategy positions, sonar error, number of places, metric, clamp), per-dataset
//! values by dataset index, so nothing depends on file names or on the order of values in a
//! file.

use crate::claims::{Claim, Judgement, rules};
use crate::experiment::file::Condition;
use crate::protocol::measure::Measure;
use crate::protocol::rows::{CurveRow, cases_to, curve, dataset_values};
use crate::protocol::statistics::Estimate;
use crate::settings::checked::CheckedSettings;
use crate::study::results::StudyResults;
use placelearn_grid::DEFAULT_CLAMP_LOG_ODDS;
use placelearn_learner::MetricKind;

/// A condition with its rows.
type Entry<'a> = (&'a Condition, &'a [CurveRow]);

/// A strategy's per-dataset values at each noise level.
type OwnedNoiseSeries = (usize, Vec<(f64, Vec<f64>)>);

/// A strategy's per-dataset values for each number of places.
type OwnedSeries = (usize, Vec<(usize, Vec<f64>)>);

fn entries(results: &StudyResults) -> Vec<Entry<'_>> {
    results
        .conditions
        .iter()
        .map(|(c, rows)| (c, rows.as_slice()))
        .collect()
}

/// The training count of a condition's last point.
fn last_count(settings: &CheckedSettings) -> usize {
    settings.protocol().n_train
}

/// Per-dataset values of `measure` after `n_train` cases.
fn values(rows: &[CurveRow], measure: Measure, n_train: usize) -> Vec<f64> {
    dataset_values(rows, measure, n_train)
        .into_iter()
        .map(|(_, v)| v)
        .collect()
}

/// Per-dataset mean accuracy over the curve.
fn area(entry: &Entry) -> Vec<f64> {
    values(
        entry.1,
        Measure::AccuracyArea,
        last_count(&entry.0.settings),
    )
}

/// Per-dataset accuracy after the last stored case.
fn final_accuracy(entry: &Entry) -> Vec<f64> {
    values(entry.1, Measure::Accuracy, last_count(&entry.0.settings))
}

/// The first entry whose settings pass `select`.
fn find<'a>(entries: &[Entry<'a>], select: impl Fn(&CheckedSettings) -> bool) -> Option<Entry<'a>> {
    entries.iter().copied().find(|(c, _)| select(&c.settings))
}

/// Distinct values of `key` over the conditions, sorted.
fn distinct<T: PartialOrd + Copy>(
    entries: &[Entry],
    key: impl Fn(&CheckedSettings) -> T,
) -> Vec<T> {
    let mut v: Vec<T> = Vec::new();
    for (c, _) in entries {
        let x = key(&c.settings);
        if !v.contains(&x) {
            v.push(x);
        }
    }
    v.sort_by(|a, b| a.partial_cmp(b).expect("comparable values"));
    v
}

fn positions(s: &CheckedSettings) -> usize {
    s.strategy().positions
}

fn error(s: &CheckedSettings) -> f64 {
    s.sonar().error
}

/// The judgement of `claim` on `results`. `supporting` are the results of the studies that
/// explain the claim: claim 6 adds their settings of the clamp and the log base to its test.
pub fn judge(claim: Claim, results: &StudyResults, supporting: &[&StudyResults]) -> Judgement {
    if let Some(why) = claim.untestable() {
        return untestable(why);
    }
    let entries = entries(results);
    match claim {
        Claim::AccuracyRises | Claim::ErrorsRemain | Claim::PositionErrorFalls => {
            learning_curve(claim, &entries)
        }
        Claim::TwoPositionFaster | Claim::NoiseSlowsLearning | Claim::NoiseLowersAsymptote => {
            noise_and_strategy(claim, &entries)
        }
        Claim::MorePlacesSlower | Claim::CrossoverLinear => places(claim, &entries),
        Claim::CasesPerPlaceConstant => scaling(&entries),
        Claim::TernaryBeatsMoravecBlackwell => {
            let others: Vec<Vec<Entry>> = supporting.iter().map(|r| self::entries(r)).collect();
            metric(&entries, &others)
        }
        Claim::PhysicalRobotCurves | Claim::SimulatorLearnsFaster => {
            unreachable!("claims without a simulator test return above")
        }
    }
}

/// The judgement of a claim no study here can test: the project has no physical robot.
pub fn untestable(what_would: &str) -> Judgement {
    Judgement::untestable(format!(
        "The paper's physical Nomad 200 and its Stanford office are not available, and the simulator cannot stand in for the robot it is compared with; {what_would}."
    ))
}

/// Claims 1–3, on the study's one condition.
fn learning_curve(claim: Claim, entries: &[Entry]) -> Judgement {
    let [entry] = entries else {
        return Judgement::not_run(format!(
            "claims 1–3 are judged on a study with one condition; this one has {}",
            entries.len()
        ));
    };
    let (c, rows) = entry;
    let n = last_count(&c.settings);
    match claim {
        Claim::AccuracyRises => rules::accuracy_rises(
            &values(rows, Measure::Accuracy, 1),
            &values(rows, Measure::Accuracy, n),
            &curve(*rows, Measure::Accuracy),
            c.settings.protocol().places_per_run(),
        ),
        Claim::ErrorsRemain => rules::errors_remain(&values(rows, Measure::Accuracy, n), n),
        _ => {
            let split: Vec<(&str, Estimate)> = [
                (Measure::PositionErrorCorrectM, "correctly recognised"),
                (Measure::PositionErrorWrongM, "wrongly recognised"),
                (
                    Measure::PositionErrorTruePlaceM,
                    "registered against the true place only",
                ),
            ]
            .into_iter()
            .map(|(m, what)| (what, Estimate::of(&values(rows, m, n))))
            .filter(|(_, e)| e.n > 0)
            .collect();
            rules::position_error_falls(
                &values(rows, Measure::PositionErrorM, 1),
                &values(rows, Measure::PositionErrorM, n),
                n,
                &split,
            )
        }
    }
}

/// Claims 4a–4c: conditions by strategy positions (1 and 2) and sonar error.
fn noise_and_strategy(claim: Claim, entries: &[Entry]) -> Judgement {
    let errors = distinct(entries, error);
    let at = |p: usize, e: f64| find(entries, |s| positions(s) == p && error(s) == e);
    match claim {
        Claim::TwoPositionFaster => {
            let per_level: Vec<(f64, Vec<f64>, Vec<f64>)> = errors
                .iter()
                .filter_map(|&e| Some((e, area(&at(1, e)?), area(&at(2, e)?))))
                .collect();
            let levels: Vec<rules::NoiseLevel> = per_level
                .iter()
                .map(|(e, one, two)| (*e, &one[..], &two[..]))
                .collect();
            rules::two_position_faster(&levels)
        }
        Claim::NoiseSlowsLearning => {
            let owned: Vec<OwnedNoiseSeries> = distinct(entries, positions)
                .into_iter()
                .map(|p| {
                    let levels = errors
                        .iter()
                        .filter_map(|&e| Some((e, area(&at(p, e)?))))
                        .collect();
                    (p, levels)
                })
                .collect();
            let series: Vec<rules::NoiseSeries> = owned
                .iter()
                .map(|(p, levels)| (*p, levels.iter().map(|(e, v)| (*e, &v[..])).collect()))
                .collect();
            rules::noise_slows_learning(&series)
        }
        _ => {
            let (Some(&lo), Some(&hi)) = (errors.first(), errors.last()) else {
                return Judgement::not_run("no noise levels");
            };
            if lo == hi {
                return Judgement::not_run("one noise level only");
            }
            let (Some(at_lo), Some(at_hi)) = (at(1, lo), at(1, hi)) else {
                return Judgement::not_run("no one-position conditions");
            };
            let (a, b) = (final_accuracy(&at_lo), final_accuracy(&at_hi));
            rules::noise_lowers_asymptote(
                &(1, lo, hi, &a, &b),
                (
                    &curve(at_lo.1, Measure::Accuracy),
                    &curve(at_hi.1, Measure::Accuracy),
                ),
                last_count(&at_lo.0.settings),
            )
        }
    }
}

/// Claims 5a–5b: conditions by strategy positions and number of places per run.
fn places(claim: Claim, entries: &[Entry]) -> Judgement {
    let ks = distinct(entries, |s| s.protocol().places_per_run());
    let strategies = distinct(entries, positions);
    match claim {
        Claim::MorePlacesSlower => {
            let per: Vec<OwnedSeries> = strategies
                .iter()
                .map(|&p| {
                    let series = ks
                        .iter()
                        .filter_map(|&k| {
                            let e = find(entries, |s| {
                                positions(s) == p && s.protocol().places_per_run() == k
                            })?;
                            Some((k, area(&e)))
                        })
                        .collect();
                    (p, series)
                })
                .collect();
            let series: Vec<rules::PlacesSeries> = per
                .iter()
                .map(|(p, s)| (*p, s.iter().map(|(k, v)| (*k, &v[..])).collect()))
                .collect();
            rules::more_places_slower(&series)
        }
        _ => {
            let crossovers: Vec<rules::Crossovers> = strategies
                .iter()
                .map(|&p| {
                    let cross = ks
                        .iter()
                        .filter_map(|&k| {
                            let (_, rows) = find(entries, |s| {
                                positions(s) == p && s.protocol().places_per_run() == k
                            })?;
                            Some((k, cases_to(&curve(rows, Measure::Accuracy), 0.9)))
                        })
                        .collect();
                    (p, cross)
                })
                .collect();
            rules::crossovers_linear(&crossovers)
        }
    }
}

/// The cases to `level` on each dataset's own accuracy curve, in dataset order.
fn dataset_crossovers(rows: &[CurveRow], n_train: usize, level: f64) -> Vec<Option<f64>> {
    let per_count: Vec<Vec<(usize, f64)>> = (1..=n_train)
        .map(|n| dataset_values(rows, Measure::Accuracy, n))
        .collect();
    let datasets = per_count.first().map_or(0, Vec::len);
    (0..datasets)
        .map(|d| {
            let curve: Vec<(f64, f64)> = per_count
                .iter()
                .enumerate()
                .filter_map(|(i, v)| v.get(d).map(|&(_, a)| ((i + 1) as f64, a)))
                .collect();
            crate::protocol::statistics::crossover(&curve, level)
        })
        .collect()
}

/// Claim 5c's rule on any study that sweeps the number of places (places of fixed extent, say):
/// the judgement [`rules::cases_per_place_constant`] gives its results.
pub(crate) fn cases_per_place_judgement(results: &StudyResults) -> Judgement {
    scaling(&entries(results))
}

/// Claim 5c: conditions by strategy positions and number of places per run; crossovers at 90%
/// on each dataset's curve.
fn scaling(entries: &[Entry]) -> Judgement {
    let ks = distinct(entries, |s| s.protocol().places_per_run());
    let series: Vec<rules::ScalingSeries> = distinct(entries, positions)
        .into_iter()
        .map(|p| {
            let per_k = ks
                .iter()
                .filter_map(|&k| {
                    let (c, rows) = find(entries, |s| {
                        positions(s) == p && s.protocol().places_per_run() == k
                    })?;
                    Some((k, dataset_crossovers(rows, last_count(&c.settings), 0.9)))
                })
                .collect();
            (p, per_k)
        })
        .collect();
    let mut judgement = rules::cases_per_place_constant(&series, 0.9);
    // What the crossovers cannot show when the level is not reached: accuracy after the most
    // training cases per place, by k (the same cases per place at every k).
    let finals: Vec<String> = distinct(entries, positions)
        .into_iter()
        .map(|p| {
            let by_k: Vec<String> = ks
                .iter()
                .filter_map(|&k| {
                    let e = find(entries, |s| {
                        positions(s) == p && s.protocol().places_per_run() == k
                    })?;
                    let a = crate::protocol::statistics::Estimate::of(&final_accuracy(&e));
                    Some(format!("k={k}: {}", rules::pct_ci(&a)))
                })
                .collect();
            format!("{p}-position {}", by_k.join(", "))
        })
        .collect();
    if !finals.is_empty() {
        judgement.evidence.push_str(&format!(
            " Accuracy after the last training case (the same number of cases per place at every k): {}.",
            finals.join("; ")
        ));
    }
    judgement
}

/// Claim 6's setting of a condition in words: the clamp and, for Moravec/Blackwell, the log
/// base (`clamp ±4, log base 2`).
fn metric_setting(s: &CheckedSettings) -> String {
    format!(
        "clamp ±{}, log base {}",
        s.clamp_log_odds(),
        s.learner().mb_log_base.label()
    )
}

/// Every (clamp, log base) of `entries` with both an F and an M/B condition: the setting in
/// words and the two conditions. F does not depend on the base, so F is taken at the clamp.
fn metric_cells<'a>(entries: &[Entry<'a>]) -> Vec<(String, Entry<'a>, Entry<'a>)> {
    entries
        .iter()
        .filter(|(c, _)| c.settings.learner().metric == MetricKind::MoravecBlackwell)
        .filter_map(|mb| {
            let clamp = mb.0.settings.clamp_log_odds();
            let f = find(entries, |s| {
                s.learner().metric == MetricKind::Ternary && s.clamp_log_odds() == clamp
            })?;
            Some((metric_setting(&mb.0.settings), f, *mb))
        })
        .collect()
}

/// Claim 6: F against Moravec/Blackwell at the default clamp and log base 2 of the judged
/// study, and at every other clamp and log base of it and of the supporting studies (each
/// setting once, where first found).
fn metric(entries: &[Entry], supporting: &[Vec<Entry>]) -> Judgement {
    let cells = metric_cells(entries);
    let main_setting = format!("clamp ±{DEFAULT_CLAMP_LOG_ODDS}, log base 2");
    let Some((_, f, mb)) = cells.iter().find(|(s, _, _)| *s == main_setting) else {
        return Judgement::not_run(format!(
            "the study has no F and M/B conditions at the default {main_setting}"
        ));
    };
    let mut seen = vec![main_setting.clone()];
    let mut others = Vec::new();
    for (setting, f, mb) in cells.iter().chain(
        supporting
            .iter()
            .flat_map(|e| metric_cells(e))
            .collect::<Vec<_>>()
            .iter(),
    ) {
        if !seen.contains(setting) {
            seen.push(setting.clone());
            others.push((setting.clone(), area(f), area(mb)));
        }
    }
    let other_cells: Vec<rules::MetricCell> = others
        .iter()
        .map(|(s, f, mb)| (s.clone(), &f[..], &mb[..]))
        .collect();
    let (f_area, mb_area) = (area(f), area(mb));
    rules::ternary_beats_mb(
        &(main_setting, &f_area, &mb_area),
        (&final_accuracy(f), &final_accuracy(mb)),
        &other_cells,
        last_count(&f.0.settings),
    )
}
