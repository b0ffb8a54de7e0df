//! Plotting a study CSV written by the harness (for the CLI's `plot` subcommand): learning
//! curves of one measure, one line per combination of the condition columns.

use super::canvas::write_figure;
use super::curves::{CurvePlot, CurvePoint, Line, measure_label};
use crate::error::{HarnessError, Result};
use crate::experiment::Measure;
use std::path::Path;

/// One condition's curve, keyed by its condition-column values.
type Group = (Vec<String>, Vec<CurvePoint>);

/// Reads a study CSV (header `study,<keys...>,n_train,measure,runs,mean,ci95,seed`) and draws
/// the curves of `measure` to `out_path` (PNG or SVG by extension), grouped by the condition
/// columns, with 95% confidence intervals as error bars.
pub fn plot_csv(csv_path: &Path, out_path: &Path, measure: Measure) -> Result<()> {
    let text = std::fs::read_to_string(csv_path).map_err(|e| HarnessError::io(csv_path, e))?;
    let plot = curves_from_csv(csv_path, &text, measure)?;
    write_figure(&plot, out_path)
}

/// The learning-curve figure of a study CSV's text.
pub(crate) fn curves_from_csv(path: &Path, text: &str, measure: Measure) -> Result<CurvePlot> {
    let bad = |line: u64, message: String| HarnessError::Csv {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| bad(1, e.to_string()))?
        .iter()
        .map(String::from)
        .collect();
    let tail = ["n_train", "measure", "runs", "mean", "ci95", "seed"];
    if header.len() < 7 || header[0] != "study" || header[header.len() - 6..] != tail {
        return Err(bad(
            1,
            format!(
                "expected header study,<keys...>,{}; found {}",
                tail.join(","),
                header.join(",")
            ),
        ));
    }
    let keys = &header[1..header.len() - 6];
    let mut study = String::new();
    let mut groups: Vec<Group> = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let line = i as u64 + 2;
        let record = record.map_err(|e| bad(line, e.to_string()))?;
        if record.len() != header.len() {
            return Err(bad(
                line,
                format!("expected {} columns, found {}", header.len(), record.len()),
            ));
        }
        let field = |j: usize| record.get(j).unwrap_or("");
        if field(keys.len() + 2) != measure.name() {
            continue;
        }
        if study.is_empty() {
            study = field(0).to_string();
        }
        let number = |j: usize| -> Result<f64> {
            field(j)
                .parse::<f64>()
                .map_err(|e| bad(line, format!("{}: {e}", header[j])))
        };
        let point = CurvePoint {
            n: number(keys.len() + 1)?,
            mean: number(keys.len() + 4)?,
            ci: number(keys.len() + 5)?,
        };
        let values: Vec<String> = (1..=keys.len()).map(|j| field(j).to_string()).collect();
        match groups.iter_mut().find(|(v, _)| *v == values) {
            Some((_, pts)) => pts.push(point),
            None => groups.push((values, vec![point])),
        }
    }
    let lines = groups
        .into_iter()
        .map(|(values, mut points)| {
            points.sort_by(|a, b| a.n.total_cmp(&b.n));
            let label = (!keys.is_empty()).then(|| {
                keys.iter()
                    .zip(&values)
                    .map(|(k, v)| format!("{k} = {v}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            });
            Line {
                label,
                points,
                chance: None,
            }
        })
        .collect();
    let name = if study.is_empty() {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    } else {
        study
    };
    Ok(CurvePlot {
        title: format!("{name}: {}", measure_label(measure).to_lowercase()),
        measure,
        lines,
        error_bars: true,
    })
}
