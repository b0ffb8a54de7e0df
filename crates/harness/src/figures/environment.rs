//! Maps of an environment (Figure 1): walls, furniture, place regions with their names, and
//! optionally robot poses with their sonar cones, in metres with equal aspect ratio.

use super::canvas::{Figure, centred, colour, msg, text, title_band, write_figure};
use super::layout_layer::draw_layout;
use super::map_layers::{draw_map_pixels, label_anchor, px_per_m, wrap_name};
use crate::error::Result;
use crate::figures::map_layout::MapLayout;
use placelearn_grid::Point2;
use placelearn_sim::{Environment, RobotSpec};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Width of an environment map in pixels for an environment up to about 34 m wide (the office);
/// the height follows from the aspect ratio.
const MAP_WIDTH: u32 = 900;
/// A wider environment (a building, a real map) is drawn at this scale at least, pixels per
/// metre, so that the names of 3 m rooms fit...
const MIN_PX_PER_M: f64 = 24.0;
/// ...as long as the plot is at most this wide, pixels.
const MAX_PLOT_W: f64 = 1600.0;
/// The plot is at most this high, pixels; a taller environment is drawn narrower (metres stay
/// square).
const MAX_PLOT_H: f64 = 6000.0;
/// Pixels around the plot: title band, margins, axis label areas.
const TITLE_H: u32 = 40;
/// Extra band under the title for each line of notes (grey places, a learned map's legend).
const NOTE_H: u32 = 18;
const MARGIN_TOP: u32 = 8;
const MARGIN_BOTTOM: u32 = 8;
const MARGIN_LEFT: u32 = 10;
const MARGIN_RIGHT: u32 = 24;
const X_LABEL_H: u32 = 48;
const Y_LABEL_W: u32 = 58;
/// Metres of empty space drawn around the environment's bounds.
const PAD_M: f64 = 0.4;

/// Sonar cones to draw from each pose: half-angle (rad), maximum range (m), sensors on the ring.
pub(crate) type Cones = (f64, f64, usize);

/// An environment map.
pub(crate) struct EnvironmentMap<'a> {
    env: &'a Environment,
    poses: &'a [(Point2, f64)],
    cones: Option<Cones>,
    title: String,
    /// Places drawn in colour (the ones the studies use); empty = every place.
    studied: Vec<String>,
    /// Lines under the title saying what the marks mean.
    notes: Vec<String>,
    /// A learned map drawn over everything else.
    layout: Option<&'a MapLayout>,
    /// World rectangle drawn: (min, max).
    view: (Point2, Point2),
    size: (u32, u32),
}

impl<'a> EnvironmentMap<'a> {
    /// A map of `env` titled `title`, sized for equal aspect ratio.
    pub fn new(
        env: &'a Environment,
        poses: &'a [(Point2, f64)],
        cones: Option<Cones>,
        title: String,
        studied: Vec<String>,
    ) -> Self {
        let (lo, hi) = env.bounds();
        let (lo, hi) = if lo.x.is_finite() && hi.x > lo.x && hi.y > lo.y {
            (lo, hi)
        } else {
            (Point2::new(0.0, 0.0), Point2::new(1.0, 1.0))
        };
        let view = (
            Point2::new(lo.x - PAD_M, lo.y - PAD_M),
            Point2::new(hi.x + PAD_M, hi.y + PAD_M),
        );
        let fixed_w = MARGIN_LEFT + MARGIN_RIGHT + Y_LABEL_W;
        let span = (view.1.x - view.0.x, view.1.y - view.0.y);
        let scale = px_per_m(
            span,
            f64::from(MAP_WIDTH - fixed_w),
            (MIN_PX_PER_M, MAX_PLOT_W, MAX_PLOT_H),
        );
        let plot_w = (span.0 * scale).round().max(50.0) as u32;
        let plot_h = (span.1 * scale).round().max(50.0) as u32;
        let greyed = !studied.is_empty() && env.places().iter().any(|p| !studied.contains(&p.name));
        let notes: Vec<String> = greyed
            .then(|| "coloured: the places the studies use; grey: other places".to_string())
            .into_iter()
            .collect();
        let height =
            TITLE_H + NOTE_H * notes.len() as u32 + MARGIN_TOP + plot_h + X_LABEL_H + MARGIN_BOTTOM;
        Self {
            env,
            poses,
            cones,
            title,
            studied,
            notes,
            layout: None,
            view,
            size: (plot_w + fixed_w, height),
        }
    }

    /// The same map with `layout` drawn over it and `legend` (one note per line) under the
    /// title.
    pub fn with_layout(mut self, layout: &'a MapLayout, legend: Vec<String>) -> Self {
        self.size.1 += NOTE_H * legend.len() as u32;
        self.notes.extend(legend);
        self.layout = Some(layout);
        self
    }
}

/// World points of a sonar cone from `origin` along `bearing`: each edge ray of the fan goes out
/// to its first surface (or `range`), so the cone never crosses a wall.
fn cone(env: &Environment, origin: Point2, bearing: f64, half: f64, range: f64) -> Vec<(f64, f64)> {
    let steps = 12;
    let mut pts = vec![(origin.x, origin.y)];
    for s in 0..=steps {
        let a = bearing - half + 2.0 * half * s as f64 / steps as f64;
        let reach = env
            .cast_ray(origin, a, range)
            .map_or(range, |h| h.distance_m);
        pts.push((origin.x + reach * a.cos(), origin.y + reach * a.sin()));
    }
    pts
}

impl Figure for EnvironmentMap<'_> {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(msg)?;
        let mut area = title_band(root, &self.title, TITLE_H, 19.0)?;
        for line in &self.notes {
            let (note, rest) = area.split_vertically(NOTE_H);
            let mut style = centred(13.0);
            style.color = RGBColor(100, 100, 100).to_backend_color();
            let w = note.dim_in_pixel().0 as i32;
            note.draw_text(line, &style, (w / 2, NOTE_H as i32 / 2))
                .map_err(msg)?;
            area = rest;
        }
        let (lo, hi) = self.view;
        let mut chart = ChartBuilder::on(&area)
            .margin_top(MARGIN_TOP)
            .margin_bottom(MARGIN_BOTTOM)
            .margin_left(MARGIN_LEFT)
            .margin_right(MARGIN_RIGHT)
            .x_label_area_size(X_LABEL_H)
            .y_label_area_size(Y_LABEL_W)
            .build_cartesian_2d(lo.x..hi.x, lo.y..hi.y)
            .map_err(msg)?;
        let metres = |v: &f64| format!("{v:.0}");
        chart
            .configure_mesh()
            .disable_mesh()
            .axis_style(BLACK.stroke_width(1))
            .x_labels(((hi.x - lo.x) as usize / 2).clamp(3, 20))
            .y_labels(((hi.y - lo.y) as usize / 2).clamp(3, 20))
            .x_label_formatter(&metres)
            .y_label_formatter(&metres)
            .label_style(text(13.0))
            .axis_desc_style(text(15.0))
            .x_desc("x (m)")
            .y_desc("y (m)")
            .draw()
            .map_err(msg)?;
        let px_per_m = {
            let a = chart.backend_coord(&(0.0, 0.0));
            let b = chart.backend_coord(&(1.0, 0.0));
            (b.0 - a.0).abs().max(1) as f64
        };
        // The pixels of the map the walls were traced from, underneath everything else.
        if let Some((map, unknown)) = self.env.occupancy_map() {
            draw_map_pixels(&mut chart, map, unknown)?;
        }
        // Then place regions; places no study uses in grey.
        let mut hue = 0;
        let mut tints = Vec::new();
        for place in self.env.places() {
            let studied = self.studied.is_empty() || self.studied.contains(&place.name);
            let (fill, line, ink) = if studied {
                hue += 1;
                let c = colour(hue - 1);
                (c.mix(0.16), c.to_rgba(), BLACK.to_rgba())
            } else {
                let g = RGBColor(150, 150, 150);
                (g.mix(0.08), g.to_rgba(), RGBColor(120, 120, 120).to_rgba())
            };
            tints.push(ink);
            draw_outlined(
                &mut chart,
                place.region.vertices(),
                fill.filled(),
                line.stroke_width(1),
            )?;
        }
        for o in self.env.obstacles() {
            draw_outlined(
                &mut chart,
                o.polygon.vertices(),
                RGBColor(175, 175, 175).filled(),
                RGBColor(90, 90, 90).stroke_width(1),
            )?;
        }
        // Walls traced from a map's pixels are drawn thinner: the pixels show beneath them.
        let wall_px = if self.env.occupancy_map().is_some() {
            2
        } else {
            4
        };
        chart
            .draw_series(self.env.walls().iter().map(|(a, b)| {
                PathElement::new(vec![(a.x, a.y), (b.x, b.y)], BLACK.stroke_width(wall_px))
            }))
            .map_err(msg)?;
        let plot = chart.plotting_area().strip_coord_spec();
        // Obstacle boxes, inflated a little: labels go where they do not cover furniture.
        let furniture: Vec<(Point2, Point2)> = self
            .env
            .obstacles()
            .iter()
            .map(|o| o.polygon.bounds())
            .map(|(a, b)| {
                let d = 0.08;
                (Point2::new(a.x - d, a.y - d), Point2::new(b.x + d, b.y + d))
            })
            .collect();
        let mut labels = Vec::new();
        let mut label = |name: &str,
                         (min, max): (Point2, Point2),
                         anchor: Point2,
                         size: f64,
                         ink: RGBAColor,
                         avoid: bool| {
            let width_px = ((max.x - min.x) * px_per_m) as u32;
            let lines = wrap_name(&plot, name, size, width_px.saturating_sub(6).max(20));
            let mut style = centred(size);
            style.color = ink.to_backend_color();
            let widest = lines
                .iter()
                .filter_map(|l| plot.estimate_text_size(l, &style).ok())
                .map(|(w, _)| w)
                .max()
                .unwrap_or(0);
            let step = (size * 1.15) as i32;
            let (half_w, half_h) = (
                widest as f64 / px_per_m / 2.0,
                step as f64 * lines.len() as f64 / px_per_m / 2.0,
            );
            let (cx, cy) = (anchor.x, anchor.y);
            let free = |y: f64| {
                !furniture.iter().any(|(a, b)| {
                    cx - half_w < b.x && cx + half_w > a.x && y - half_h < b.y && y + half_h > a.y
                })
            };
            // Centre first, then alternately above and below in 0.2 m steps, inside the region.
            let room = ((max.y - min.y) / 2.0 - half_h).max(0.0);
            let steps = (room / 0.2) as i32;
            let y = (0..=2 * steps)
                .map(|k| cy + 0.2 * f64::from((k + 1) / 2) * if k % 2 == 1 { 1.0 } else { -1.0 })
                .find(|&y| !avoid || free(y))
                .unwrap_or(cy);
            let top = -step * (lines.len() as i32 - 1) / 2;
            for (k, l) in lines.into_iter().enumerate() {
                labels.push(
                    EmptyElement::at((cx, y))
                        + Text::new(l, (0, top + step * k as i32), style.clone()),
                );
            }
        };
        for (place, &ink) in self.env.places().iter().zip(&tints) {
            let region = &place.region;
            let bounds = region.bounds();
            let anchor = label_anchor(region.vertices(), bounds, |p| region.contains(p));
            label(&place.name, bounds, anchor, 14.0, ink, true);
        }
        for o in self.env.obstacles() {
            if o.name.contains("octagonal") {
                let (min, max) = o.polygon.bounds();
                let centre = Point2::new((min.x + max.x) / 2.0, (min.y + max.y) / 2.0);
                label(&o.name, (min, max), centre, 13.0, BLACK.to_rgba(), false);
            }
        }
        chart.draw_series(labels).map_err(msg)?;
        let robot = RobotSpec::nomad_200();
        if let Some((half, range, count)) = self.cones {
            let count = count.max(1);
            for &(p, heading) in self.poses {
                for i in 0..count {
                    let bearing = heading + i as f64 * std::f64::consts::TAU / count as f64;
                    let origin = Point2::new(
                        p.x + robot.ring_radius_m * bearing.cos(),
                        p.y + robot.ring_radius_m * bearing.sin(),
                    );
                    let pts = cone(self.env, origin, bearing, half, range);
                    let orange = RGBColor(255, 127, 14);
                    chart
                        .draw_series(std::iter::once(Polygon::new(
                            pts.clone(),
                            orange.mix(0.12).filled(),
                        )))
                        .map_err(msg)?;
                    let mut outline = pts;
                    outline.push((origin.x, origin.y));
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            outline,
                            orange.mix(0.7).stroke_width(1),
                        )))
                        .map_err(msg)?;
                }
            }
        }
        let r_px = (robot.radius_m * px_per_m).round().max(3.0) as i32;
        let red = RGBColor(200, 0, 0);
        for &(p, heading) in self.poses {
            let tip = (
                p.x + 1.6 * robot.radius_m * heading.cos(),
                p.y + 1.6 * robot.radius_m * heading.sin(),
            );
            chart
                .draw_series([EmptyElement::at((p.x, p.y))
                    + Circle::new((0, 0), r_px, red.mix(0.35).filled())
                    + Circle::new((0, 0), r_px, red.stroke_width(2))])
                .map_err(msg)?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(p.x, p.y), tip],
                    red.stroke_width(3),
                )))
                .map_err(msg)?;
        }
        if let Some(layout) = self.layout {
            draw_layout(&mut chart, layout)?;
        }
        Ok(())
    }
}

/// Draws `env` to `path` (PNG or SVG by extension): walls, furniture, place regions with their
/// names; each pose in `poses` (position, heading in radians counter-clockwise from +x) as a
/// robot disc with a heading tick; and with `cones = Some((halfcone_rad, max_range_m,
/// sonar_count))` the sonar cones of a ring scan from each pose, each out to its first echo.
pub fn render_environment(
    env: &Environment,
    poses: &[(Point2, f64)],
    cones: Option<(f64, f64, usize)>,
    path: &Path,
) -> Result<()> {
    let title = format!("Environment \"{}\"", env.name());
    write_figure(
        &EnvironmentMap::new(env, poses, cones, title, Vec::new()),
        path,
    )
}

/// Draws Figure 1, the office environment with its places, as `fig1.png` and `fig1.svg` in
/// `out_dir`. The places in `studied` are coloured, the others grey; empty colours them all.
pub fn draw_office(env: &Environment, studied: &[String], out_dir: &Path) -> Result<()> {
    let map = EnvironmentMap::new(
        env,
        &[],
        None,
        "Figure 1: the simulated office environment and its places".into(),
        studied.to_vec(),
    );
    write_figure(&map, &out_dir.join("fig1.png"))?;
    write_figure(&map, &out_dir.join("fig1.svg"))
}

/// Draws a filled polygon with its closed outline.
fn draw_outlined<'a, DB: DrawingBackend + 'a>(
    chart: &mut super::canvas::MetricChart<'a, DB>,
    vertices: &[Point2],
    fill: ShapeStyle,
    stroke: ShapeStyle,
) -> std::result::Result<(), String> {
    let pts: Vec<(f64, f64)> = vertices.iter().map(|p| (p.x, p.y)).collect();
    chart
        .draw_series(std::iter::once(Polygon::new(pts.clone(), fill)))
        .map_err(msg)?;
    let mut outline = pts.clone();
    outline.extend(pts.first().copied());
    chart
        .draw_series(std::iter::once(PathElement::new(outline, stroke)))
        .map_err(msg)?;
    Ok(())
}
