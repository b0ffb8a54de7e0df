//! An occupancy map with its places painted over it: occupied pixels black, unknown grey,
//! free white, each labelled region in its own tint with its name at its centre.

use super::canvas::{Figure, centred, msg, title_band, write_figure};
use crate::error::Result;
use placelearn_sim::{LabelImage, Occupancy, OccupancyMap, UnknownCells};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Height of the title band, pixels.
const TITLE_H: u32 = 36;
/// Target width of the map part, pixels (each map pixel becomes a square of whole pixels).
const TARGET_WIDTH: usize = 1200;

/// A label drawn on the overlay: its text and the map pixel `(col, row)` it is centred on.
pub type OverlayLabel = (String, (usize, usize));

struct RoomOverlay<'a> {
    map: &'a OccupancyMap,
    unknown: UnknownCells,
    labels: &'a LabelImage,
    names: &'a [OverlayLabel],
    title: String,
    scale: usize,
}

/// A distinct light tint for label `k` (hues spaced by the golden angle).
fn tint(k: u32) -> RGBColor {
    let h = (f64::from(k) * 0.618_033_988_75).fract();
    let (r, g, b) = hsl_to_rgb(h, 0.65, 0.72);
    RGBColor(r, g, b)
}

fn hsl_to_rgb(h: f64, s: f64, l: f64) -> (u8, u8, u8) {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let hp = h * 6.0;
    let x = c * (1.0 - (hp % 2.0 - 1.0).abs());
    let (r, g, b) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let u = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    (u(r), u(g), u(b))
}

impl RoomOverlay<'_> {
    fn colour(&self, i: usize) -> RGBColor {
        let k = self.labels.labels[i];
        match self.map.cells()[i] {
            Occupancy::Occupied => RGBColor(0, 0, 0),
            o if self.unknown.is_solid(o) => RGBColor(150, 150, 150),
            _ if k != 0 => tint(k),
            Occupancy::Unknown => RGBColor(215, 215, 215),
            _ => WHITE,
        }
    }
}

impl Figure for RoomOverlay<'_> {
    fn size(&self) -> (u32, u32) {
        (
            (self.map.width() * self.scale) as u32,
            (self.map.height() * self.scale) as u32 + TITLE_H,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(msg)?;
        let area = title_band(root, &self.title, TITLE_H, 17.0)?;
        let (w, s) = (self.map.width(), self.scale as i32);
        // Runs of one colour along each row, as rectangles.
        for r in 0..self.map.height() {
            let mut c = 0;
            while c < w {
                let colour = self.colour(r * w + c);
                let mut end = c + 1;
                while end < w && self.colour(r * w + end) == colour {
                    end += 1;
                }
                if colour != WHITE {
                    let (y, x0, x1) = (r as i32 * s, c as i32 * s, end as i32 * s);
                    area.draw(&Rectangle::new([(x0, y), (x1, y + s)], colour.filled()))
                        .map_err(msg)?;
                }
                c = end;
            }
        }
        let style = centred(12.0);
        for (name, (c, r)) in self.names {
            let at = (*c as i32 * s + s / 2, *r as i32 * s + s / 2);
            area.draw_text(name, &style, at).map_err(msg)?;
        }
        Ok(())
    }
}

/// Draws `map` with the regions of `labels` (the map's size) tinted and each entry of `names`
/// written at its pixel, titled `title`, to `path` (PNG or SVG). Solid unknown pixels are
/// grey, unknown pixels counted free light grey.
pub fn render_room_overlay(
    map: &OccupancyMap,
    unknown: UnknownCells,
    labels: &LabelImage,
    names: &[OverlayLabel],
    title: &str,
    path: &Path,
) -> Result<()> {
    let scale = (TARGET_WIDTH / map.width().max(1)).clamp(1, 8);
    write_figure(
        &RoomOverlay {
            map,
            unknown,
            labels,
            names,
            title: title.to_string(),
            scale,
        },
        path,
    )
}
