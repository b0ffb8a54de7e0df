//! What an environment map draws beyond walls and furniture when the environment is large or
//! comes from an occupancy map: the map's solid pixels under the walls traced from them, the
//! plot size that keeps metres square for any extent, place names wrapped without losing their
//! hyphens, and a label point inside a non-convex place.

use super::canvas::{MetricChart, msg, text};
use placelearn_grid::Point2;
use placelearn_sim::{Occupancy, OccupancyMap, UnknownCells};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Fill of occupied pixels.
const OCCUPIED: RGBColor = RGBColor(150, 150, 150);
/// Fill of unknown pixels counted solid.
const UNKNOWN_SOLID: RGBColor = RGBColor(222, 222, 222);
/// Fill of unknown pixels counted free.
const UNKNOWN_FREE: RGBColor = RGBColor(240, 240, 240);

/// The fill of a pixel holding `o` under `unknown`; `None` for free space (left white).
fn fill(o: Occupancy, unknown: UnknownCells) -> Option<RGBColor> {
    match o {
        Occupancy::Free => None,
        Occupancy::Occupied => Some(OCCUPIED),
        Occupancy::Unknown if unknown.is_solid(o) => Some(UNKNOWN_SOLID),
        Occupancy::Unknown => Some(UNKNOWN_FREE),
    }
}

/// Draws the pixels of `map` that are not free, occupied darker than unknown, as one
/// quadrilateral per run of equal pixels along a row (the map may be rotated by its origin's
/// yaw).
pub(crate) fn draw_map_pixels<'a, DB: DrawingBackend + 'a>(
    chart: &mut MetricChart<'a, DB>,
    map: &OccupancyMap,
    unknown: UnknownCells,
) -> Result<(), String> {
    let mut runs = Vec::new();
    for row in 0..map.height() {
        let mut col = 0;
        while col < map.width() {
            let f = fill(map.cell(col, row), unknown);
            let mut end = col + 1;
            while end < map.width() && fill(map.cell(end, row), unknown) == f {
                end += 1;
            }
            if let Some(colour) = f {
                let corner = |u: usize, v: usize| {
                    let p = map.image_to_world(u as f64, v as f64);
                    (p.x, p.y)
                };
                let quad = vec![
                    corner(col, row),
                    corner(end, row),
                    corner(end, row + 1),
                    corner(col, row + 1),
                ];
                runs.push(Polygon::new(quad, colour.filled()));
            }
            col = end;
        }
    }
    chart.draw_series(runs).map_err(msg)?;
    Ok(())
}

/// Pixels per metre of an environment map of `span_m` (width, height) whose plot would be
/// `default_plot_w` pixels wide: that width's scale, raised for a wide environment to
/// `min_px_per_m` as long as the plot stays within `max_plot_w`, then lowered so that the plot
/// is at most `max_plot_h` high. Metres stay square whatever the extent.
pub(crate) fn px_per_m(
    span_m: (f64, f64),
    default_plot_w: f64,
    (min_px_per_m, max_plot_w, max_plot_h): (f64, f64, f64),
) -> f64 {
    let fitted = default_plot_w / span_m.0;
    let raised = fitted.max(min_px_per_m.min(max_plot_w / span_m.0));
    raised.min(max_plot_h / span_m.1)
}

/// Splits a place name into lines of at most `max_px` pixels at `size`, breaking at spaces and
/// after hyphens; the hyphens stay, so the lines read as the name (`room-12` may become
/// `room-` and `12`, never `room 12`).
pub(crate) fn wrap_name<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    name: &str,
    size: f64,
    max_px: u32,
) -> Vec<String> {
    let style = text(size);
    let width = |s: &str| area.estimate_text_size(s, &style).map_or(0, |(w, _)| w);
    let mut lines: Vec<String> = Vec::new();
    for (w, word) in name.split_whitespace().enumerate() {
        for (p, piece) in word.split_inclusive('-').enumerate() {
            let joiner = if p == 0 && w > 0 { " " } else { "" };
            match lines.last_mut() {
                Some(last) if width(&format!("{last}{joiner}{piece}")) <= max_px => {
                    last.push_str(joiner);
                    last.push_str(piece);
                }
                _ => lines.push(piece.to_string()),
            }
        }
    }
    lines
}

/// Distance from `p` to the nearest edge of the closed polygon `vertices`.
fn edge_distance(vertices: &[Point2], p: Point2) -> f64 {
    let n = vertices.len();
    (0..n)
        .map(|i| {
            let (a, b) = (vertices[i], vertices[(i + 1) % n]);
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let len2 = dx * dx + dy * dy;
            let t = if len2 > 0.0 {
                (((p.x - a.x) * dx + (p.y - a.y) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p.x - a.x - t * dx).hypot(p.y - a.y - t * dy)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Where a place's name goes: the centre of its bounds when that lies inside the place
/// (`contains`), else the point of a 32 × 32 lattice over the bounds that is inside and farthest
/// from the outline (a corridor ring's name lands in the corridor, not in its courtyard).
pub(crate) fn label_anchor(
    vertices: &[Point2],
    (min, max): (Point2, Point2),
    contains: impl Fn(Point2) -> bool,
) -> Point2 {
    let centre = Point2::new((min.x + max.x) / 2.0, (min.y + max.y) / 2.0);
    if contains(centre) {
        return centre;
    }
    const STEPS: usize = 32;
    let mut best: Option<(f64, Point2)> = None;
    for i in 0..STEPS {
        for j in 0..STEPS {
            let p = Point2::new(
                min.x + (max.x - min.x) * (i as f64 + 0.5) / STEPS as f64,
                min.y + (max.y - min.y) * (j as f64 + 0.5) / STEPS as f64,
            );
            if contains(p) {
                let d = edge_distance(vertices, p);
                if best.is_none_or(|(bd, _)| d > bd) {
                    best = Some((d, p));
                }
            }
        }
    }
    best.map_or(centre, |(_, p)| p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_keeps_small_environments_and_bounds_large_ones() {
        let limits = (24.0, 1600.0, 6000.0);
        // The office (16.8 m wide) keeps the default width's scale.
        assert_eq!(px_per_m((16.8, 12.8), 808.0, limits), 808.0 / 16.8);
        // A 58 m map is drawn at 24 px/m (1392 px wide) rather than 14.
        assert_eq!(px_per_m((58.0, 52.0), 808.0, limits), 24.0);
        // A very wide one at the widest plot allowed.
        assert_eq!(px_per_m((200.0, 10.0), 808.0, limits), 8.0);
        // A tall one (a 500-room building) within the height limit, square metres kept.
        assert_eq!(px_per_m((55.0, 300.0), 808.0, limits), 20.0);
    }

    #[test]
    fn anchor_of_a_ring_lies_in_the_ring() {
        // A square ring 10 m across with a 6 m hole, as one polygon with a slit.
        let v = [
            (0.0, 0.0),
            (10.0, 0.0),
            (10.0, 10.0),
            (0.0, 10.0),
            (0.0, 5.0),
            (2.0, 5.0),
            (2.0, 8.0),
            (8.0, 8.0),
            (8.0, 2.0),
            (2.0, 2.0),
            (2.0, 5.0),
            (0.0, 5.0),
        ];
        let v: Vec<Point2> = v.iter().map(|&(x, y)| Point2::new(x, y)).collect();
        let polygon = placelearn_sim::Polygon::new(v.clone());
        let a = label_anchor(&v, polygon.bounds(), |p| polygon.contains(p));
        assert!(polygon.contains(a), "{a:?}");
        assert!(
            !(2.0..8.0).contains(&a.x) || !(2.0..8.0).contains(&a.y),
            "{a:?}"
        );
        // A convex place keeps its centre.
        let square =
            placelearn_sim::Polygon::rectangle(Point2::new(1.0, 1.0), Point2::new(3.0, 2.0));
        let c = label_anchor(square.vertices(), square.bounds(), |p| square.contains(p));
        assert_eq!((c.x, c.y), (2.0, 1.5));
    }
}
