//! The confusion-matrix figure: every grid recognised by leave-one-out against all others
//! ([`Confusion`]), true places down, recognised places across, each cell shaded by the share of
//! its row; each row's label gives the place's leave-one-out accuracy and separation.

use super::canvas::{Figure, centred, msg, text, title_band, write_figure};
use crate::error::Result;
use crate::protocol::Confusion;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Pixels of one cell.
const CELL: i32 = 44;
/// Pixels left of the matrix for the row labels.
const LABELS: i32 = 380;

/// A confusion matrix with its title.
pub(crate) struct ConfusionPlot<'a> {
    /// The figure's title.
    pub title: &'a str,
    /// The counts.
    pub confusion: &'a Confusion,
}

impl Figure for ConfusionPlot<'_> {
    fn size(&self) -> (u32, u32) {
        let n = self.confusion.places.len() as i32;
        (
            (LABELS + n * CELL + 40).max(700) as u32,
            (n * CELL + 120) as u32,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(msg)?;
        let area = title_band(root, self.title, 40, 18.0)?;
        let c = self.confusion;
        let n = c.places.len();
        let right = Pos::new(HPos::Right, VPos::Center);
        area.draw_text(
            "true place (leave-one-out accuracy, separation) ↓   recognised as →",
            &text(13.0),
            (10, 10),
        )
        .map_err(msg)?;
        let top = 40;
        for (t, row) in c.counts.iter().enumerate() {
            let total: u64 = row.iter().sum();
            let y = top + t as i32 * CELL;
            let label = format!(
                "{} {} ({:.0}%, {:+.0})",
                t + 1,
                c.places[t],
                100.0 * c.accuracy(t),
                c.separation(t)
            );
            area.draw_text(&label, &text(13.0).pos(right), (LABELS - 8, y + CELL / 2))
                .map_err(msg)?;
            for (r, &count) in row.iter().enumerate() {
                let share = count as f64 / total.max(1) as f64;
                let shade = (255.0 * (1.0 - share)) as u8;
                let x = LABELS + r as i32 * CELL;
                area.draw(&Rectangle::new(
                    [(x, y), (x + CELL, y + CELL)],
                    RGBColor(shade, shade, 255).filled(),
                ))
                .map_err(msg)?;
                area.draw(&Rectangle::new(
                    [(x, y), (x + CELL, y + CELL)],
                    RGBColor(200, 200, 200).stroke_width(1),
                ))
                .map_err(msg)?;
                if count > 0 && n <= 16 {
                    let colour = if share > 0.5 { &WHITE } else { &BLACK };
                    area.draw_text(
                        &format!("{:.0}", 100.0 * share),
                        &centred(12.0).color(colour),
                        (x + CELL / 2, y + CELL / 2),
                    )
                    .map_err(msg)?;
                }
            }
        }
        for r in 0..n {
            let x = LABELS + r as i32 * CELL + CELL / 2;
            area.draw_text(
                &format!("{}", r + 1),
                &centred(12.0),
                (x, top + n as i32 * CELL + 12),
            )
            .map_err(msg)?;
        }
        Ok(())
    }
}

/// Writes the confusion figure of `confusion` to `path` (PNG or SVG by extension).
pub(crate) fn render_confusion(confusion: &Confusion, title: &str, path: &Path) -> Result<()> {
    write_figure(&ConfusionPlot { title, confusion }, path)
}
