//! The versioned binary format of a [`PlaceLibrary`].
//!
//! All numbers are little-endian. Version 2 (written since issue 25 part 5; version 1 files,
//! which end after the cases, are still read, as libraries of cases only):
//!
//! | field | type |
//! | --- | --- |
//! | magic | the 8 bytes `PLACELIB` |
//! | format version | u32 (1) |
//! | metric kind | u8: 0 ternary, 1 Moravec/Blackwell, 2 Moravec/Blackwell in another log base |
//! | tau (ternary only) | f32 |
//! | log base (kind 2 only) | u8: 0 for e, 10 for 10 |
//! | window rows, cols | u64, u64 |
//! | case count | u64 |
//! | per case: name length, name | u32, UTF-8 bytes |
//! | position x, y | f64, f64 |
//! | grid rows, cols, cell size | u64, u64, f64 |
//! | grid centre x, y | f64, f64 |
//! | log-odds clamp | f32 |
//! | log-odds, row-major | rows × cols f32 |
//! | generalised grid count (version 2) | u64: 0, or one per place |
//! | per place, in the order first stored: name length, name | u32, UTF-8 bytes |
//! | its grid: rows, cols, cell size, centre, clamp, log-odds | as a case's grid |
//! | checksum | u64, FNV-1a of every byte before it |
//!
//! Reading checks every length against the bytes that remain before allocating, so a corrupt
//! length cannot cause a giant allocation, and reports every defect as a [`LearnerError`].

use crate::error::LearnerError;
use crate::library::PlaceLibrary;
use crate::mb_log_base::MbLogBase;
use crate::metric::Metric;
use crate::registration::RegistrationWindow;
use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};

/// The first eight bytes of every place-library file.
pub const LIBRARY_MAGIC: &[u8; 8] = b"PLACELIB";

/// The format version this build writes (it reads this one and every earlier one).
pub const LIBRARY_FORMAT_VERSION: u32 = 2;

/// The first version with the generalised grids' section.
const FIRST_TWO_LEVEL_VERSION: u32 = 2;

/// Smallest possible encoded case (empty name is rejected, so 1 byte of name, 1 cell).
const MIN_CASE_BYTES: usize = 4 + 1 + 16 + 24 + 16 + 4 + 4;

/// FNV-1a, 64 bits.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

impl PlaceLibrary {
    /// Encodes the library in the current format version (see [`crate::library_format`]).
    pub fn to_bytes(&self) -> Vec<u8> {
        let cells: usize = self.cases().iter().map(|c| c.grid.log_odds().len()).sum();
        let mut out = Vec::with_capacity(64 + self.len() * 96 + cells * 4);
        out.extend_from_slice(LIBRARY_MAGIC);
        out.extend_from_slice(&LIBRARY_FORMAT_VERSION.to_le_bytes());
        match self.metric() {
            Metric::Ternary { tau } => {
                out.push(0);
                out.extend_from_slice(&tau.to_le_bytes());
            }
            Metric::MoravecBlackwell => out.push(1),
            Metric::MoravecBlackwellBase { base } => {
                out.push(2);
                out.push(match base {
                    MbLogBase::Two => 2,
                    MbLogBase::E => 0,
                    MbLogBase::Ten => 10,
                });
            }
        }
        let w = self.window();
        out.extend_from_slice(&(w.max_shift_rows as u64).to_le_bytes());
        out.extend_from_slice(&(w.max_shift_cols as u64).to_le_bytes());
        out.extend_from_slice(&(self.len() as u64).to_le_bytes());
        for case in self.cases() {
            out.extend_from_slice(&(case.place.len() as u32).to_le_bytes());
            out.extend_from_slice(case.place.as_bytes());
            for v in [case.position.x, case.position.y] {
                out.extend_from_slice(&v.to_le_bytes());
            }
            write_grid(&mut out, &case.grid);
        }
        out.extend_from_slice(&(self.generalised().len() as u64).to_le_bytes());
        for g in self.generalised() {
            out.extend_from_slice(&(g.place.len() as u32).to_le_bytes());
            out.extend_from_slice(g.place.as_bytes());
            write_grid(&mut out, &g.grid);
        }
        let checksum = fnv1a(&out);
        out.extend_from_slice(&checksum.to_le_bytes());
        out
    }

    /// Decodes a library written by [`to_bytes`](Self::to_bytes).
    ///
    /// Errors (never panics) on a foreign file, another format version, a truncated file, a
    /// length that the remaining bytes cannot hold, NaN or non-finite values, an invalid metric or
    /// geometry, trailing bytes, or a checksum mismatch.
    pub fn from_bytes(bytes: &[u8]) -> Result<PlaceLibrary, LearnerError> {
        let head = bytes.len().min(LIBRARY_MAGIC.len());
        if bytes[..head] != LIBRARY_MAGIC[..head] {
            return Err(LearnerError::NotALibrary);
        }
        let mut r = Reader { bytes, pos: 0 };
        r.take(LIBRARY_MAGIC.len(), "magic header")?;
        let version = r.u32("format version")?;
        if !(1..=LIBRARY_FORMAT_VERSION).contains(&version) {
            return Err(LearnerError::UnsupportedVersion {
                found: version,
                supported: LIBRARY_FORMAT_VERSION,
            });
        }
        let metric_at = r.pos;
        let metric = match r.u8("metric kind")? {
            0 => Metric::Ternary { tau: r.f32("tau")? },
            1 => Metric::MoravecBlackwell,
            2 => match r.u8("log base")? {
                0 => Metric::MoravecBlackwellBase { base: MbLogBase::E },
                2 => Metric::MoravecBlackwellBase {
                    base: MbLogBase::Two,
                },
                10 => Metric::MoravecBlackwellBase {
                    base: MbLogBase::Ten,
                },
                b => return Err(r.corrupt_at(metric_at, format!("unknown log base {b}"))),
            },
            k => return Err(r.corrupt_at(metric_at, format!("unknown metric kind {k}"))),
        };
        let window_at = r.pos;
        let rows = r.u64("window rows")?;
        let cols = r.u64("window cols")?;
        let window = RegistrationWindow::new(
            usize::try_from(rows).map_err(|_| r.corrupt_at(window_at, "window too large"))?,
            usize::try_from(cols).map_err(|_| r.corrupt_at(window_at, "window too large"))?,
        );
        let mut library = PlaceLibrary::new(metric, window)
            .map_err(|e| r.corrupt_at(metric_at, e.to_string()))?;
        let count = r.u64("case count")?;
        // Every case needs at least MIN_CASE_BYTES (plus the checksum after the last).
        let fits = (r.remaining().saturating_sub(8) / MIN_CASE_BYTES) as u64;
        if count > fits {
            return Err(LearnerError::Truncated {
                what: "case list",
                offset: r.pos,
                needed: usize::try_from(count)
                    .unwrap_or(usize::MAX)
                    .saturating_mul(MIN_CASE_BYTES),
                available: r.remaining(),
            });
        }
        for index in 0..count {
            read_case(&mut r, &mut library, index)?;
        }
        if version >= FIRST_TWO_LEVEL_VERSION {
            read_generalised(&mut r, &mut library)?;
        }
        let body_len = r.pos;
        let stored = r.u64("checksum")?;
        if r.remaining() != 0 {
            return Err(r.corrupt(format!(
                "{} trailing bytes after the checksum",
                r.remaining()
            )));
        }
        if stored != fnv1a(&bytes[..body_len]) {
            return Err(r.corrupt_at(body_len, "checksum mismatch: the file is damaged"));
        }
        Ok(library)
    }
}

/// Reads one case and adds it to the library.
fn read_case(
    r: &mut Reader<'_>,
    library: &mut PlaceLibrary,
    index: u64,
) -> Result<(), LearnerError> {
    let case_at = r.pos;
    let name_len = r.u32("place name length")? as usize;
    let name = r.take(name_len, "place name")?;
    let place = std::str::from_utf8(name)
        .map_err(|_| r.corrupt_at(case_at, format!("case {index}: place name is not UTF-8")))?
        .to_owned();
    let position = r.point("case position")?;
    let grid = read_grid(r, &format!("case {index}"))?;
    library
        .add(place, position, grid)
        .map_err(|e| r.corrupt_at(case_at, format!("case {index}: {e}")))?;
    Ok(())
}

/// Writes a grid: rows, cols, cell size, centre, clamp, log-odds row-major.
fn write_grid(out: &mut Vec<u8>, grid: &EvidenceGrid) {
    let g = grid.geometry();
    out.extend_from_slice(&(g.rows as u64).to_le_bytes());
    out.extend_from_slice(&(g.cols as u64).to_le_bytes());
    out.extend_from_slice(&g.cell_m.to_le_bytes());
    let centre = grid.centre();
    for v in [centre.x, centre.y] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&grid.clamp_log_odds().to_le_bytes());
    for l in grid.log_odds() {
        out.extend_from_slice(&l.to_le_bytes());
    }
}

/// Reads the generalised grids' section and sets them in the library.
fn read_generalised(r: &mut Reader<'_>, library: &mut PlaceLibrary) -> Result<(), LearnerError> {
    let at = r.pos;
    let count = r.u64("generalised grid count")?;
    let fits = (r.remaining().saturating_sub(8) / MIN_CASE_BYTES) as u64;
    if count > fits {
        return Err(r.corrupt_at(at, format!("{count} generalised grids cannot fit")));
    }
    let mut grids = Vec::new();
    for index in 0..count {
        let name_at = r.pos;
        let name_len = r.u32("generalised grid's place name length")? as usize;
        let name = r.take(name_len, "generalised grid's place name")?;
        let place = std::str::from_utf8(name)
            .map_err(|_| {
                r.corrupt_at(
                    name_at,
                    format!("generalised grid {index}: place name is not UTF-8"),
                )
            })?
            .to_owned();
        let grid = read_grid(r, &format!("generalised grid {index}"))?;
        grids.push(crate::library::GeneralisedPlace { place, grid });
    }
    if count > 0 {
        library
            .set_generalised(grids)
            .map_err(|e| r.corrupt_at(at, e))?;
    }
    Ok(())
}

/// Reads a grid written by [`write_grid`]; errors name `what` (`case 3`).
fn read_grid(r: &mut Reader<'_>, what: &str) -> Result<EvidenceGrid, LearnerError> {
    let geometry_at = r.pos;
    let rows = r.u64("grid rows")?;
    let cols = r.u64("grid cols")?;
    let cell_m = r.f64("grid cell size")?;
    let geometry = GridGeometry {
        rows: usize::try_from(rows).unwrap_or(usize::MAX),
        cols: usize::try_from(cols).unwrap_or(usize::MAX),
        cell_m,
    };
    geometry
        .validate()
        .map_err(|e| r.corrupt_at(geometry_at, format!("{what}: {e}")))?;
    let centre = r.point("grid centre")?;
    let clamp = r.f32("log-odds clamp")?;
    let cells = geometry.cells();
    let values_at = r.pos;
    let raw = r.take(cells.saturating_mul(4), "grid cells")?;
    let mut values = Vec::with_capacity(cells);
    for (i, chunk) in raw.chunks_exact(4).enumerate() {
        let l = f32::from_le_bytes([chunk[0], chunk[1], chunk[2], chunk[3]]);
        if l.is_nan() {
            let (row, col) = (i / geometry.cols, i % geometry.cols);
            return Err(r.corrupt_at(
                values_at + 4 * i,
                format!("{what}: NaN log-odds at cell ({row}, {col})"),
            ));
        }
        values.push(l);
    }
    EvidenceGrid::from_log_odds(geometry, centre, clamp, values)
        .map_err(|e| r.corrupt_at(geometry_at, format!("{what}: {e}")))
}

/// A bounds-checked little-endian cursor.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    fn take(&mut self, n: usize, what: &'static str) -> Result<&'a [u8], LearnerError> {
        if n > self.remaining() {
            return Err(LearnerError::Truncated {
                what,
                offset: self.pos,
                needed: n,
                available: self.remaining(),
            });
        }
        let out = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(out)
    }

    fn array<const N: usize>(&mut self, what: &'static str) -> Result<[u8; N], LearnerError> {
        let mut out = [0u8; N];
        out.copy_from_slice(self.take(N, what)?);
        Ok(out)
    }

    fn u8(&mut self, what: &'static str) -> Result<u8, LearnerError> {
        Ok(self.array::<1>(what)?[0])
    }

    fn u32(&mut self, what: &'static str) -> Result<u32, LearnerError> {
        self.array(what).map(u32::from_le_bytes)
    }

    fn u64(&mut self, what: &'static str) -> Result<u64, LearnerError> {
        self.array(what).map(u64::from_le_bytes)
    }

    fn f32(&mut self, what: &'static str) -> Result<f32, LearnerError> {
        self.array(what).map(f32::from_le_bytes)
    }

    fn f64(&mut self, what: &'static str) -> Result<f64, LearnerError> {
        self.array(what).map(f64::from_le_bytes)
    }

    /// Two finite f64 coordinates.
    fn point(&mut self, what: &'static str) -> Result<Point2, LearnerError> {
        let at = self.pos;
        let (x, y) = (self.f64(what)?, self.f64(what)?);
        if !(x.is_finite() && y.is_finite()) {
            return Err(self.corrupt_at(at, format!("{what} ({x}, {y}) is not finite")));
        }
        Ok(Point2::new(x, y))
    }

    fn corrupt(&self, reason: impl Into<String>) -> LearnerError {
        self.corrupt_at(self.pos, reason)
    }

    fn corrupt_at(&self, offset: usize, reason: impl Into<String>) -> LearnerError {
        LearnerError::Corrupt {
            offset,
            reason: reason.into(),
        }
    }
}
