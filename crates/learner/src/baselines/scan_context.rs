//! A Scan Context-style descriptor (Kim & Kim 2018) of an evidence grid: a rings × sectors polar
//! matrix of occupancy around the robot, compared by the mean cosine distance of its sector
//! columns minimised over sector shifts (rotation), with a rotation-invariant ring key.
//!
//! **Input: the evidence grid, not the readings.** Scan Context was made for dense lidar
//! points; a sonar reading is a 25° cone with one range, and the occupancy evidence of a case
//! lives in its grid, built from the same readings by the sensor model. Describing the grid
//! compares the descriptor with registration on the same representation, so the study isolates
//! the matching method.
//!
//! **Bins.** Every cell whose centre lies within `max_radius_m` of the grid centre (the robot)
//! falls in ring `⌊ρ / max_radius_m · rings⌋` and sector `⌊θ / 360° · sectors⌋`, with θ
//! measured counter-clockwise from east. A bin's value is the largest positive certainty
//! `max(0, 2p − 1)` of its cells, the counterpart of Scan Context's largest point height: how
//! sure the evidence is that something stands there. Empty, unknown and confidently empty cells
//! all give 0, as empty lidar bins do; bins without a cell centre (near the robot) are 0.
//! θ is computed per quadrant, so a grid turned by 90° gives exactly the same columns shifted by
//! `sectors / 4` — which is why `sectors` must be a multiple of 4.
//!
//! **Distance.** Shift `s` compares query sector `j` with stored sector `j − s (mod sectors)`:
//! the mean, over the sectors where both columns have some occupancy, of the cosine similarity
//! of the two columns; the distance is `1 −` that mean (1 when no sector pair is engaged), and
//! the descriptor distance is its minimum over the shifts, ties to the smallest shift. The best
//! shift is the query's counter-clockwise turn relative to the stored case, in sectors. Kim &
//! Kim search every shift (rotation invariance, for a robot without a compass); here the grids
//! are already world-aligned by the compass, so `max_turn_sectors` can limit the search to the
//! compass error (0: no rotation at all).
//!
//! **Parameters and why.** Kim & Kim use 20 rings × 60 sectors (6° sectors) out to 80 m of
//! lidar. Here the defaults keep 20 × 60 and set the radius to the largest disc inside the grid
//! (`min(rows, cols) · cell_m / 2`, 4.8 m on the 64 × 64 grid of 0.15 m cells): beyond it the
//! grid has no cells in some directions, so a sector's outer rings would be empty by layout, not
//! by the place. A ring is then 0.24 m (1.6 cells) wide and an outer bin spans about 3 cells
//! of arc, so the outer bins hold several cells and only the innermost, where the robot stands in
//! free space, are empty.

use crate::error::{LearnerError, invalid};
use crate::registration::check_same_geometry;
use placelearn_grid::{EvidenceGrid, GridGeometry};
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// Default number of rings (Kim & Kim 2018).
pub const DEFAULT_RINGS: usize = 20;

/// Default number of sectors (Kim & Kim 2018: 6° each).
pub const DEFAULT_SECTORS: usize = 60;

/// Default number of ring-key candidates given the full distance (Kim & Kim 2018: 10).
pub const DEFAULT_CANDIDATES: usize = 10;

/// Parameters of the Scan Context-style method. In files: `rings` (1 to 256), `sectors` (4 to
/// 720, a multiple of 4), `max_radius_m` (0 < max_radius_m ≤ 1000; absent = the largest disc
/// inside the grid), `candidates` (1 to 1000000; absent = every stored case, no prefilter) and
/// `max_turn_sectors` (0 to sectors / 2; absent = every rotation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScanContextParams {
    /// Rings between the robot and `max_radius_m`.
    pub rings: usize,
    /// Sectors over 360°, counter-clockwise from east.
    pub sectors: usize,
    /// Outer radius of the descriptor, metres; `None` = `min(rows, cols) · cell_m / 2`.
    pub max_radius_m: Option<f64>,
    /// Cases nearest by ring key that get the full distance; `None` = every case. In a file,
    /// an absent `candidates` is `None` (no prefilter, as documented above), while
    /// [`Default`] in code keeps Kim & Kim's 10.
    #[serde(default)]
    pub candidates: Option<usize>,
    /// Largest rotation searched either way, in sectors; `None` = every rotation (Kim & Kim's
    /// rotation invariance), `Some(0)` = trust the compass (no rotation).
    pub max_turn_sectors: Option<usize>,
}

impl Default for ScanContextParams {
    fn default() -> Self {
        Self {
            rings: DEFAULT_RINGS,
            sectors: DEFAULT_SECTORS,
            max_radius_m: None,
            candidates: Some(DEFAULT_CANDIDATES),
            max_turn_sectors: None,
        }
    }
}

impl ScanContextParams {
    /// Checks every parameter against its allowed range (named by its field name).
    pub fn validate(&self) -> Result<(), LearnerError> {
        if !(1..=256).contains(&self.rings) {
            return Err(invalid("rings", self.rings, "1 to 256"));
        }
        if !(4..=720).contains(&self.sectors) || !self.sectors.is_multiple_of(4) {
            return Err(invalid(
                "sectors",
                self.sectors,
                "4 to 720, a multiple of 4",
            ));
        }
        if let Some(r) = self.max_radius_m
            && !(r.is_finite() && r > 0.0 && r <= 1000.0)
        {
            return Err(invalid(
                "max_radius_m",
                r,
                "0 < max_radius_m ≤ 1000 (metres)",
            ));
        }
        if let Some(k) = self.candidates
            && !(1..=1_000_000).contains(&k)
        {
            return Err(invalid("candidates", k, "1 to 1000000"));
        }
        if let Some(t) = self.max_turn_sectors
            && t > self.sectors / 2
        {
            return Err(invalid("max_turn_sectors", t, "0 to sectors / 2"));
        }
        Ok(())
    }

    /// The outer radius for grids of `geometry`, metres.
    pub fn radius_m(&self, geometry: &GridGeometry) -> f64 {
        self.max_radius_m
            .unwrap_or(geometry.rows.min(geometry.cols) as f64 * geometry.cell_m / 2.0)
    }
}

/// Which polar bin each cell of a grid geometry falls in, computed once per geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarLayout {
    geometry: GridGeometry,
    rings: usize,
    sectors: usize,
    /// Per cell (row-major): its bin `sector · rings + ring`, or `u32::MAX` outside the disc.
    bin_of_cell: Vec<u32>,
}

impl PolarLayout {
    /// The layout of `params` on grids of `geometry`.
    ///
    /// Errors when the parameters are invalid.
    pub fn new(params: &ScanContextParams, geometry: GridGeometry) -> Result<Self, LearnerError> {
        params.validate()?;
        let (rings, sectors) = (params.rings, params.sectors);
        let radius_m = params.radius_m(&geometry);
        let per_quadrant = sectors / 4;
        let mut bin_of_cell = Vec::with_capacity(geometry.cells());
        for r in 0..geometry.rows {
            for c in 0..geometry.cols {
                // Offsets of the cell centre from the grid centre in cells (exact half-integers).
                let x = c as f64 + 0.5 - geometry.cols as f64 / 2.0;
                let y = geometry.rows as f64 / 2.0 - r as f64 - 0.5;
                // Turn the point into the first quadrant: q quarter turns, (u > 0, v ≥ 0).
                let (q, u, v) = if x > 0.0 && y >= 0.0 {
                    (0, x, y)
                } else if x <= 0.0 && y > 0.0 {
                    (1, y, -x)
                } else if x < 0.0 && y <= 0.0 {
                    (2, -x, -y)
                } else if x >= 0.0 && y < 0.0 {
                    (3, -y, x)
                } else {
                    (0, 0.0, 0.0) // the centre itself (odd rows and columns)
                };
                let rho_m = u.hypot(v) * geometry.cell_m;
                if rho_m >= radius_m {
                    bin_of_cell.push(u32::MAX);
                    continue;
                }
                let ring = ((rho_m / radius_m * rings as f64) as usize).min(rings - 1);
                let within = if u > 0.0 {
                    ((v.atan2(u) / FRAC_PI_2 * per_quadrant as f64) as usize).min(per_quadrant - 1)
                } else {
                    0
                };
                let sector = q * per_quadrant + within;
                bin_of_cell.push((sector * rings + ring) as u32);
            }
        }
        Ok(Self {
            geometry,
            rings,
            sectors,
            bin_of_cell,
        })
    }

    /// The grid geometry the layout is for.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// The descriptor of a grid of this layout's geometry.
    ///
    /// Errors when the grid's geometry differs.
    pub fn describe(&self, grid: &EvidenceGrid) -> Result<ScanContext, LearnerError> {
        self.describe_around(grid, 0, 0)
    }

    /// The descriptor of a grid around a centre moved `d_row` rows down and `d_col` columns
    /// right of the grid centre (Scan Context++'s translated centres): bin of cell `(r, c)`
    /// takes grid cell `(r + d_row, c + d_col)`; cells beyond the grid are unknown (they add
    /// nothing). Offset `(0, 0)` is [`describe`](Self::describe).
    ///
    /// Errors when the grid's geometry differs.
    pub fn describe_around(
        &self,
        grid: &EvidenceGrid,
        d_row: i32,
        d_col: i32,
    ) -> Result<ScanContext, LearnerError> {
        check_same_geometry(grid.geometry(), &self.geometry)?;
        let (rows, cols) = (self.geometry.rows as i64, self.geometry.cols as i64);
        let mut columns = vec![0.0f64; self.rings * self.sectors];
        for (index, &bin) in self.bin_of_cell.iter().enumerate() {
            let r = (index / self.geometry.cols) as i64 + i64::from(d_row);
            let c = (index % self.geometry.cols) as i64 + i64::from(d_col);
            if bin != u32::MAX && (0..rows).contains(&r) && (0..cols).contains(&c) {
                let certainty = f64::from(grid.certainty(r as usize, c as usize)).max(0.0);
                let value = &mut columns[bin as usize];
                *value = value.max(certainty);
            }
        }
        Ok(ScanContext::from_columns(self.rings, self.sectors, columns))
    }
}

/// One case's polar descriptor, its column norms and its ring key.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanContext {
    rings: usize,
    sectors: usize,
    /// Sector-major: sector `s` holds rings `0..rings` at `s · rings ..`.
    columns: Vec<f64>,
    /// Squared norm of each sector column.
    norms_sq: Vec<f64>,
    /// Mean of each ring over the sectors.
    ring_key: Vec<f64>,
}

impl ScanContext {
    /// A descriptor from its values, sector-major (`columns[s · rings + ring]`), each ≥ 0.
    fn from_columns(rings: usize, sectors: usize, columns: Vec<f64>) -> Self {
        let norms_sq = columns
            .chunks_exact(rings)
            .map(|col| col.iter().map(|v| v * v).sum())
            .collect();
        let ring_key = (0..rings)
            .map(|ring| {
                (0..sectors).map(|s| columns[s * rings + ring]).sum::<f64>() / sectors as f64
            })
            .collect();
        Self {
            rings,
            sectors,
            columns,
            norms_sq,
            ring_key,
        }
    }

    /// Number of rings.
    pub fn rings(&self) -> usize {
        self.rings
    }

    /// Number of sectors.
    pub fn sectors(&self) -> usize {
        self.sectors
    }

    /// The value of bin (`ring`, `sector`).
    pub fn value(&self, ring: usize, sector: usize) -> f64 {
        self.columns[sector * self.rings + ring]
    }

    /// The ring key: each ring's mean over the sectors (the same at every rotation).
    pub fn ring_key(&self) -> &[f64] {
        &self.ring_key
    }

    /// This descriptor turned counter-clockwise by `turn` sectors: sector `j` of the result is
    /// sector `j − turn` of this one.
    pub fn rotated(&self, turn: usize) -> Self {
        let s = self.sectors;
        let mut columns = vec![0.0; self.columns.len()];
        for j in 0..s {
            let from = (j + s - turn % s) % s;
            columns[j * self.rings..(j + 1) * self.rings]
                .copy_from_slice(&self.columns[from * self.rings..(from + 1) * self.rings]);
        }
        Self::from_columns(self.rings, self.sectors, columns)
    }

    /// Squared Euclidean distance between the ring keys.
    pub fn ring_key_distance_sq(&self, stored: &ScanContext) -> f64 {
        self.ring_key
            .iter()
            .zip(&stored.ring_key)
            .map(|(a, b)| (a - b) * (a - b))
            .sum()
    }

    /// The distance at one shift: `1 −` the mean cosine similarity over engaged sector pairs
    /// (query sector `j` against stored sector `j − shift`); 1 when none is engaged.
    pub fn distance_at_shift(&self, stored: &ScanContext, shift: usize) -> f64 {
        let (s, rings) = (self.sectors, self.rings);
        let (mut sum, mut engaged) = (0.0, 0usize);
        for j in 0..s {
            let k = (j + s - shift % s) % s;
            let (nq, nc) = (self.norms_sq[j], stored.norms_sq[k]);
            if nq == 0.0 || nc == 0.0 {
                continue;
            }
            let q = &self.columns[j * rings..(j + 1) * rings];
            let c = &stored.columns[k * rings..(k + 1) * rings];
            let dot: f64 = q.iter().zip(c).map(|(a, b)| a * b).sum();
            // sqrt(n·n) is exactly n, so identical columns have similarity exactly 1.
            sum += dot / (nq * nc).sqrt();
            engaged += 1;
        }
        if engaged == 0 {
            1.0
        } else {
            1.0 - sum / engaged as f64
        }
    }

    /// The rotation-invariant distance `(distance, best shift)`: the smallest distance over all
    /// shifts, ties to the smallest shift.
    ///
    /// Errors when the descriptors differ in rings or sectors.
    pub fn distance(&self, stored: &ScanContext) -> Result<(f64, usize), LearnerError> {
        self.distance_within(stored, self.sectors / 2)
    }

    /// As [`distance`](Self::distance), over the shifts that turn by at most
    /// `max_turn_sectors` either way (`min(s, sectors − s) ≤ max_turn_sectors`).
    pub fn distance_within(
        &self,
        stored: &ScanContext,
        max_turn_sectors: usize,
    ) -> Result<(f64, usize), LearnerError> {
        if (self.rings, self.sectors) != (stored.rings, stored.sectors) {
            return Err(LearnerError::DescriptorMismatch(format!(
                "{} rings × {} sectors against {} × {}",
                self.rings, self.sectors, stored.rings, stored.sectors
            )));
        }
        let mut best = (f64::INFINITY, 0);
        for shift in 0..self.sectors {
            if shift.min(self.sectors - shift) > max_turn_sectors {
                continue;
            }
            let d = self.distance_at_shift(stored, shift);
            if d < best.0 {
                best = (d, shift);
            }
        }
        Ok(best)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_are_checked_by_field_name() {
        let ok = ScanContextParams::default();
        assert!(ok.validate().is_ok());
        let cases = [
            (ScanContextParams { rings: 0, ..ok }, "rings", "1 to 256"),
            (ScanContextParams { rings: 257, ..ok }, "rings", "1 to 256"),
            (
                ScanContextParams { sectors: 62, ..ok },
                "sectors",
                "multiple of 4",
            ),
            (
                ScanContextParams { sectors: 0, ..ok },
                "sectors",
                "4 to 720",
            ),
            (
                ScanContextParams {
                    max_radius_m: Some(-1.0),
                    ..ok
                },
                "max_radius_m",
                "0 < max_radius_m",
            ),
            (
                ScanContextParams {
                    candidates: Some(0),
                    ..ok
                },
                "candidates",
                "1 to 1000000",
            ),
            (
                ScanContextParams {
                    max_turn_sectors: Some(31),
                    ..ok
                },
                "max_turn_sectors",
                "0 to sectors / 2",
            ),
        ];
        for (params, key, allowed) in cases {
            let err = params.validate().unwrap_err().to_string();
            assert!(err.contains(key) && err.contains(allowed), "{err}");
        }
    }

    #[test]
    fn cells_fall_in_the_ring_and_sector_of_their_centre() {
        let geometry = GridGeometry {
            rows: 8,
            cols: 8,
            cell_m: 1.0,
        };
        let params = ScanContextParams {
            rings: 4,
            sectors: 8,
            max_radius_m: None,
            candidates: None,
            max_turn_sectors: None,
        };
        let layout = PolarLayout::new(&params, geometry).unwrap();
        let bin = |r: usize, c: usize| layout.bin_of_cell[r * 8 + c];
        // Cell (3, 4): centre (0.5, 0.5) m, 45°: sector 1 (45°–90°), ring 0 (ρ = 0.71 m).
        assert_eq!(bin(3, 4), 4);
        // Cell (3, 7): centre (3.5, 0.5), 8.1°, ρ = 3.54 m: sector 0, ring 3.
        assert_eq!(bin(3, 7), 3);
        // Cell (7, 0): centre (−3.5, −3.5), ρ = 4.95 m, outside the 4 m disc.
        assert_eq!(bin(7, 0), u32::MAX);
        // Cell (4, 3): centre (−0.5, −0.5), 225°: sector 5.
        assert_eq!(bin(4, 3), 5 * 4);
    }

    #[test]
    fn a_rotated_descriptor_has_distance_zero_at_its_turn() {
        let columns: Vec<f64> = (0..5 * 12)
            .map(|i| ((i * 7919) % 13) as f64 / 13.0)
            .collect();
        let sc = ScanContext::from_columns(5, 12, columns);
        for turn in 0..12 {
            let turned = sc.rotated(turn);
            assert_eq!(turned.value(2, (3 + turn) % 12), sc.value(2, 3));
            assert_eq!(turned.distance_at_shift(&sc, turn), 0.0);
            assert_eq!(turned.distance(&sc).unwrap(), (0.0, turn));
        }
        // Limited turns: the true turn 5 (= −7) is out of reach within ±4.
        let turned = sc.rotated(5);
        assert_eq!(turned.distance_within(&sc, 5).unwrap(), (0.0, 5));
        let (d, shift) = turned.distance_within(&sc, 4).unwrap();
        assert!(d > 0.0 && (shift <= 4 || shift >= 8), "{d} at {shift}");
        assert_eq!(sc.distance_within(&sc, 0).unwrap(), (0.0, 0));
        let other = ScanContext::from_columns(5, 8, vec![0.0; 40]);
        assert!(sc.distance(&other).is_err());
        // Nothing engaged: distance 1.
        assert_eq!(other.distance(&other).unwrap(), (1.0, 0));
    }
}
