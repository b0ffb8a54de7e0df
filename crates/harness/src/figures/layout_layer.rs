//! The learned topological map as a drawing layer over a floor plan (in metres): each learned
//! place a numbered disc at the mean true position of its stops, each edge a line labelled with
//! its count. Drawn by the environment figure when it is given a layout.

use super::canvas::{MetricChart, centred, msg};
use crate::figures::map_layout::MapLayout;
use plotters::prelude::*;

/// Ink of the learned map.
const INK: RGBColor = RGBColor(20, 60, 160);

/// Radius of a place's disc, pixels: its area grows with its stops.
fn radius_px(stops: usize) -> i32 {
    (7.0 + 3.0 * (stops as f64).sqrt()).round() as i32
}

/// Draws `layout` on `chart` (metres).
pub(crate) fn draw_layout<'a, DB: DrawingBackend + 'a>(
    chart: &mut MetricChart<'a, DB>,
    layout: &MapLayout,
) -> std::result::Result<(), String> {
    let mut counts = Vec::new();
    for e in &layout.edges {
        let (Some(a), Some(b)) = (layout.position(e.a), layout.position(e.b)) else {
            continue;
        };
        let width = 1 + e.count.min(6) as u32;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(a.x, a.y), (b.x, b.y)],
                INK.mix(0.55).stroke_width(width),
            )))
            .map_err(msg)?;
        let mut style = centred(13.0);
        style.color = BLACK.to_backend_color();
        counts.push(
            EmptyElement::at(((a.x + b.x) / 2.0, (a.y + b.y) / 2.0))
                + Rectangle::new([(-9, -8), (9, 8)], WHITE.mix(0.85).filled())
                + Text::new(e.count.to_string(), (0, 0), style),
        );
    }
    chart.draw_series(counts).map_err(msg)?;
    let mut nodes = Vec::new();
    for n in &layout.nodes {
        let r = radius_px(n.stops);
        let mut style = centred(12.0);
        style.color = WHITE.to_backend_color();
        nodes.push(
            EmptyElement::at((n.position.x, n.position.y))
                + Circle::new((0, 0), r, INK.mix(0.9).filled())
                + Circle::new((0, 0), r, BLACK.stroke_width(1))
                + Text::new(n.place.to_string(), (0, 0), style),
        );
    }
    chart.draw_series(nodes).map_err(msg)?;
    Ok(())
}
