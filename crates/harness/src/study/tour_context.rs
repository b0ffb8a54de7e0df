//! A study of `kind = "tour-context"` (docs/DECISIONS.md §15): inside each dataset, two tours
//! of the same places; every stop of the first is stored as a labelled case (the places
//! numbered in the order first stored), then the stops of the second are recognised in order,
//! without context by [`NearestCase`] over every case (the paper's rule), or with the recent
//! places as context by a [`PlaceFilter`] whose moves are counted on the first tour and whose
//! likelihood's temperature is fitted by leave-one-out on the first tour's stops. The rows of a
//! dataset are [`Measure::TOUR_CONTEXT`] (the fits only with context), each one value
//! (`n` = the second tour's stops) at `n_train` = the first tour's stops.

use crate::error::Result;
use crate::protocol::measure::Measure;
use crate::protocol::rows::CurveRow;
use crate::settings::checked::SimulationSettings;
use crate::simulate::tour::Tour;
use placelearn_learner::{
    LooExample, NearestCase, PlaceBest, PlaceFilter, PlaceTransitions, PreparedGrid,
    RecognitionContext, Registration, ScoreLikelihood,
};
use rayon::prelude::*;

/// `scores[i][s]`: the registration of grid `i` of `short` against case `s` of `stored`
/// (`None` where `skip(i, s)`), in index order whatever the thread count.
fn scores(
    settings: &SimulationSettings,
    short: &[PreparedGrid],
    stored: &[PreparedGrid],
    skip: impl Fn(usize, usize) -> bool + Sync,
) -> Result<Vec<Vec<Option<Registration>>>> {
    let (metric, window) = (settings.metric(), settings.window());
    short
        .par_iter()
        .enumerate()
        .map(|(i, grid)| {
            stored
                .iter()
                .enumerate()
                .map(|(s, case)| {
                    if skip(i, s) {
                        return Ok(None);
                    }
                    Ok(Some(metric.register(grid, case, window)?))
                })
                .collect::<Result<Vec<_>>>()
        })
        .collect()
}

/// Per place, its nearest case among `row`'s scores (cases in storage order, `case_places[s]`
/// the place of case `s`): the one recognition rule within each place.
fn place_bests(
    row: &[Option<Registration>],
    case_places: &[usize],
    places: usize,
) -> Vec<Option<PlaceBest>> {
    let mut nearest = vec![NearestCase::default(); places];
    for (s, score) in row.iter().enumerate() {
        if let Some(r) = score {
            nearest[case_places[s]].offer(s, *r);
        }
    }
    nearest
        .iter()
        .map(|n| {
            n.best().map(|(case, r)| PlaceBest {
                case,
                score: r.score,
            })
        })
        .collect()
}

/// The place recognised for each row of `scores` without context: the place of the nearest
/// case over every case.
fn nearest_case_places(
    scores: &[Vec<Option<Registration>>],
    case_places: &[usize],
) -> Vec<Option<usize>> {
    scores
        .iter()
        .map(|row| {
            let mut nearest = NearestCase::default();
            for (s, score) in row.iter().enumerate() {
                if let Some(r) = score {
                    nearest.offer(s, *r);
                }
            }
            nearest.best().map(|(s, _)| case_places[s])
        })
        .collect()
}

/// The context of a tour learned from its first tour: the moves between its places and the
/// likelihood's temperature, both fitted on the first tour only.
pub fn fitted_filter(
    learning_scores: &[Vec<Option<Registration>>],
    case_places: &[usize],
    places: usize,
) -> Result<PlaceFilter> {
    let moves = PlaceTransitions::fitted(case_places, places)?;
    let examples: Vec<LooExample> = learning_scores
        .iter()
        .zip(case_places)
        .map(|(row, &place)| LooExample {
            best_scores: place_bests(row, case_places, places)
                .iter()
                .map(|b| b.map(|b| b.score))
                .collect(),
            place,
        })
        .collect();
    Ok(PlaceFilter::new(moves, ScoreLikelihood::fitted(&examples)))
}

/// The place recognised at each stop of the second tour (rows of `test_scores`, in order) by
/// `filter`.
pub fn filtered_places(
    filter: &mut PlaceFilter,
    test_scores: &[Vec<Option<Registration>>],
    case_places: &[usize],
) -> Result<Vec<Option<usize>>> {
    let places = filter.places();
    test_scores
        .iter()
        .map(|row| Ok(filter.observe(&place_bests(row, case_places, places))?))
        .collect()
}

/// The fraction of `test`'s moves between consecutive stops (true places) that `learning` made
/// too (1 for a tour without moves).
pub fn moves_seen(learning: &Tour, test: &Tour) -> f64 {
    let moves = |t: &Tour| -> Vec<(usize, usize)> {
        t.stops
            .windows(2)
            .map(|w| (w[0].place, w[1].place))
            .collect()
    };
    let (seen, asked) = (moves(learning), moves(test));
    if asked.is_empty() {
        return 1.0;
    }
    asked.iter().filter(|m| seen.contains(m)).count() as f64 / asked.len() as f64
}

/// The rows of dataset `dataset`: cases from `learning`, recognition of `test`'s stops under
/// `settings.learner().context`.
pub fn tour_context_rows(
    settings: &SimulationSettings,
    learning: &Tour,
    test: &Tour,
    dataset: usize,
) -> Result<Vec<CurveRow>> {
    let metric = settings.metric();
    let prepare = |t: &Tour| -> Vec<PreparedGrid> {
        t.stops
            .par_iter()
            .map(|s| metric.prepare(&s.grid))
            .collect()
    };
    let (cases, tests) = (prepare(learning), prepare(test));
    // Places numbered in the order first stored.
    let mut order: Vec<usize> = Vec::new();
    for s in &learning.stops {
        if !order.contains(&s.place) {
            order.push(s.place);
        }
    }
    let number = |place: usize| order.iter().position(|&p| p == place);
    let case_places: Vec<usize> = learning
        .stops
        .iter()
        .map(|s| number(s.place).expect("every stored place is numbered"))
        .collect();
    let test_scores = scores(settings, &tests, &cases, |_, _| false)?;
    let mut rows = Vec::new();
    let answers = match settings.learner().context {
        RecognitionContext::None => nearest_case_places(&test_scores, &case_places),
        RecognitionContext::RecentPlaces => {
            let learning_scores = scores(settings, &cases, &cases, |i, s| i == s)?;
            let mut filter = fitted_filter(&learning_scores, &case_places, order.len())?;
            rows.push((
                Measure::ContextPseudoCount,
                filter.transitions().pseudo_count(),
            ));
            rows.push((
                Measure::ContextTemperature,
                filter.likelihood().temperature(),
            ));
            rows.push((Measure::ContextMovesSeen, moves_seen(learning, test)));
            filtered_places(&mut filter, &test_scores, &case_places)?
        }
    };
    let correct = test
        .stops
        .iter()
        .zip(&answers)
        .filter(|(stop, answer)| answer.is_some() && **answer == number(stop.place))
        .count();
    let accuracy = correct as f64 / test.stops.len().max(1) as f64;
    rows.insert(0, (Measure::Accuracy, accuracy));
    Ok(rows
        .into_iter()
        .map(|(measure, mean)| CurveRow {
            dataset: Some(dataset),
            n_train: learning.stops.len(),
            measure,
            n: if measure == Measure::Accuracy {
                test.stops.len() as u64
            } else {
                1
            },
            mean,
            ci95: 0.0,
        })
        .collect())
}
