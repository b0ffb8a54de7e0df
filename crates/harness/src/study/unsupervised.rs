//! A study of `kind = "unsupervised"`: inside each dataset, two independent tours; places are
//! learned without labels on the first (without and with expectations), then the stops of the
//! second are recognised. The rows of a dataset are the measures of
//! [`Measure::UNSUPERVISED`], each one value (`n = 1`) at `n_train` = the number of stops;
//! the existing machinery pools them over datasets.

use crate::error::Result;
use crate::protocol::measure::Measure;
use crate::protocol::partition_scores::{adjusted_rand_index, majority_places, purity};
use crate::protocol::rows::CurveRow;
use crate::settings::checked::{CheckedSettings, SimulationSettings};
use crate::settings::tour::UnsupervisedSettings;
use crate::simulate::tour::Tour;
use placelearn_grid::EvidenceGrid;
use placelearn_learner::{StopOutcome, UnsupervisedLearner, UnsupervisedParams};

/// The tour index of the tour places are learned on.
pub const LEARNING_TOUR: u64 = 0;
/// The tour index of the tour recognition is tested on.
pub const TEST_TOUR: u64 = 1;

/// A learner with the metric and window of `settings` and the unsupervised settings `u`.
pub fn unsupervised_learner(
    settings: &SimulationSettings,
    u: &UnsupervisedSettings,
) -> Result<UnsupervisedLearner> {
    Ok(UnsupervisedLearner::new(
        settings.metric(),
        UnsupervisedParams {
            threshold: u.threshold,
            window: settings.window(),
            expectation_half_cells: u.expectation_window_cells,
        },
    )?)
}

/// Learns places on `tour` (odometry under the condition's drift); returns the learner and
/// each stop's outcome.
pub fn learn_tour(
    settings: &CheckedSettings,
    tour: &Tour,
    expectations: bool,
) -> Result<(UnsupervisedLearner, Vec<StopOutcome>)> {
    let grids = tour.stops.iter().map(|s| &s.grid);
    let stops = grids.zip(tour.odometry(settings.tour()));
    learn_stops(settings, settings.unsupervised(), stops, expectations)
}

/// Learns places from `stops` in order, each a grid and the odometry that reached it (metres,
/// east and north, from the previous stop); returns the learner and each stop's outcome.
pub fn learn_stops<'a>(
    settings: &SimulationSettings,
    unsupervised: &UnsupervisedSettings,
    stops: impl IntoIterator<Item = (&'a EvidenceGrid, (f64, f64))>,
    expectations: bool,
) -> Result<(UnsupervisedLearner, Vec<StopOutcome>)> {
    let mut learner = unsupervised_learner(settings, unsupervised)?;
    let outcomes = stops
        .into_iter()
        .map(|(grid, odometry)| learner.observe(grid, odometry, expectations))
        .collect::<std::result::Result<Vec<_>, _>>()?;
    Ok((learner, outcomes))
}

/// The fraction of `test`'s stops recognised as their true place, each learned place read as
/// the true place most of its first-tour stops had.
pub fn second_tour_accuracy(
    learner: &UnsupervisedLearner,
    learned: &[usize],
    truth: &[usize],
    test: &Tour,
) -> Result<f64> {
    let majority = majority_places(learned, truth, learner.places());
    let mut correct = 0usize;
    for stop in &test.stops {
        let guess = learner
            .recognize(&stop.grid)?
            .and_then(|(p, _)| majority[p]);
        if guess == Some(stop.place) {
            correct += 1;
        }
    }
    Ok(correct as f64 / test.stops.len().max(1) as f64)
}

/// The rows of dataset `dataset`: learning on `learning`, recognition on `test`.
pub fn unsupervised_rows(
    settings: &CheckedSettings,
    learning: &Tour,
    test: &Tour,
    dataset: usize,
) -> Result<Vec<CurveRow>> {
    let truth = learning.true_places();
    let (learner, plain) = learn_tour(settings, learning, false)?;
    let (_, guided) = learn_tour(settings, learning, true)?;
    let labels = |o: &[StopOutcome]| o.iter().map(|s| s.place).collect::<Vec<_>>();
    let learned = labels(&plain);
    let stops = learning.stops.len() as f64;
    let per_stop = |o: &[StopOutcome], f: fn(&StopOutcome) -> usize| {
        o.iter().map(f).sum::<usize>() as f64 / stops
    };
    let mut true_places = truth.clone();
    true_places.sort_unstable();
    true_places.dedup();
    let values = [
        learner.places() as f64,
        true_places.len() as f64,
        purity(&learned, &truth),
        adjusted_rand_index(&learned, &truth),
        adjusted_rand_index(&labels(&guided), &truth),
        second_tour_accuracy(&learner, &learned, &truth, test)?,
        per_stop(&plain, |s| s.registrations),
        per_stop(&guided, |s| s.registrations),
        per_stop(&plain, |s| s.shifts),
        per_stop(&guided, |s| s.shifts),
    ];
    Ok(Measure::UNSUPERVISED
        .iter()
        .zip(values)
        .map(|(&measure, mean)| CurveRow {
            dataset: Some(dataset),
            n_train: learning.stops.len(),
            measure,
            n: 1,
            mean,
            ci95: 0.0,
        })
        .collect())
}
