//! A recorded tour: the recorded-readings CSV ([`crate::files::readings_csv`]) with two more columns,
//! the odometry of each stop. Each case (`case_id`) is one stop, in order of first appearance;
//! every row of a stop carries its odometry:
//!
//! | column | meaning |
//! | --- | --- |
//! | `odometry_dx_m`, `odometry_dy_m` | the displacement measured by odometry from the previous stop's first scan to this stop's, metres east and north (finite; the first stop's are not used) |
//!
//! The `place` column, when every stop has one, is the hidden truth the learning is evaluated
//! against; empty, the tour is learned without evaluation.

use crate::error::{HarnessError, Result};
use crate::files::readings_csv::{
    COLUMNS, ReadingRow, RecordedCase, csv_error, parse_readings, reading_fields,
};
use placelearn_sim::{RobotSpec, SonarParams};
use std::collections::HashMap;
use std::path::Path;

/// The odometry columns, east then north.
pub const ODOMETRY_COLUMNS: [&str; 2] = ["odometry_dx_m", "odometry_dy_m"];

/// One stop of a recorded tour.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedStop {
    /// Its readings (one case of the readings file).
    pub case: RecordedCase,
    /// The odometry from the previous stop, metres (east, north).
    pub odometry_m: (f64, f64),
}

/// The columns of a tour's per-stop truth table (`placelearn tour --truth`, and what
/// `placelearn tour -o` wrote before it wrote recorded tours): recognised so that `learn` can say
/// what such a file is.
const TRUTH_TABLE_COLUMNS: [&str; 3] = ["stop", "path_m", "odometry_dx_m"];

/// The CSV text of a recorded tour: the readings `rows` as
/// [`readings_csv`](crate::files::readings_csv::readings_csv) writes them, each
/// followed by the odometry of its stop, `odometry[case_id]` (so the case ids of `rows` are
/// `0..odometry.len()`), written in full precision (the shortest text that reads back the same
/// number).
pub fn recorded_tour_csv(rows: &[ReadingRow], odometry: &[(f64, f64)]) -> String {
    let mut out = format!("{},{}\n", COLUMNS.join(","), ODOMETRY_COLUMNS.join(","));
    for row in rows {
        let (dx, dy) = odometry[row.case_id as usize];
        out.push_str(&format!("{},{dx},{dy}\n", reading_fields(row)));
    }
    out
}

/// Reads a recorded tour (see the module's columns); errors name the file, line and column.
pub fn read_recorded_tour(
    path: &Path,
    robot: &RobotSpec,
    sonar: &SonarParams,
) -> Result<Vec<RecordedStop>> {
    let bytes = std::fs::read(path).map_err(|e| HarnessError::io(path, e))?;
    parse_recorded_tour(path, &bytes, robot, sonar)
}

/// Parses the bytes of a recorded tour (named `path` in errors): the readings as
/// [`parse_readings`] checks them, then the odometry columns — missing, not a finite number, or
/// differing between the rows of one stop are errors naming the line and the column.
pub fn parse_recorded_tour(
    path: &Path,
    bytes: &[u8],
    robot: &RobotSpec,
    sonar: &SonarParams,
) -> Result<Vec<RecordedStop>> {
    refuse_truth_table(path, bytes)?;
    let cases = parse_readings(path, bytes, robot, sonar)?;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(bytes);
    // The readings parsed, so the header and every record do.
    let headers = reader
        .headers()
        .map_err(|e| csv_error(path, 1, e.to_string()))?
        .clone();
    let column = |name: &str| {
        headers.iter().position(|h| h == name).ok_or_else(|| {
            csv_error(
                path,
                1,
                format!(
                    "missing column {name:?}; a recorded tour's header names the readings' columns and {}",
                    ODOMETRY_COLUMNS.join(",")
                ),
            )
        })
    };
    let case_col = column("case_id")?;
    let (dx, dy) = (column(ODOMETRY_COLUMNS[0])?, column(ODOMETRY_COLUMNS[1])?);
    let mut odometry: HashMap<u64, ((f64, f64), u64)> = HashMap::new();
    for record in reader.records() {
        let record = record.map_err(|e| csv_error(path, 1, e.to_string()))?;
        let line = record.position().map_or(0, |p| p.line());
        let value = |i: usize, name: &str| {
            let found = record.get(i).unwrap_or("");
            found
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    csv_error(
                        path,
                        line,
                        format!(
                            "column {name}: found {found:?}, allowed a finite number of metres"
                        ),
                    )
                })
        };
        let here = (
            value(dx, ODOMETRY_COLUMNS[0])?,
            value(dy, ODOMETRY_COLUMNS[1])?,
        );
        let case_id: u64 = record
            .get(case_col)
            .and_then(|f| f.parse().ok())
            .expect("the readings checked case_id");
        match odometry.get(&case_id) {
            Some(&(first, first_line)) if first != here => {
                return Err(csv_error(
                    path,
                    line,
                    format!(
                        "columns {}: case_id {case_id} has odometry ({}, {}) here but ({}, {}) on line {first_line}; every row of a stop has the same odometry",
                        ODOMETRY_COLUMNS.join(","),
                        here.0,
                        here.1,
                        first.0,
                        first.1
                    ),
                ));
            }
            Some(_) => {}
            None => {
                odometry.insert(case_id, (here, line));
            }
        }
    }
    Ok(cases
        .into_iter()
        .map(|case| RecordedStop {
            odometry_m: odometry[&case.case_id].0,
            case,
        })
        .collect())
}

/// An error when `bytes` are a tour's truth table rather than a recorded tour: a header with the
/// truth table's columns and no `case_id`.
fn refuse_truth_table(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(bytes);
    let Ok(headers) = reader.headers() else {
        return Ok(());
    };
    if !headers.iter().any(|h| h == "case_id")
        && TRUTH_TABLE_COLUMNS
            .iter()
            .all(|name| headers.iter().any(|h| h == *name))
    {
        return Err(csv_error(
            path,
            1,
            "this is a tour's truth table (one row per stop: stop,place,x_m,y_m,heading_deg,path_m,odometry_…, written by `placelearn tour --truth` or by earlier versions of `placelearn tour -o`), not a recorded tour: it holds no readings. Write a recorded tour with `placelearn tour ENV -o tour.csv` and learn on that, or learn on the environment itself with `placelearn learn ENV`",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str =
        "case_id,scan_id,x_m,y_m,heading_deg,sensor,range_m,place,odometry_dx_m,odometry_dy_m\n";

    fn parse(text: &str) -> Result<Vec<RecordedStop>> {
        parse_recorded_tour(
            Path::new("t.csv"),
            text.as_bytes(),
            &RobotSpec::nomad_200(),
            &SonarParams::default(),
        )
    }

    #[test]
    fn stops_keep_their_odometry_in_file_order() {
        let stops = parse(&format!(
            "{HEAD}4,0,1,2,0,0,1.0,hall,0,0\n4,0,1,2,0,1,1.5,hall,0,0\n2,1,3,2,0,0,2.0,room,2.1,-0.1\n"
        ))
        .unwrap();
        assert_eq!(stops.len(), 2);
        assert_eq!(stops[0].case.case_id, 4);
        assert_eq!(stops[0].case.readings.len(), 2);
        assert_eq!(stops[1].odometry_m, (2.1, -0.1));
        assert_eq!(stops[1].case.place.as_deref(), Some("room"));
    }

    #[test]
    fn bad_odometry_names_file_line_and_column() {
        let e = parse("case_id,scan_id,x_m,y_m,heading_deg,sensor,range_m,place,odometry_dx_m\n0,0,1,2,0,0,1.0,a,0\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("t.csv:1:") && e.contains("missing column \"odometry_dy_m\""),
            "{e}"
        );
        let e = parse(&format!(
            "{HEAD}0,0,1,2,0,0,1.0,a,0,0\n1,1,1,2,0,0,1.0,a,inf,0\n"
        ))
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("t.csv:3:") && e.contains("column odometry_dx_m: found \"inf\""),
            "{e}"
        );
        let e = parse(&format!("{HEAD}0,0,1,2,0,0,1.0,a,0,NaN\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("t.csv:2:") && e.contains("odometry_dy_m"),
            "{e}"
        );
        let e = parse(&format!(
            "{HEAD}0,0,1,2,0,0,1.0,a,0,1\n0,0,1,2,0,1,1.0,a,0,2\n"
        ))
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("t.csv:3:") && e.contains("line 2"), "{e}");
        // No stops: the readings' own error.
        let e = parse(HEAD).unwrap_err().to_string();
        assert!(
            e.starts_with("t.csv:1:") && e.contains("no readings"),
            "{e}"
        );
    }
}
