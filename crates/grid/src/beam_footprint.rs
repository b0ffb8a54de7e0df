//! Which cells of a grid one beam covers, and the evidence the sensor model's rule (`beam.rs`)
//! adds to them: the sector's bounding box, cut row by row to the sector's chord
//! ([`SectorRows`]), with the rule evaluated a batch of cells at a time (`beam_batch.rs`) for
//! half-cones the batches' series cover and cell by cell otherwise. The tests hold both paths
//! equal to the rule evaluated over the whole grid.

use crate::beam::Beam;
use crate::beam_batch::{BATCH, Batch, Bounds, MAX_TAN_HALF, add_batch};
use crate::geometry::Point2;
use crate::grid_geometry::GridGeometry;
use crate::reading::SonarReading;
use crate::sensor_model::SensorModel;

/// Adds the log-odds evidence of one (checked) reading to `evidence`.
pub(crate) fn accumulate(
    model: &SensorModel,
    evidence: &mut [f32],
    geometry: &GridGeometry,
    centre: Point2,
    reading: &SonarReading,
) {
    if let Some((range, occupied_arc)) = model.beam_range(reading) {
        apply_beam(
            model,
            evidence,
            geometry,
            centre,
            reading,
            range,
            occupied_arc,
        );
    }
}

/// Cell-by-cell evidence of one beam of range `range` (with or without its occupied arc).
fn apply_beam(
    model: &SensorModel,
    evidence: &mut [f32],
    geometry: &GridGeometry,
    centre: Point2,
    reading: &SonarReading,
    range: f64,
    arc: bool,
) {
    let beam = Beam::new(model, reading, (range, arc));
    let reach = beam.reach;
    if reach <= 0.0 {
        return;
    }
    // Bounding box of the sector (origin, both edge rays, and the arc's extreme points
    // where an axis direction lies inside the cone), one cell of margin, clipped.
    let (lo, hi) = sector_bounds(
        reading.origin,
        reading.bearing_rad,
        reading.halfcone_rad,
        reach,
    );
    let (r_top, c_left) = geometry.fractional_index(centre, Point2::new(lo.x, hi.y));
    let (r_bottom, c_right) = geometry.fractional_index(centre, Point2::new(hi.x, lo.y));
    let clip = |v: f64, n: usize| (v.max(0.0) as usize).min(n);
    let row_lo = clip((r_top - 1.0).floor(), geometry.rows);
    let row_hi = clip((r_bottom + 1.0).ceil(), geometry.rows);
    let col_lo = clip((c_left - 1.0).floor(), geometry.cols);
    let col_hi = clip((c_right + 1.0).ceil(), geometry.cols);
    let sector = SectorRows::new(geometry, centre, reading, reach);
    let cols_of_row = |row| {
        let (lo, hi) = sector.cols(row);
        lo.max(col_lo)..hi.min(col_hi)
    };
    let cells = (row_lo..row_hi, cols_of_row);
    if reading.halfcone_rad.tan() <= MAX_TAN_HALF {
        batched_beam_cells(&beam, evidence, geometry, centre, reading, cells);
    } else {
        beam_cells(&beam, evidence, geometry, centre, reading, cells);
    }
}

/// Calls `f(index, dx, dy)` for every cell of `rows`, each row's columns given by `cols_of_row`,
/// with the offset `(dx, dy)` of its centre from the reading's origin.
fn for_each_cell(
    geometry: &GridGeometry,
    centre: Point2,
    reading: &SonarReading,
    (rows, cols_of_row): (
        std::ops::Range<usize>,
        impl Fn(usize) -> std::ops::Range<usize>,
    ),
    mut f: impl FnMut(usize, f64, f64),
) {
    let (ox, oy) = (reading.origin.x, reading.origin.y);
    for row in rows {
        for col in cols_of_row(row) {
            let p = geometry.cell_centre(centre, row, col);
            f(row * geometry.cols + col, p.x - ox, p.y - oy);
        }
    }
}

/// The evidence of one beam over the cells of `rows`, each row's columns given by
/// `cols_of_row` (cells outside the beam get none), by the exact rule ([`Beam::cell`]).
/// [`apply_beam`] passes the sector's bounding box rows with each row's columns cut
/// to the sector (plus a margin); the reference in the tests passes the whole grid and must get
/// the same result.
fn beam_cells(
    beam: &Beam,
    evidence: &mut [f32],
    geometry: &GridGeometry,
    centre: Point2,
    reading: &SonarReading,
    cells: (
        std::ops::Range<usize>,
        impl Fn(usize) -> std::ops::Range<usize>,
    ),
) {
    for_each_cell(geometry, centre, reading, cells, |i, dx, dy| {
        if let Some(v) = beam.cell(dx, dy) {
            evidence[i] += v;
        }
    });
}

/// [`beam_cells`] with the rule evaluated a batch of cells at a time (`beam_batch.rs`), bit for
/// bit the same evidence.
fn batched_beam_cells(
    beam: &Beam,
    evidence: &mut [f32],
    geometry: &GridGeometry,
    centre: Point2,
    reading: &SonarReading,
    cells: (
        std::ops::Range<usize>,
        impl Fn(usize) -> std::ops::Range<usize>,
    ),
) {
    let bounds = Bounds::of(beam);
    let mut batch = Batch::default();
    for_each_cell(geometry, centre, reading, cells, |i, dx, dy| {
        batch.push(i, dx, dy);
        if batch.len == BATCH {
            add_batch(beam, &bounds, &batch, evidence);
            batch.len = 0;
        }
    });
    add_batch(beam, &bounds, &batch, evidence);
}

/// Per grid row, the columns whose cell centres can lie in a beam's sector: the chord of the
/// row's centre line through the sector (which is convex for a half-cone below 90°: a disk cut by
/// two half-planes through the origin), widened by a margin far above any rounding of the
/// per-cell test (`1e-7·(1 + reach)` metres, against errors near `1e-15·reach`) and by one column
/// each side, so that no cell that the per-cell test accepts is left out.
struct SectorRows {
    /// Origin, in metres.
    ox: f64,
    oy: f64,
    /// Unit vectors of the sector's two edges (bearing ∓ half-cone).
    edge_lo: (f64, f64),
    edge_hi: (f64, f64),
    /// Reach plus margin, metres.
    radius: f64,
    /// Margin, metres.
    margin: f64,
    /// Cell-centre coordinates: column `c` is at `x0 + c·cell_m`, row `r` at `y0 − r·cell_m`.
    x0: f64,
    cell_m: f64,
    cols: usize,
    centre: Point2,
    geometry: GridGeometry,
}

impl SectorRows {
    fn new(geometry: &GridGeometry, centre: Point2, reading: &SonarReading, reach: f64) -> Self {
        let (lo, hi) = (
            reading.bearing_rad - reading.halfcone_rad,
            reading.bearing_rad + reading.halfcone_rad,
        );
        let margin = 1e-7 * (1.0 + reach);
        Self {
            ox: reading.origin.x,
            oy: reading.origin.y,
            edge_lo: (lo.cos(), lo.sin()),
            edge_hi: (hi.cos(), hi.sin()),
            radius: reach + margin,
            margin,
            x0: centre.x + (0.5 - geometry.cols as f64 / 2.0) * geometry.cell_m,
            cell_m: geometry.cell_m,
            cols: geometry.cols,
            centre,
            geometry: *geometry,
        }
    }

    /// Columns `[lo, hi)` of `row` that may hold sector cells (empty when `lo ≥ hi`).
    fn cols(&self, row: usize) -> (usize, usize) {
        let v = self.geometry.cell_centre(self.centre, row, 0).y - self.oy;
        let chord_sq = self.radius * self.radius - v * v;
        if chord_sq < 0.0 {
            return (0, 0);
        }
        let chord = chord_sq.sqrt();
        let (mut u_lo, mut u_hi) = (-chord, chord);
        // Inside the lower edge: cross(edge_lo, p) ≥ −margin; inside the upper edge:
        // cross(p, edge_hi) ≥ −margin; each is `alpha·u + beta ≥ 0` along the row.
        for (alpha, beta) in [
            (-self.edge_lo.1, self.margin + self.edge_lo.0 * v),
            (self.edge_hi.1, self.margin - self.edge_hi.0 * v),
        ] {
            if alpha > 0.0 {
                u_lo = u_lo.max(-beta / alpha);
            } else if alpha < 0.0 {
                u_hi = u_hi.min(-beta / alpha);
            } else if beta < 0.0 {
                return (0, 0);
            }
        }
        if u_lo > u_hi {
            return (0, 0);
        }
        let to_col = |u: f64| (self.ox + u - self.x0) / self.cell_m;
        let clip = |c: f64| (c.max(0.0) as usize).min(self.cols);
        (clip(to_col(u_lo).floor()), clip(to_col(u_hi).floor() + 1.0))
    }
}

/// Axis-aligned bounds (min, max) of the circular sector of radius `reach` around `origin`
/// spanning `bearing ± half`.
fn sector_bounds(origin: Point2, bearing: f64, half: f64, reach: f64) -> (Point2, Point2) {
    let mut lo = origin;
    let mut hi = origin;
    let mut include = |a: f64| {
        let p = Point2::new(origin.x + reach * a.cos(), origin.y + reach * a.sin());
        lo = Point2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point2::new(hi.x.max(p.x), hi.y.max(p.y));
    };
    include(bearing - half);
    include(bearing + half);
    for k in 0..4 {
        let axis = k as f64 * std::f64::consts::FRAC_PI_2;
        let off = (axis - bearing + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        if off.abs() <= half {
            include(axis);
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensor_model::NoEchoPolicy;
    use proptest::prelude::*;

    /// The obviously-right slow path: one beam evaluated over every cell of the grid.
    fn reference_evidence(
        model: &SensorModel,
        geometry: &GridGeometry,
        centre: Point2,
        reading: &SonarReading,
    ) -> Vec<f32> {
        let mut evidence = vec![0.0; geometry.cells()];
        let Some(range) = model.beam_range(reading) else {
            return evidence;
        };
        let beam = Beam::new(model, reading, range);
        let whole = (0..geometry.rows, |_| 0..geometry.cols);
        beam_cells(&beam, &mut evidence, geometry, centre, reading, whole);
        evidence
    }

    /// The fast path of [`SensorModel::fuse`] for one reading.
    fn bounded_evidence(
        model: &SensorModel,
        geometry: &GridGeometry,
        centre: Point2,
        reading: &SonarReading,
    ) -> Vec<f32> {
        let mut evidence = vec![0.0; geometry.cells()];
        accumulate(model, &mut evidence, geometry, centre, reading);
        evidence
    }

    /// A reading of the tests: origin, bearing, half-cone in degrees, range, maximum range 6.477 m.
    fn reading(origin: (f64, f64), bearing: f64, halfcone_deg: f64, range: f64) -> SonarReading {
        SonarReading {
            origin: Point2::new(origin.0, origin.1),
            bearing_rad: bearing,
            range_m: range,
            halfcone_rad: halfcone_deg.to_radians(),
            max_range_m: 6.477,
        }
    }

    /// Whether the sensor model's path gives the whole-grid reference's evidence.
    fn fast_equals_reference(
        model: &SensorModel,
        geometry: &GridGeometry,
        centre: Point2,
        reading: &SonarReading,
    ) -> bool {
        bounded_evidence(model, geometry, centre, reading)
            == reference_evidence(model, geometry, centre, reading)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// The sector bounding box never cuts off a cell that the beam touches.
        #[test]
        fn bounded_beam_equals_whole_grid_reference(
            ox in -6.0f64..6.0, oy in -6.0f64..6.0,
            bearing in -7.0f64..7.0,
            halfcone_deg in 1.0f64..89.9,
            range in 0.0f64..8.0,
            cell_m in 0.05f64..0.4,
            rows in 1usize..80, cols in 1usize..80,
            clear in proptest::option::of(0.5f64..5.0),
        ) {
            let geometry = GridGeometry { rows, cols, cell_m };
            let model = SensorModel {
                no_echo: clear.map_or(NoEchoPolicy::Ignore, |range_m| NoEchoPolicy::ClearTo { range_m }),
                ..SensorModel::default()
            };
            let reading = reading((ox, oy), bearing, halfcone_deg, range.min(6.477));
            prop_assert!(fast_equals_reference(&model, &geometry, Point2::new(0.3, -0.2), &reading));
        }

        /// The batched path (half-cones up to 14°) under any sensor model: every decision of
        /// the exact rule, however near its edge, and every logarithm come out bit for bit.
        #[test]
        fn batched_beam_equals_reference_under_any_model(
            ox in -4.8f64..4.8, oy in -4.8f64..4.8,
            bearing in -7.0f64..7.0,
            halfcone_deg in 0.5f64..14.0,
            range in 0.0f64..6.477,
            k_empty in 0.01f64..0.49, k_occupied in 0.01f64..0.49,
            eps in 0.005f64..0.6, r_min in 0.0f64..1.0,
            cell_m in 0.03f64..0.2,
            clear in proptest::option::of(0.2f64..5.0),
        ) {
            let geometry = GridGeometry { rows: 64, cols: 64, cell_m };
            // With `clear`, a reading without echo that clears its beam (no occupied arc).
            let model = SensorModel {
                k_empty,
                k_occupied,
                range_uncertainty_m: eps,
                min_range_m: r_min,
                no_echo: clear.map_or(NoEchoPolicy::Ignore, |range_m| NoEchoPolicy::ClearTo { range_m }),
            };
            let range = if clear.is_some() { 6.477 } else { range };
            let reading = reading((ox, oy), bearing, halfcone_deg, range);
            prop_assert!(fast_equals_reference(&model, &geometry, Point2::new(0.1, 0.05), &reading));
        }

        /// The same at the studies' geometry, with beams from inside the grid that cover many
        /// cells (every sector row's chord cut is exercised).
        #[test]
        fn bounded_beam_equals_reference_at_the_default_geometry(
            ox in -4.8f64..4.8, oy in -4.8f64..4.8,
            bearing in -7.0f64..7.0,
            halfcone_deg in prop_oneof![Just(12.5f64), 1.0f64..89.9],
            range in 0.0f64..6.477,
        ) {
            let geometry = GridGeometry::default();
            let model = SensorModel::default();
            let reading = reading((ox, oy), bearing, halfcone_deg, range);
            prop_assert!(fast_equals_reference(&model, &geometry, Point2::new(0.1, 0.05), &reading));
        }
    }
}
