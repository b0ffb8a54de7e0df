//! Study results as tidy CSV, written and read in one place (with the `csv` crate): one row per
//! condition × training count × measure, with the header
//! `study,<sweep keys...>,n_train,measure,runs,mean,ci95,seed`.
//!
//! The resumable study runner writes and rereads partial results with it, and `placelearn plot`
//! reads any study CSV with it. Floats are written in Rust's shortest exact form, so they read
//! back bit for bit.

use crate::error::{HarnessError, Result};
use crate::experiment::Measure;
use crate::protocol::LearningCurve;
use std::path::Path;

/// The columns after the sweep keys.
const TAIL: [&str; 6] = ["n_train", "measure", "runs", "mean", "ci95", "seed"];

/// One measured value of one condition.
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

/// One point of a learning curve: the mean and its 95% CI after `n_train` stored cases. The one
/// point type of figures and report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// Number of stored training cases.
    pub n_train: usize,
    /// Mean.
    pub mean: f64,
    /// Half-width of the 95% confidence interval.
    pub ci95: f64,
}

/// The points of `rows` that measure `measure`, in increasing training count.
pub fn curve<'a>(
    rows: impl IntoIterator<Item = &'a CurveRow>,
    measure: Measure,
) -> Vec<CurvePoint> {
    let mut points: Vec<CurvePoint> = rows
        .into_iter()
        .filter(|r| r.measure == measure)
        .map(|r| CurvePoint {
            n_train: r.n_train,
            mean: r.mean,
            ci95: r.ci95,
        })
        .collect();
    points.sort_by_key(|p| p.n_train);
    points
}

/// The rows of one condition, in CSV order (training count, then measure; the curve's
/// `accuracy_area` last).
pub fn curve_rows(curve: &LearningCurve) -> Vec<CurveRow> {
    let mut rows = Vec::with_capacity(curve.points.len() * 2 + 1);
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

/// The rows of one condition with its sweep values, as the CSV holds them.
#[derive(Debug, Clone, PartialEq)]
pub struct ConditionRows {
    /// The value of each sweep key, in key order.
    pub values: Vec<String>,
    /// Its rows, in file order.
    pub rows: Vec<CurveRow>,
}

/// A study's CSV: its name, sweep keys, seed and conditions.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyTable {
    /// The study's name (the `study` column).
    pub study: String,
    /// The sweep keys (the condition columns).
    pub keys: Vec<String>,
    /// The seed column (of the first row; 0 for a file without rows).
    pub seed: u64,
    /// Conditions in order of first appearance.
    pub conditions: Vec<ConditionRows>,
}

impl StudyTable {
    /// The CSV text: header, then every row of every condition.
    pub fn to_csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        let header = std::iter::once("study")
            .chain(self.keys.iter().map(String::as_str))
            .chain(TAIL);
        w.write_record(header).expect("writing to memory");
        for c in &self.conditions {
            for r in &c.rows {
                let tail = [
                    r.n_train.to_string(),
                    r.measure.name().to_string(),
                    r.runs.to_string(),
                    format!("{}", r.mean),
                    format!("{}", r.ci95),
                    self.seed.to_string(),
                ];
                let record = std::iter::once(self.study.as_str())
                    .chain(c.values.iter().map(String::as_str))
                    .chain(tail.iter().map(String::as_str));
                w.write_record(record).expect("writing to memory");
            }
        }
        let bytes = w.into_inner().expect("writing to memory");
        String::from_utf8(bytes).expect("UTF-8 fields")
    }

    /// Parses a study CSV (named `path` in errors), checking its header and every row.
    pub fn parse(path: &Path, text: &str) -> Result<Self> {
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
        let n = header.len();
        if n < TAIL.len() + 1 || header[0] != "study" || header[n - TAIL.len()..] != TAIL {
            return Err(bad(
                1,
                format!(
                    "expected header study,<keys...>,{}; found {}",
                    TAIL.join(","),
                    header.join(",")
                ),
            ));
        }
        let keys = header[1..n - TAIL.len()].to_vec();
        let mut table = StudyTable {
            study: String::new(),
            keys,
            seed: 0,
            conditions: Vec::new(),
        };
        for (i, record) in reader.records().enumerate() {
            let line = i as u64 + 2;
            let record = record.map_err(|e| bad(line, e.to_string()))?;
            if record.len() != n {
                return Err(bad(
                    line,
                    format!("expected {n} columns, found {}", record.len()),
                ));
            }
            let field = |j: usize| record.get(j).unwrap_or("");
            let tail = |j: usize| field(n - TAIL.len() + j);
            let number = |j: usize| {
                tail(j)
                    .parse::<f64>()
                    .map_err(|e| bad(line, format!("{}: {e}", TAIL[j])))
            };
            let whole = |j: usize| {
                tail(j)
                    .parse::<u64>()
                    .map_err(|e| bad(line, format!("{}: {e}", TAIL[j])))
            };
            let measure = Measure::from_name(tail(1))
                .ok_or_else(|| bad(line, format!("unknown measure {:?}", tail(1))))?;
            let row = CurveRow {
                n_train: whole(0)? as usize,
                measure,
                runs: whole(2)?,
                mean: number(3)?,
                ci95: number(4)?,
            };
            if table.conditions.is_empty() {
                table.study = field(0).to_string();
                table.seed = whole(5)?;
            }
            let values: Vec<String> = (1..n - TAIL.len()).map(|j| field(j).to_string()).collect();
            match table.conditions.iter_mut().find(|c| c.values == values) {
                Some(c) => c.rows.push(row),
                None => table.conditions.push(ConditionRows {
                    values,
                    rows: vec![row],
                }),
            }
        }
        Ok(table)
    }

    /// Reads and parses a study CSV file.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| HarnessError::io(path, e))?;
        Self::parse(path, &text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_round_trip_even_with_commas_in_labels() {
        let table = StudyTable {
            study: "s".into(),
            keys: vec!["protocol.places".into()],
            seed: 9,
            conditions: vec![ConditionRows {
                values: vec!["a,b \"c\"".into()],
                rows: vec![CurveRow {
                    n_train: 3,
                    measure: Measure::PositionErrorM,
                    runs: 40,
                    mean: 0.1 + 0.2,
                    ci95: 1e-17,
                }],
            }],
        };
        let text = table.to_csv();
        assert!(text.contains("\"a,b \"\"c\"\"\""), "{text}");
        assert!(text.starts_with("study,protocol.places,n_train,measure,runs,mean,ci95,seed\n"));
        assert_eq!(StudyTable::parse(Path::new("x.csv"), &text).unwrap(), table);
    }

    #[test]
    fn a_foreign_header_or_a_short_row_is_an_error_with_its_line() {
        let e = StudyTable::parse(Path::new("x.csv"), "a,b\n1,2\n").unwrap_err();
        assert!(e.to_string().starts_with("x.csv:1:"), "{e}");
        let text = "study,n_train,measure,runs,mean,ci95,seed\ns,1,accuracy,4,0.5,0.1,7\ns,1\n";
        let e = StudyTable::parse(Path::new("y.csv"), text).unwrap_err();
        assert!(e.to_string().starts_with("y.csv:3:"), "{e}");
        let text = "study,n_train,measure,runs,mean,ci95,seed\ns,1,speed,4,0.5,0.1,7\n";
        let e = StudyTable::parse(Path::new("z.csv"), text).unwrap_err();
        assert!(e.to_string().contains("unknown measure"), "{e}");
    }
}
