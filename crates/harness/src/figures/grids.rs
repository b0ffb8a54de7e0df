//! Evidence-grid pictures: a plain cell image of one grid, and Figure 2 (a grid from the upper
//! left room beside one from the lower left room, in world metres, with the robot marked),
//! plus PGM and ROS map_server exports of the two grids.

use super::canvas::{Figure, centred, msg, plot_error, text, title_band, write_figure};
use crate::error::Result;
use crate::files::atomic::write_atomic;
use crate::simulate::dataset::{Dataset, LabelledGrid};
use placelearn_grid::EvidenceGrid;
use placelearn_grid::export::{grey_image, map_server_yaml, to_pgm};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// A grid drawn as an image, `scale` pixels per cell, row 0 (north) at the top.
struct GridImage<'a> {
    grid: &'a EvidenceGrid,
    scale: u32,
}

impl Figure for GridImage<'_> {
    fn size(&self) -> (u32, u32) {
        (
            self.grid.cols() as u32 * self.scale,
            self.grid.rows() as u32 * self.scale,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let cols = self.grid.cols();
        let s = self.scale as i32;
        for (i, &g) in grey_image(self.grid).iter().enumerate() {
            let (r, c) = ((i / cols) as i32, (i % cols) as i32);
            root.draw(&Rectangle::new(
                [(c * s, r * s), ((c + 1) * s, (r + 1) * s)],
                RGBColor(g, g, g).filled(),
            ))
            .map_err(msg)?;
        }
        Ok(())
    }
}

/// Writes `grid` as an image (PNG, or SVG by extension) of `scale_px` × `scale_px` pixels per
/// cell, dark for occupied as [`placelearn_grid::export::grey_level`], north up.
pub fn render_grid_png(grid: &EvidenceGrid, path: &Path, scale_px: u32) -> Result<()> {
    if scale_px == 0 || scale_px > 64 {
        return Err(plot_error(
            path,
            format!("scale_px = {scale_px}: allowed 1 to 64 pixels per cell"),
        ));
    }
    write_figure(
        &GridImage {
            grid,
            scale: scale_px,
        },
        path,
    )
}

/// Side of one panel's plot in pixels.
const PANEL_PX: u32 = 380;
const TITLE_H: u32 = 44;
const CAPTION_H: u32 = 34;
const X_LABEL_H: u32 = 44;
const Y_LABEL_W: u32 = 56;
const MARGIN: u32 = 14;

/// Figure 2: grids side by side, each with its caption.
struct ExampleGrids<'a> {
    panels: Vec<(String, &'a LabelledGrid)>,
}

impl ExampleGrids<'_> {
    fn panel_height(&self) -> u32 {
        let aspect = self
            .panels
            .iter()
            .map(|(_, g)| g.grid.rows() as f64 / g.grid.cols() as f64)
            .fold(0.0, f64::max);
        (PANEL_PX as f64 * aspect).round().max(20.0) as u32
    }
}

impl Figure for ExampleGrids<'_> {
    fn size(&self) -> (u32, u32) {
        let n = self.panels.len().max(1) as u32;
        let w = n * (PANEL_PX + Y_LABEL_W + 2 * MARGIN);
        let h = TITLE_H + MARGIN + self.panel_height() + X_LABEL_H + CAPTION_H;
        (w, h)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(msg)?;
        let area = title_band(
            root,
            "Figure 2: evidence grids from simulated sonar readings (red: robot position)",
            TITLE_H,
            19.0,
        )?;
        let cells = area.split_evenly((1, self.panels.len().max(1)));
        for ((caption, lg), cell) in self.panels.iter().zip(cells) {
            let (body, foot) = cell.split_vertically(cell.dim_in_pixel().1 - CAPTION_H);
            let (w, h) = foot.dim_in_pixel();
            foot.draw_text(
                caption,
                &centred(16.0),
                ((w as i32 + Y_LABEL_W as i32) / 2, h as i32 / 2),
            )
            .map_err(msg)?;
            draw_panel(&body, lg, self.panel_height())?;
        }
        Ok(())
    }
}

/// One grid in world coordinates with the robot's scan positions marked.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lg: &LabelledGrid,
    plot_h: u32,
) -> Result<(), String> {
    let grid = &lg.grid;
    let g = grid.geometry();
    let (half_w, half_h) = (
        g.cols as f64 * g.cell_m / 2.0,
        g.rows as f64 * g.cell_m / 2.0,
    );
    let c = grid.centre();
    let (x0, x1, y0, y1) = (c.x - half_w, c.x + half_w, c.y - half_h, c.y + half_h);
    let spare_h = area.dim_in_pixel().1.saturating_sub(plot_h + X_LABEL_H);
    let mut chart = ChartBuilder::on(area)
        .margin_left(MARGIN)
        .margin_right(MARGIN)
        .margin_top(spare_h)
        .x_label_area_size(X_LABEL_H)
        .y_label_area_size(Y_LABEL_W)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(msg)?;
    let metres = |v: &f64| format!("{v:.0}");
    chart
        .configure_mesh()
        .disable_mesh()
        .axis_style(BLACK.stroke_width(1))
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&metres)
        .y_label_formatter(&metres)
        .label_style(text(13.0))
        .axis_desc_style(text(14.0))
        .x_desc("x (m)")
        .y_desc("y (m)")
        .draw()
        .map_err(msg)?;
    let grey = grey_image(grid);
    chart
        .draw_series(grey.iter().enumerate().map(|(i, &v)| {
            let (r, col) = (i / g.cols, i % g.cols);
            let p = g.cell_centre(c, r, col);
            let h = g.cell_m / 2.0;
            Rectangle::new(
                [(p.x - h, p.y + h), (p.x + h, p.y - h)],
                RGBColor(v, v, v).filled(),
            )
        }))
        .map_err(msg)?;
    let red = RGBColor(220, 20, 20);
    for (k, p) in lg.scan_positions.iter().enumerate() {
        let style = if k == 0 {
            red.filled()
        } else {
            red.stroke_width(2)
        };
        chart
            .draw_series([EmptyElement::at((p.x, p.y))
                + Circle::new((0, 0), 6, style)
                + Circle::new((0, 0), 6, WHITE.stroke_width(1))])
            .map_err(msg)?;
    }
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(x0, y0), (x1, y1)],
            BLACK.stroke_width(1),
        )))
        .map_err(msg)?;
    Ok(())
}

/// The places of Figure 2 with their panel captions.
const FIG2_PLACES: [(&str, &str); 2] = [
    ("upper-left-room", "(a) upper left room"),
    ("lower-left-room", "(b) lower left room"),
];

/// Draws Figure 2 from `dataset` as `fig2.png` in `out_dir`: the first grid of the upper left
/// room beside the first of the lower left room, and exports each as
/// `fig2-<place>.pgm` with its map_server `fig2-<place>.yaml`. Places missing from the dataset
/// are left out; with neither present nothing is written.
pub fn draw_example_grids(dataset: &Dataset, out_dir: &Path) -> Result<()> {
    let mut panels = Vec::new();
    for (place, caption) in FIG2_PLACES {
        let Some(index) = dataset.places.iter().position(|p| p == place) else {
            continue;
        };
        let Some(lg) = dataset.grids.iter().find(|g| g.place == index) else {
            continue;
        };
        let pgm = format!("fig2-{place}.pgm");
        write_atomic(&out_dir.join(&pgm), &to_pgm(&lg.grid))?;
        write_atomic(
            &out_dir.join(format!("fig2-{place}.yaml")),
            map_server_yaml(&lg.grid, &pgm).as_bytes(),
        )?;
        panels.push((caption.to_string(), lg));
    }
    if panels.is_empty() {
        return Ok(());
    }
    write_figure(&ExampleGrids { panels }, &out_dir.join("fig2.png"))
}
