//! Recorded sonar readings as CSV: how readings of a real robot (or of `placelearn scan`) come in.
//!
//! One row per reading, with the header
//! `case_id,scan_id,x_m,y_m,heading_deg,sensor,range_m,place`:
//!
//! | column | meaning |
//! | --- | --- |
//! | `case_id` | whole number ≥ 0; all rows of one case build one evidence grid |
//! | `scan_id` | whole number ≥ 0; the rows of one ring scan share it (and its case and pose) |
//! | `x_m`, `y_m` | the robot's centre when it scanned, metres (finite) |
//! | `heading_deg` | the turret heading, degrees counter-clockwise from +x (finite) |
//! | `sensor` | transducer index, 0 to `robot.sonar_count − 1`, counter-clockwise from the heading |
//! | `range_m` | measured range, 0 ≤ range ≤ `sonar.max_range_m`; the maximum means "no echo" |
//! | `place` | the case's place label (training), or empty (recognition) |
//!
//! The grid of a case is centred on the pose of its first scan (the scan of its first row). The
//! sensor's position and bearing come from [`RobotSpec::sonar_mount`] and the beam's half-angle
//! and maximum range from [`SonarParams`], so a log needs only poses and ranges.

use crate::error::{HarnessError, Result};
use crate::files::atomic::write_atomic;
use placelearn_grid::{Point2, Pose, SonarReading};
use placelearn_sim::{RobotSpec, SonarParams};
use std::collections::HashMap;
use std::path::Path;

/// The columns of a readings file, in the order they are written.
pub const COLUMNS: [&str; 8] = [
    "case_id",
    "scan_id",
    "x_m",
    "y_m",
    "heading_deg",
    "sensor",
    "range_m",
    "place",
];

/// One row of a readings file.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadingRow {
    /// The case (one evidence grid) the reading belongs to.
    pub case_id: u64,
    /// The ring scan it belongs to.
    pub scan_id: u64,
    /// The robot's pose during the scan (heading in radians).
    pub pose: Pose,
    /// Transducer index.
    pub sensor: usize,
    /// Measured range, metres.
    pub range_m: f64,
    /// Place label of the case, if known.
    pub place: Option<String>,
}

/// The readings of one case, ready to build an evidence grid from.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedCase {
    /// The case's id in the file.
    pub case_id: u64,
    /// Its place label (`None` when the column is empty).
    pub place: Option<String>,
    /// The pose of its first scan: the grid's centre.
    pub first_position: Point2,
    /// Its readings, in file order.
    pub readings: Vec<SonarReading>,
    /// 1-based line of its first row.
    pub line: u64,
}

/// The CSV text of `rows`, with the header line first; positions, headings and ranges are
/// written to six decimals.
pub fn readings_csv(rows: &[ReadingRow]) -> String {
    let mut out = COLUMNS.join(",");
    out.push('\n');
    for r in rows {
        out.push_str(&reading_fields(r));
        out.push('\n');
    }
    out
}

/// The fields of one row of [`readings_csv`], comma-separated, without the line's end.
pub(crate) fn reading_fields(r: &ReadingRow) -> String {
    let place = r.place.as_deref().unwrap_or("");
    let place = if place.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", place.replace('"', "\"\""))
    } else {
        place.to_string()
    };
    format!(
        "{},{},{},{},{},{},{},{}",
        r.case_id,
        r.scan_id,
        micro(r.pose.position.x),
        micro(r.pose.position.y),
        micro(r.pose.heading_rad.to_degrees()),
        r.sensor,
        micro(r.range_m),
        place
    )
}

/// `v` rounded to six decimals (micrometres, micro-degrees), without trailing zeros.
fn micro(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// Writes `rows` to `path` atomically (see [`readings_csv`]).
pub fn write_readings(path: &Path, rows: &[ReadingRow]) -> Result<()> {
    write_atomic(path, readings_csv(rows).as_bytes())
}

/// Reads a readings file into its rows, checking every value (see [`parse_rows`]).
pub fn read_rows(path: &Path, robot: &RobotSpec, sonar: &SonarParams) -> Result<Vec<ReadingRow>> {
    let bytes = std::fs::read(path).map_err(|e| HarnessError::io(path, e))?;
    parse_rows(path, &bytes, robot, sonar)
}

/// Reads a readings file and groups its rows into cases (see [`parse_readings`]).
pub fn read_readings(
    path: &Path,
    robot: &RobotSpec,
    sonar: &SonarParams,
) -> Result<Vec<RecordedCase>> {
    let bytes = std::fs::read(path).map_err(|e| HarnessError::io(path, e))?;
    parse_readings(path, &bytes, robot, sonar)
}

/// An error of line `line` of the CSV file `path`.
pub(crate) fn csv_error(path: &Path, line: u64, message: impl Into<String>) -> HarnessError {
    HarnessError::Csv {
        path: path.to_path_buf(),
        line,
        message: message.into(),
    }
}

/// Parses the bytes of a readings file (named `path` in errors) into rows. Errors name the line,
/// the column and the allowed range: a missing column, a value that is not a number, a non-finite
/// pose, a sensor index ≥ `robot.sonar_count`, a range outside `0..=sonar.max_range_m`, a scan id
/// reused with another case or pose, or a file without readings.
pub fn parse_rows(
    path: &Path,
    bytes: &[u8],
    robot: &RobotSpec,
    sonar: &SonarParams,
) -> Result<Vec<ReadingRow>> {
    Ok(parse_lines(path, bytes, robot, sonar)?
        .into_iter()
        .map(|(_, row)| row)
        .collect())
}

/// [`parse_rows`] with the 1-based line of each row.
fn parse_lines(
    path: &Path,
    bytes: &[u8],
    robot: &RobotSpec,
    sonar: &SonarParams,
) -> Result<Vec<(u64, ReadingRow)>> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(bytes);
    let csv_err = |e: csv::Error| {
        let line = e.position().map_or(1, |p| p.line());
        let message = match e.kind() {
            csv::ErrorKind::UnequalLengths {
                expected_len, len, ..
            } => format!("expected {expected_len} fields as in the header, found {len}"),
            _ => e.to_string().replace('\n', " "),
        };
        csv_error(path, line, message)
    };
    let headers = reader.headers().map_err(csv_err)?.clone();
    let mut index = [0usize; 8];
    for (slot, name) in index.iter_mut().zip(COLUMNS) {
        *slot = headers.iter().position(|h| h == name).ok_or_else(|| {
            csv_error(
                path,
                1,
                format!(
                    "missing column {name:?}; the header must name {}",
                    COLUMNS.join(",")
                ),
            )
        })?;
    }
    let mut rows = Vec::new();
    let mut scans: HashMap<u64, (u64, Pose, u64)> = HashMap::new();
    for record in reader.records() {
        let record = record.map_err(csv_err)?;
        let line = record.position().map_or(0, |p| p.line());
        let bad = |i: usize, allowed: String| {
            let found = record.get(index[i]).unwrap_or("");
            let column = COLUMNS[i];
            csv_error(
                path,
                line,
                format!("column {column}: found {found:?}, allowed {allowed}"),
            )
        };
        let whole = |i: usize| record.get(index[i]).and_then(|f| f.parse::<u64>().ok());
        let num = |i: usize| {
            let v = record.get(index[i]).and_then(|f| f.parse::<f64>().ok());
            v.filter(|v| v.is_finite())
        };
        let id = "a whole number ≥ 0";
        let case_id = whole(0).ok_or_else(|| bad(0, id.into()))?;
        let scan_id = whole(1).ok_or_else(|| bad(1, id.into()))?;
        let metres = "a finite number of metres";
        let x = num(2).ok_or_else(|| bad(2, metres.into()))?;
        let y = num(3).ok_or_else(|| bad(3, metres.into()))?;
        let heading = num(4).ok_or_else(|| bad(4, "a finite number of degrees".into()))?;
        let pose = Pose::new(x, y, heading.to_radians());
        let n = robot.sonar_count;
        let sensor = whole(5).filter(|&s| s < n as u64).ok_or_else(|| {
            bad(
                5,
                format!("0 to {} (robot.sonar_count = {n})", n.saturating_sub(1)),
            )
        })?;
        let max = sonar.max_range_m;
        // Six written decimals may round the maximum range up by at most half a micrometre.
        let range_m = num(6)
            .filter(|r| (0.0..=max + 1e-6).contains(r))
            .ok_or_else(|| bad(6, format!("0 to {max} metres (sonar.max_range_m)")))?;
        match scans.get(&scan_id) {
            Some(&(case, p, first)) if case != case_id || p != pose => {
                return Err(csv_error(
                    path,
                    line,
                    format!(
                        "scan_id {scan_id} was used on line {first} with another case_id or pose; the rows of one scan share case_id, x_m, y_m and heading_deg"
                    ),
                ));
            }
            Some(_) => {}
            None => {
                scans.insert(scan_id, (case_id, pose, line));
            }
        }
        let place = record
            .get(index[7])
            .filter(|p| !p.is_empty())
            .map(String::from);
        rows.push((
            line,
            ReadingRow {
                case_id,
                scan_id,
                pose,
                sensor: sensor as usize,
                range_m: range_m.min(max),
                place,
            },
        ));
    }
    if rows.is_empty() {
        return Err(csv_error(
            path,
            1,
            "no readings: the file has only a header",
        ));
    }
    Ok(rows)
}

/// Parses a readings file (see [`parse_rows`]) and groups its rows by `case_id`, in order of
/// first appearance. Every row of a case must carry the same place label.
pub fn parse_readings(
    path: &Path,
    bytes: &[u8],
    robot: &RobotSpec,
    sonar: &SonarParams,
) -> Result<Vec<RecordedCase>> {
    let mut cases: Vec<RecordedCase> = Vec::new();
    let mut by_id: HashMap<u64, usize> = HashMap::new();
    for (line, row) in parse_lines(path, bytes, robot, sonar)? {
        let k = *by_id.entry(row.case_id).or_insert_with(|| {
            cases.push(RecordedCase {
                case_id: row.case_id,
                place: row.place.clone(),
                first_position: row.pose.position,
                readings: Vec::new(),
                line,
            });
            cases.len() - 1
        });
        let case = &mut cases[k];
        if case.place != row.place {
            return Err(csv_error(
                path,
                line,
                format!(
                    "case_id {}: place {:?} differs from {:?} on line {}; every row of a case has the same place",
                    row.case_id,
                    row.place.as_deref().unwrap_or(""),
                    case.place.as_deref().unwrap_or(""),
                    case.line
                ),
            ));
        }
        let (origin, bearing_rad) = robot.sonar_mount(row.pose, row.sensor);
        case.readings.push(SonarReading {
            origin,
            bearing_rad,
            range_m: row.range_m,
            halfcone_rad: sonar.halfcone_deg.to_radians(),
            max_range_m: sonar.max_range_m,
        });
    }
    Ok(cases)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const GOOD: &str = "case_id,scan_id,x_m,y_m,heading_deg,sensor,range_m,place\n\
        0,0,1.5,2,90,0,1.25,hall\n0,0,1.5,2,90,15,6.477,hall\n1,1,3,4,0,3,0.5,\n";

    const ROBOT: RobotSpec = RobotSpec::nomad_200();

    fn parse(text: &[u8]) -> Result<Vec<RecordedCase>> {
        parse_readings(Path::new("r.csv"), text, &ROBOT, &SonarParams::default())
    }

    fn rows(text: &str) -> Vec<ReadingRow> {
        parse_rows(
            Path::new("r.csv"),
            text.as_bytes(),
            &ROBOT,
            &SonarParams::default(),
        )
        .unwrap()
    }

    fn error_of(text: &str) -> String {
        parse(text.as_bytes()).unwrap_err().to_string()
    }

    #[test]
    fn cases_group_rows_and_mount_sensors() {
        let cases = parse(GOOD.as_bytes()).unwrap();
        assert_eq!(cases.len(), 2);
        assert_eq!(cases[0].place.as_deref(), Some("hall"));
        assert_eq!(cases[1].place, None);
        assert_eq!(cases[0].first_position, Point2::new(1.5, 2.0));
        let r = cases[0].readings[0];
        // Sensor 0 faces the heading (north), 0.225 m from the centre.
        assert!(
            (r.origin.y - 2.225).abs() < 1e-9
                && (r.bearing_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-9
        );
        assert!(!cases[0].readings[1].is_echo());
    }

    #[test]
    fn written_rows_read_back() {
        let written = rows(GOOD);
        let again = rows(&readings_csv(&written));
        assert_eq!(written.len(), again.len());
        for (a, b) in written.iter().zip(&again) {
            assert_eq!(
                (a.case_id, a.scan_id, a.sensor, a.range_m),
                (b.case_id, b.scan_id, b.sensor, b.range_m)
            );
            assert!((a.pose.heading_rad - b.pose.heading_rad).abs() < 1e-7);
        }
    }

    #[test]
    fn bad_values_name_line_column_and_range() {
        let head = "case_id,scan_id,x_m,y_m,heading_deg,sensor,range_m,place\n";
        let e = error_of(&format!("{head}0,0,1,2,0,16,1.0,a\n"));
        assert!(
            e.starts_with("r.csv:2:") && e.contains("sensor") && e.contains("0 to 15"),
            "{e}"
        );
        let e = error_of(&format!("{head}0,0,1,2,0,1,1.0,a\n0,0,1,2,0,2,-1,a\n"));
        assert!(e.starts_with("r.csv:3:") && e.contains("range_m"), "{e}");
        let e = error_of(&format!("{head}0,0,NaN,2,0,1,1.0,a\n"));
        assert!(
            e.contains("column x_m: found \"NaN\"") && e.contains("finite"),
            "{e}"
        );
        let e = error_of(&format!("{head}0,0,1,2,inf,1,1.0,a\n"));
        assert!(e.contains("heading_deg"), "{e}");
        let e = error_of("case_id,scan_id,x_m,y_m,sensor,range_m,place\n0,0,1,2,1,1.0,a\n");
        assert!(e.contains("missing column \"heading_deg\""), "{e}");
        let e = error_of(&format!("{head}0,0,1,2,0,1,1.0,a\n1,0,1,2,0,2,1.0,a\n"));
        assert!(e.contains("scan_id 0"), "{e}");
        let e = error_of(&format!("{head}0,0,1,2,0,1,1.0,a\n0,1,1,2,0,2,1.0,b\n"));
        assert!(e.starts_with("r.csv:3:") && e.contains("same place"), "{e}");
        let e = error_of(&format!("{head}0,0,1,2\n"));
        assert!(e.contains("expected 8 fields"), "{e}");
        assert!(error_of(head).contains("no readings"));
    }

    proptest! {
        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
            let _ = parse(&bytes);
        }

        #[test]
        fn truncations_never_panic(cut in 0..GOOD.len(), junk in "[0-9a-z,.\"\n-]{0,20}") {
            let mut text = GOOD.as_bytes()[..cut].to_vec();
            let _ = parse(&text);
            text.extend_from_slice(junk.as_bytes());
            let _ = parse(&text);
        }
    }
}
