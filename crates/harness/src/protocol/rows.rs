//! Study results as tidy CSV, written and read in one place (with the `csv` crate): one row per
//! condition × dataset × training count × measure, with the header
//! `study,<sweep keys...>,dataset,n_train,measure,n,mean,ci95,seed`.
//!
//! A row of dataset `d` (0, 1, …) holds the mean over that dataset's runs (`n` runs, CI over
//! runs); the pooled row of dataset `all` holds the mean of the dataset means (`n` datasets, a
//! t-interval over datasets): the variation between independently drawn worlds, which is what
//! the figures draw and the verdicts use.
//!
//! The resumable study runner writes and rereads partial results with it, and `placelearn plot`
//! reads any study CSV with it. Floats are written in Rust's shortest exact form, so they read
//! back bit for bit.

use crate::error::{HarnessError, Result};
use crate::protocol::learning_curve::LearningCurve;
use crate::protocol::measure::{Measure, NEAREST_BINS};
use crate::protocol::statistics::{Estimate, RunningStats, crossover};
use std::path::Path;

/// The columns after the sweep keys.
const TAIL: [&str; 7] = ["dataset", "n_train", "measure", "n", "mean", "ci95", "seed"];

/// The `dataset` value of pooled rows.
const POOLED: &str = "all";

/// One measured value of one condition.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveRow {
    /// The dataset (`Some(d)`), or `None` for the row pooled over every dataset.
    pub dataset: Option<usize>,
    /// Number of stored training cases.
    pub n_train: usize,
    /// What was measured.
    pub measure: Measure,
    /// Number of units averaged: runs (or test grids, for the distance bins) of a dataset, or
    /// datasets for a pooled row.
    pub n: u64,
    /// Mean over those units.
    pub mean: f64,
    /// Half-width of the 95% confidence interval of the mean.
    pub ci95: f64,
}

impl CurveRow {
    fn from_stats(dataset: usize, n_train: usize, measure: Measure, s: &RunningStats) -> Self {
        Self {
            dataset: Some(dataset),
            n_train,
            measure,
            n: s.count(),
            mean: s.mean(),
            ci95: s.ci95(),
        }
    }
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

/// Training cases at which a pooled curve first reaches `level` (interpolated).
pub fn cases_to(curve: &[CurvePoint], level: f64) -> Option<f64> {
    let xy: Vec<(f64, f64)> = curve.iter().map(|p| (p.n_train as f64, p.mean)).collect();
    crossover(&xy, level)
}

/// The pooled curve of `measure` in `rows` (the rows with `dataset = all`: mean over datasets,
/// CI across datasets), in increasing training count. Per-dataset rows are left out.
pub fn curve<'a>(
    rows: impl IntoIterator<Item = &'a CurveRow>,
    measure: Measure,
) -> Vec<CurvePoint> {
    let mut points: Vec<CurvePoint> = rows
        .into_iter()
        .filter(|r| r.measure == measure && r.dataset.is_none())
        .map(|r| CurvePoint {
            n_train: r.n_train,
            mean: r.mean,
            ci95: r.ci95,
        })
        .collect();
    points.sort_by_key(|p| p.n_train);
    points
}

/// The rows of dataset `dataset` of one condition, in CSV order: per training count every curve
/// measure with data, then the curve's `accuracy_area`, then the distance bins with data.
pub fn curve_rows(curve: &LearningCurve, dataset: usize) -> Vec<CurveRow> {
    let mut rows = Vec::with_capacity(curve.points.len() * Measure::CURVE.len() + 1);
    for (k, p) in curve.points.iter().enumerate() {
        for (measure, s) in Measure::CURVE.iter().zip(&p.measures) {
            if s.count() > 0 {
                rows.push(CurveRow::from_stats(dataset, k + 1, *measure, s));
            }
        }
    }
    let last = curve.points.len();
    rows.push(CurveRow::from_stats(
        dataset,
        last,
        Measure::AccuracyArea,
        &curve.accuracy_area,
    ));
    for (b, s) in curve.accuracy_nearest.iter().enumerate().take(NEAREST_BINS) {
        if s.count() > 0 {
            rows.push(CurveRow::from_stats(
                dataset,
                last,
                Measure::AccuracyNearest(b as u8),
                s,
            ));
        }
    }
    for (p, s) in curve.accuracy_by_place.iter().enumerate() {
        if s.count() > 0 {
            let place = u16::try_from(p).expect("at most 65535 places");
            rows.push(CurveRow::from_stats(
                dataset,
                last,
                Measure::AccuracyPlace(place),
                s,
            ));
        }
    }
    rows
}

/// The pooled rows of a condition's per-dataset rows: for every (training count, measure) in
/// order of first appearance, the mean of the dataset means with a t-interval over datasets
/// (per-place measures are not pooled: [`Measure::is_per_place`]).
pub fn pooled_rows(per_dataset: &[CurveRow]) -> Vec<CurveRow> {
    let mut keys: Vec<(usize, Measure)> = Vec::new();
    for r in per_dataset
        .iter()
        .filter(|r| r.dataset.is_some() && !r.measure.is_per_place())
    {
        if !keys.contains(&(r.n_train, r.measure)) {
            keys.push((r.n_train, r.measure));
        }
    }
    keys.into_iter()
        .map(|(n_train, measure)| {
            let means: Vec<f64> = per_dataset
                .iter()
                .filter(|r| r.dataset.is_some() && r.n_train == n_train && r.measure == measure)
                .map(|r| r.mean)
                .collect();
            let e = Estimate::of(&means);
            CurveRow {
                dataset: None,
                n_train,
                measure,
                n: e.n,
                mean: e.mean,
                ci95: e.ci95,
            }
        })
        .collect()
}

/// The per-dataset values of `measure` after `n_train` cases, as `(dataset, mean)` in dataset
/// order.
pub fn dataset_values(rows: &[CurveRow], measure: Measure, n_train: usize) -> Vec<(usize, f64)> {
    let mut v: Vec<(usize, f64)> = rows
        .iter()
        .filter(|r| r.measure == measure && r.n_train == n_train)
        .filter_map(|r| r.dataset.map(|d| (d, r.mean)))
        .collect();
    v.sort_by_key(|(d, _)| *d);
    v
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
                    r.dataset.map_or(POOLED.to_string(), |d| d.to_string()),
                    r.n_train.to_string(),
                    r.measure.name(),
                    r.n.to_string(),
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
            let measure = Measure::from_name(tail(2))
                .ok_or_else(|| bad(line, format!("unknown measure {:?}", tail(2))))?;
            let dataset = match tail(0) {
                POOLED => None,
                _ => Some(whole(0)? as usize),
            };
            let row = CurveRow {
                dataset,
                n_train: whole(1)? as usize,
                measure,
                n: whole(3)?,
                mean: number(4)?,
                ci95: number(5)?,
            };
            if table.conditions.is_empty() {
                table.study = field(0).to_string();
                table.seed = whole(6)?;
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
    fn a_curve_is_the_pooled_rows_only() {
        let row = |dataset, n_train, mean| CurveRow {
            dataset,
            n_train,
            measure: Measure::Accuracy,
            n: 2,
            mean,
            ci95: 0.1,
        };
        let rows = [
            row(Some(0), 1, 0.1),
            row(Some(0), 2, 0.3),
            row(Some(1), 1, 0.2),
            row(Some(1), 2, 0.5),
            row(None, 2, 0.4),
            row(None, 1, 0.15),
        ];
        let c = curve(&rows, Measure::Accuracy);
        assert_eq!(
            c.iter().map(|p| (p.n_train, p.mean)).collect::<Vec<_>>(),
            vec![(1, 0.15), (2, 0.4)]
        );
        assert!(curve(&rows, Measure::PositionErrorM).is_empty());
    }

    #[test]
    fn rows_round_trip_even_with_commas_in_labels() {
        let table = StudyTable {
            study: "s".into(),
            keys: vec!["protocol.places".into()],
            seed: 9,
            conditions: vec![ConditionRows {
                values: vec!["a,b \"c\"".into()],
                rows: vec![
                    CurveRow {
                        dataset: Some(0),
                        n_train: 3,
                        measure: Measure::PositionErrorM,
                        n: 40,
                        mean: 0.1 + 0.2,
                        ci95: 1e-17,
                    },
                    CurveRow {
                        dataset: None,
                        n_train: 3,
                        measure: Measure::AccuracyNearest(2),
                        n: 20,
                        mean: 0.5,
                        ci95: 0.25,
                    },
                ],
            }],
        };
        let text = table.to_csv();
        assert!(text.contains("\"a,b \"\"c\"\"\""), "{text}");
        assert!(
            text.starts_with("study,protocol.places,dataset,n_train,measure,n,mean,ci95,seed\n")
        );
        assert!(
            text.contains(",all,3,accuracy_nearest_1.0_1.5m,20,"),
            "{text}"
        );
        assert_eq!(StudyTable::parse(Path::new("x.csv"), &text).unwrap(), table);
    }

    #[test]
    fn pooled_rows_are_t_intervals_over_dataset_means() {
        let row = |d, mean| CurveRow {
            dataset: Some(d),
            n_train: 1,
            measure: Measure::Accuracy,
            n: 400,
            mean,
            ci95: 0.01,
        };
        let rows = vec![row(0, 0.6), row(1, 0.8), row(2, 0.7)];
        let pooled = pooled_rows(&rows);
        assert_eq!(pooled.len(), 1);
        let p = &pooled[0];
        assert_eq!((p.dataset, p.n), (None, 3));
        assert!((p.mean - 0.7).abs() < 1e-12);
        // sd 0.1, t(2) = 4.303: the spread between datasets, not the runs' CI of 0.01.
        assert!((p.ci95 - 4.303 * 0.1 / 3f64.sqrt()).abs() < 1e-9, "{p:?}");
        assert_eq!(dataset_values(&rows, Measure::Accuracy, 1)[2], (2, 0.7));
    }

    #[test]
    fn a_foreign_header_or_a_short_row_is_an_error_with_its_line() {
        let e = StudyTable::parse(Path::new("x.csv"), "a,b\n1,2\n").unwrap_err();
        assert!(e.to_string().starts_with("x.csv:1:"), "{e}");
        let text =
            "study,dataset,n_train,measure,n,mean,ci95,seed\ns,0,1,accuracy,4,0.5,0.1,7\ns,1\n";
        let e = StudyTable::parse(Path::new("y.csv"), text).unwrap_err();
        assert!(e.to_string().starts_with("y.csv:3:"), "{e}");
        let text = "study,dataset,n_train,measure,n,mean,ci95,seed\ns,0,1,speed,4,0.5,0.1,7\n";
        let e = StudyTable::parse(Path::new("z.csv"), text).unwrap_err();
        assert!(e.to_string().contains("unknown measure"), "{e}");
    }
}
