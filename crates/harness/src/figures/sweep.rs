//! Figures against a sweep key or a distance rather than the number of training cases: a
//! measure after the last stored case against a swept setting (`kind = "sweep"`), and accuracy
//! against the distance to the nearest stored case of the test grid's place
//! (`kind = "by-distance"`), and a measure against the coverage density, training cases per
//! place per m² of place (`kind = "by-density"`). All are [`CurvePlot`]s with another x axis.

use super::curves::{CurvePlot, Line, PlotPoint};
use super::select::{chance, selected};
use crate::experiment::file::FigureSpec;
use crate::experiment::words::axis_title;
use crate::experiment::words::values_in_words;
use crate::protocol::coverage::{density, place_area_m2};
use crate::protocol::measure::{Measure, NEAREST_BINS, nearest_bin};
use crate::protocol::rows::CurveRow;
use crate::study::results::StudyResults;

/// The pooled row of `measure` after `n_train` cases, or, for a measure without a row there
/// (those of an unsupervised study, recorded once after the last stop), its pooled row of the
/// largest `n_train`.
fn pooled(rows: &[CurveRow], measure: Measure, n_train: usize) -> Option<&CurveRow> {
    let of_measure = || {
        rows.iter()
            .filter(move |r| r.dataset.is_none() && r.measure == measure)
    };
    of_measure()
        .find(|r| r.n_train == n_train)
        .or_else(|| of_measure().max_by_key(|r| r.n_train))
}

/// `spec.measure` after the last stored case against `spec.x`, one line per series.
pub(crate) fn sweep_plot(spec: &FigureSpec, results: &StudyResults) -> CurvePlot {
    let x_key = spec.x.clone().unwrap_or_default();
    let mut excluded: Vec<&str> = spec.filter.keys().map(String::as_str).collect();
    excluded.push(&x_key);
    let mut lines: Vec<(Vec<(String, String)>, Line)> = Vec::new();
    for (identity, c, rows) in selected(&results.conditions, &spec.filter, &excluded) {
        let n_train = c.settings.protocol().n_train;
        let x = c.value(&x_key).and_then(|v| v.parse::<f64>().ok());
        let x = x.map(|x| if spec.log2_x { x.log2() } else { x });
        let (Some(x), Some(row)) = (x, pooled(rows, spec.measure, n_train)) else {
            continue;
        };
        let point = PlotPoint {
            x,
            mean: row.mean,
            ci95: row.ci95,
        };
        match lines.iter_mut().find(|(id, _)| *id == identity) {
            Some((_, line)) => line.points.push(point),
            None => {
                let line = Line {
                    label: values_in_words(c, &identity),
                    points: vec![point],
                    chance: chance(c),
                };
                lines.push((identity, line));
            }
        }
    }
    let mut lines: Vec<Line> = lines.into_iter().map(|(_, l)| l).collect();
    for l in &mut lines {
        l.points.sort_by(|a, b| a.x.total_cmp(&b.x));
    }
    let scale = if spec.log2_x { " (log scale)" } else { "" };
    CurvePlot {
        title: spec.title.clone(),
        x_title: format!("{}{scale}", axis_title(&x_key)),
        measure: spec.measure,
        lines,
        error_bars: spec.error_bars,
        scatter: false,
        log2_x: spec.log2_x,
    }
}

/// One line per condition the figure's filter selects (series told apart by the sweep values
/// the filter leaves free), its points made by `points` from the condition and its rows.
fn line_per_condition(
    spec: &FigureSpec,
    results: &StudyResults,
    points: impl Fn(&crate::experiment::file::Condition, &[CurveRow]) -> Vec<PlotPoint>,
) -> Vec<Line> {
    let excluded: Vec<&str> = spec.filter.keys().map(String::as_str).collect();
    selected(&results.conditions, &spec.filter, &excluded)
        .into_iter()
        .map(|(identity, c, rows)| Line {
            label: values_in_words(c, &identity),
            points: points(c, rows),
            chance: chance(c),
        })
        .collect()
}

/// The middle of distance bin `b` (the open last bin is drawn half a bin past its edge).
fn bin_middle(b: usize) -> f64 {
    match nearest_bin(b) {
        (lo, Some(hi)) => (lo + hi) / 2.0,
        (lo, None) => lo + 0.25,
    }
}

/// Accuracy after the last stored case by distance to the nearest same-place stored case.
pub(crate) fn by_distance_plot(spec: &FigureSpec, results: &StudyResults) -> CurvePlot {
    let lines = line_per_condition(spec, results, |c, rows| {
        let n_train = c.settings.protocol().n_train;
        (0..NEAREST_BINS)
            .filter_map(|b| {
                let row = pooled(rows, Measure::AccuracyNearest(b as u8), n_train)?;
                Some(PlotPoint {
                    x: bin_middle(b),
                    mean: row.mean,
                    ci95: row.ci95,
                })
            })
            .collect()
    });
    CurvePlot {
        title: spec.title.clone(),
        x_title: "Distance to the nearest stored case of the same place (m; last bin ≥ 2 m)".into(),
        measure: Measure::Accuracy,
        lines,
        error_bars: spec.error_bars,
        scatter: false,
        log2_x: false,
    }
}

/// `spec.measure` after each number of stored cases against the coverage density it gives
/// ([`density`]), one line per series: whether accuracy follows the cases per unit area,
/// whatever the number of places.
pub(crate) fn by_density_plot(spec: &FigureSpec, results: &StudyResults) -> CurvePlot {
    let lines = line_per_condition(spec, results, |c, rows| {
        let k = c.settings.protocol().places_per_run();
        let area = place_area_m2(rows);
        rows.iter()
            .filter(|r| r.dataset.is_none() && r.measure == spec.measure)
            .filter_map(|r| {
                Some(PlotPoint {
                    x: density(r.n_train as f64, k, area?),
                    mean: r.mean,
                    ci95: r.ci95,
                })
            })
            .collect()
    });
    CurvePlot {
        title: spec.title.clone(),
        x_title: "Training cases per place per m² of place".into(),
        measure: spec.measure,
        lines,
        error_bars: spec.error_bars,
        scatter: false,
        log2_x: false,
    }
}

/// Each place's accuracy after the last stored case against its leave-one-out accuracy (how
/// distinct it is from its grids alone), one point per place and dataset, one series per
/// condition: whether the places the learner misses are the ones whose grids look alike.
pub(crate) fn by_distinctiveness_plot(spec: &FigureSpec, results: &StudyResults) -> CurvePlot {
    let lines = line_per_condition(spec, results, |_, rows| {
        let value = |d: Option<usize>, m: Measure| {
            rows.iter()
                .find(|r| r.dataset == d && r.measure == m)
                .map(|r| r.mean)
        };
        let mut points: Vec<PlotPoint> = rows
            .iter()
            .filter_map(|r| match r.measure {
                Measure::LooAccuracyPlace(p) => Some(PlotPoint {
                    x: r.mean,
                    mean: value(r.dataset, Measure::AccuracyPlace(p))?,
                    ci95: 0.0,
                }),
                _ => None,
            })
            .collect();
        points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.mean.total_cmp(&b.mean)));
        points
    });
    CurvePlot {
        title: spec.title.clone(),
        x_title:
            "Leave-one-out accuracy of the place's grids (how distinct it is, from its grids alone)"
                .into(),
        measure: Measure::Accuracy,
        lines,
        error_bars: false,
        scatter: true,
        log2_x: false,
    }
}
