//! Plotting a study CSV written by the harness (for the CLI's `plot` subcommand): learning
//! curves of one measure, one line per condition, read with [`StudyTable`].

use super::canvas::write_figure;
use super::curves::{CurvePlot, Line, measure_label};
use super::select::label;
use crate::error::Result;
use crate::protocol::measure::Measure;
use crate::protocol::rows::StudyTable;
use std::path::Path;

/// Reads a study CSV (header `study,<keys...>,n_train,measure,runs,mean,ci95,seed`) and draws
/// the curves of `measure` to `out_path` (PNG or SVG by extension), one line per condition,
/// with 95% confidence intervals as error bars.
pub fn plot_csv(csv_path: &Path, out_path: &Path, measure: Measure) -> Result<()> {
    let plot = curves_from_table(csv_path, &StudyTable::read(csv_path)?, measure);
    write_figure(&plot, out_path)
}

/// The learning-curve figure of a study table.
pub(crate) fn curves_from_table(path: &Path, table: &StudyTable, measure: Measure) -> CurvePlot {
    let lines = table
        .conditions
        .iter()
        .map(|c| {
            let identity: Vec<(String, String)> = table
                .keys
                .iter()
                .cloned()
                .zip(c.values.iter().cloned())
                .collect();
            Line::from_rows(label(&identity, None), &c.rows, measure)
        })
        .filter(|l| !l.points.is_empty())
        .collect();
    let name = if table.study.is_empty() {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    } else {
        table.study.clone()
    };
    CurvePlot {
        title: format!("{name}: {}", measure_label(measure).to_lowercase()),
        x_title: super::curves::TRAINING_CASES.into(),
        measure,
        lines,
        error_bars: true,
        scatter: false,
        log2_x: false,
    }
}
