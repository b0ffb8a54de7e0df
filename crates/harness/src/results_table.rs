//! Tidy results: one row per condition × training count × measure, to and from CSV.

use crate::error::{HarnessError, Result};
use crate::experiment::Measure;
use crate::protocol::LearningCurve;
use std::path::Path;

/// One row of a study's CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveRow {
    /// Number of stored training cases.
    pub n_train: usize,
    /// What was measured.
    pub measure: Measure,
    /// Number of runs averaged.
    pub runs: u64,
    /// Mean over runs.
    pub mean: f64,
    /// Half-width of the 95% confidence interval of the mean.
    pub ci95: f64,
}

/// The rows of one condition, in CSV order (training count, then measure).
pub fn curve_rows(curve: &LearningCurve) -> Vec<CurveRow> {
    let mut rows = Vec::with_capacity(curve.points.len() * 2);
    for (k, p) in curve.points.iter().enumerate() {
        for (measure, s) in [
            (Measure::Accuracy, &p.accuracy),
            (Measure::PositionErrorM, &p.position_error_m),
        ] {
            rows.push(CurveRow {
                n_train: k + 1,
                measure,
                runs: s.count(),
                mean: s.mean(),
                ci95: s.ci95(),
            });
        }
    }
    rows.push(CurveRow {
        n_train: curve.points.len(),
        measure: Measure::AccuracyArea,
        runs: curve.accuracy_area.count(),
        mean: curve.accuracy_area.mean(),
        ci95: curve.accuracy_area.ci95(),
    });
    rows
}

/// The CSV header for a study with sweep `keys`.
pub fn header(keys: &[String]) -> String {
    let mut cols = vec!["study".to_string()];
    cols.extend(keys.iter().map(|k| csv_field(k)));
    cols.extend(["n_train", "measure", "runs", "mean", "ci95", "seed"].map(String::from));
    cols.join(",")
}

/// CSV lines (without header) of one condition. Floats are written in Rust's shortest exact
/// form, so they read back bit for bit.
pub fn condition_lines(
    study: &str,
    values: &[(String, String)],
    seed: u64,
    rows: &[CurveRow],
) -> String {
    let mut out = String::new();
    for r in rows {
        let mut cols = vec![study.to_string()];
        cols.extend(values.iter().map(|(_, v)| csv_field(v)));
        cols.push(r.n_train.to_string());
        cols.push(r.measure.name().to_string());
        cols.push(r.runs.to_string());
        cols.push(format!("{}", r.mean));
        cols.push(format!("{}", r.ci95));
        cols.push(seed.to_string());
        out.push_str(&cols.join(","));
        out.push('\n');
    }
    out
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
pub fn csv_field(v: &str) -> String {
    if v.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", v.replace('"', "\"\""))
    } else {
        v.to_string()
    }
}

/// Reads back the rows of a CSV written by [`condition_lines`] (with its header), checking that
/// every line has the expected shape.
pub fn parse_rows(path: &Path, text: &str, keys: usize) -> Result<Vec<CurveRow>> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    let mut rows = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let line = i as u64 + 2;
        let bad = |m: String| HarnessError::Csv {
            path: path.to_path_buf(),
            line,
            message: m,
        };
        let record = record.map_err(|e| bad(e.to_string()))?;
        if record.len() != keys + 7 {
            return Err(bad(format!(
                "expected {} columns, found {}",
                keys + 7,
                record.len()
            )));
        }
        let field = |j: usize| record.get(1 + keys + j).unwrap_or("");
        let measure = match field(1) {
            "accuracy" => Measure::Accuracy,
            "position_error_m" => Measure::PositionErrorM,
            "accuracy_area" => Measure::AccuracyArea,
            other => return Err(bad(format!("unknown measure {other:?}"))),
        };
        rows.push(CurveRow {
            n_train: field(0).parse().map_err(|e| bad(format!("n_train: {e}")))?,
            measure,
            runs: field(2).parse().map_err(|e| bad(format!("runs: {e}")))?,
            mean: field(3).parse().map_err(|e| bad(format!("mean: {e}")))?,
            ci95: field(4).parse().map_err(|e| bad(format!("ci95: {e}")))?,
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_round_trip_even_with_commas_in_labels() {
        let values = vec![("protocol.places".to_string(), "a,b \"c\"".to_string())];
        let rows = vec![CurveRow {
            n_train: 3,
            measure: Measure::PositionErrorM,
            runs: 40,
            mean: 0.1 + 0.2,
            ci95: 1e-17,
        }];
        let text = format!(
            "{}\n{}",
            header(&["protocol.places".into()]),
            condition_lines("s", &values, 9, &rows)
        );
        assert!(text.contains("\"a,b \"\"c\"\"\""), "{text}");
        assert_eq!(parse_rows(Path::new("x.csv"), &text, 1).unwrap(), rows);
    }
}
