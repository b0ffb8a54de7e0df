//! The figures a study's experiment file asks for (`[[figures]]`: learning curves, sweeps,
//! crossovers), the learned maps of unsupervised studies, and the office with example grids.

use super::canvas::write_figure;
use super::crossover::{CrossoverPlot, crossover_table};
use super::curves::{CurvePlot, Line};
use super::environment::draw_office;
use super::grids::draw_example_grids;
use super::learned_map::render_learned_map;
use super::select::{chance, selected};
use crate::error::Result;
use crate::experiment::file::{Experiment, FigureKind, FigureSpec};
use crate::experiment::words::values_in_words;
use crate::files::atomic::write_atomic;
use crate::progress::Silent;
use crate::study::results::{StudyOutcome, StudyResults};
use crate::study::runner::StudyRunner;
use std::path::Path;

/// The learning-curve figure `spec` asks for, from `results`: one line per selected condition
/// and per measure (`spec.measures`, or `spec.measure` alone).
fn learning_curve(spec: &FigureSpec, results: &StudyResults) -> CurvePlot {
    let excluded: Vec<&str> = spec.filter.keys().map(String::as_str).collect();
    let measures = if spec.measures.is_empty() {
        vec![spec.measure]
    } else {
        spec.measures.clone()
    };
    let several = measures.len() > 1;
    let measures = &measures;
    let lines = selected(&results.conditions, &spec.filter, &excluded)
        .into_iter()
        .flat_map(|(identity, c, rows)| {
            let condition = values_in_words(c, &identity);
            measures.iter().map(move |&m| {
                let label = match (&condition, several) {
                    (Some(c), true) => Some(format!("{c}, {}", m.words())),
                    (None, true) => Some(m.words()),
                    (c, false) => c.clone(),
                };
                Line {
                    chance: chance(c),
                    ..Line::from_rows(label, rows.iter(), m)
                }
            })
        })
        .collect();
    CurvePlot {
        title: spec.title.clone(),
        x_title: super::curves::TRAINING_CASES.into(),
        measure: measures[0],
        lines,
        error_bars: spec.error_bars,
        scatter: false,
        log2_x: false,
    }
}

/// Draws the figures an experiment file asks for into `out_dir`: `<file>.png` and `<file>.svg`
/// for each, and for crossover figures also `<file>.csv`.
pub fn draw_study_figures(exp: &Experiment, results: &StudyResults, out_dir: &Path) -> Result<()> {
    for spec in &exp.file.figures {
        let png = out_dir.join(format!("{}.png", spec.file));
        let svg = out_dir.join(format!("{}.svg", spec.file));
        match spec.kind {
            FigureKind::LearningCurve => {
                let plot = learning_curve(spec, results);
                write_figure(&plot, &png)?;
                write_figure(&plot, &svg)?;
            }
            FigureKind::Sweep
            | FigureKind::ByDistance
            | FigureKind::ByDensity
            | FigureKind::ByDistinctiveness => {
                let plot = match spec.kind {
                    FigureKind::Sweep => super::sweep::sweep_plot(spec, results),
                    FigureKind::ByDistance => super::sweep::by_distance_plot(spec, results),
                    FigureKind::ByDistinctiveness => {
                        super::sweep::by_distinctiveness_plot(spec, results)
                    }
                    _ => super::sweep::by_density_plot(spec, results),
                };
                write_figure(&plot, &png)?;
                write_figure(&plot, &svg)?;
            }
            FigureKind::Crossover => {
                let table = crossover_table(spec, results);
                let csv = out_dir.join(format!("{}.csv", spec.file));
                write_atomic(&csv, table.to_csv().as_bytes())?;
                let plot = CrossoverPlot {
                    title: spec.title.clone(),
                    table,
                };
                write_figure(&plot, &png)?;
                write_figure(&plot, &svg)?;
            }
            // Drawn by `draw_learned_maps` and `draw_confusions`: they need the study's tours or
            // score matrices, not only its rows.
            FigureKind::LearnedMap | FigureKind::Confusion => {}
        }
    }
    Ok(())
}

/// Draws the learned-map figures an unsupervised study's file asks for into `out_dir`
/// (`<file>.png` and `<file>.svg`): dataset 0's learning tour of the condition the figure's
/// filter picks, learned without expectations, over that dataset's floor plan.
pub fn draw_learned_maps(runner: &mut StudyRunner, exp: &Experiment, out_dir: &Path) -> Result<()> {
    for spec in exp
        .file
        .figures
        .iter()
        .filter(|f| f.kind == FigureKind::LearnedMap)
    {
        let Some(c) = exp.conditions.iter().find(|c| c.matches(&spec.filter)) else {
            continue;
        };
        let tours = runner.tours(exp, c, 0)?;
        let env = runner.condition_environment(exp, c, 0)?;
        let (learner, outcomes) =
            crate::study::unsupervised::learn_tour(&c.settings, &tours.0, false)?;
        let stops: Vec<_> = outcomes
            .iter()
            .zip(&tours.0.stops)
            .map(|(o, s)| (o.place, s.position()))
            .collect();
        let layout = crate::figures::map_layout::map_layout(learner.map(), &stops);
        for ext in ["png", "svg"] {
            let path = out_dir.join(format!("{}.{ext}", spec.file));
            render_learned_map(&env, &layout, &spec.title, &path)?;
        }
    }
    Ok(())
}

/// Draws the confusion figures a study's file asks for into `out_dir`: for the condition the
/// figure's filter picks, every grid of every dataset (or of the figure's one `dataset`)
/// recognised by leave-one-out against the others of its dataset, pooled by place name: `<file>.png`, `<file>.svg` and `<file>.csv`
/// (the counts and each place's leave-one-out accuracy and separation).
pub fn draw_confusions(runner: &mut StudyRunner, exp: &Experiment, out_dir: &Path) -> Result<()> {
    for spec in exp
        .file
        .figures
        .iter()
        .filter(|f| f.kind == FigureKind::Confusion)
    {
        let Some(c) = exp.conditions.iter().find(|c| c.matches(&spec.filter)) else {
            continue;
        };
        let mut confusion = crate::protocol::Confusion::default();
        let datasets = match spec.dataset {
            Some(d) => d..d + 1,
            None => 0..c.settings.protocol().datasets,
        };
        for d in datasets {
            let (dataset, matrix) = runner.matrix(exp, c, d, &Silent)?;
            confusion.add_dataset(&dataset, &matrix);
        }
        let csv = out_dir.join(format!("{}.csv", spec.file));
        write_atomic(&csv, confusion.to_csv().as_bytes())?;
        for ext in ["png", "svg"] {
            let path = out_dir.join(format!("{}.{ext}", spec.file));
            super::confusion::render_confusion(&confusion, &spec.title, &path)?;
        }
    }
    Ok(())
}

/// Draws Figure 1 (the office of the first study's environment) and Figure 2 (example grids
/// from the `fig3` study's dataset, or the first study's) into `out_dir`. Does nothing when
/// there are no outcomes.
pub fn draw_office_and_grids(
    runner: &mut StudyRunner,
    outcomes: &[(Experiment, StudyOutcome)],
    out_dir: &Path,
) -> Result<()> {
    let Some((first, _)) = outcomes.first() else {
        return Ok(());
    };
    let env = runner.environment(first, 0)?;
    let mut studied: Vec<String> = Vec::new();
    for c in outcomes.iter().flat_map(|(e, _)| &e.conditions) {
        for p in &c.settings.protocol().places {
            if !studied.contains(p) {
                studied.push(p.clone());
            }
        }
    }
    draw_office(&env, &studied, out_dir)?;
    let (exp, _) = outcomes
        .iter()
        .find(|(e, _)| e.name() == "fig3")
        .unwrap_or(&outcomes[0]);
    let Some(condition) = exp.conditions.first() else {
        return Ok(());
    };
    let (_, dataset) = runner.dataset(exp, condition, 0, &Silent)?;
    draw_example_grids(&dataset, out_dir)
}
