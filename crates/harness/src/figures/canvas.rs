//! Shared plotting machinery: the embedded DejaVu font, PNG/SVG output (written atomically),
//! the colour palette, point markers and text styles used by every figure.

use crate::error::{HarnessError, Result};
use crate::files::atomic::write_atomic;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use std::sync::Once;

/// The font family every figure uses (DejaVu Sans, embedded: the machine may have no fonts).
pub(crate) const FONT: &str = "sans-serif";

/// Registers the embedded DejaVu Sans under [`FONT`], once per process.
pub(crate) fn ensure_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded fonts are valid TrueType; if registration ever failed, drawing text would
        // report `FontUnavailable`, which becomes a `HarnessError::Plot`.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let _ = plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
    });
}

/// A drawing that can be rendered on any plotters backend.
pub(crate) trait Figure {
    /// Image size in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure on `root` (already the full image).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// Turns any displayable backend error into the message of a [`HarnessError::Plot`].
pub(crate) fn msg<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// A plotting error on `path`.
pub(crate) fn plot_error(path: &Path, message: impl Into<String>) -> HarnessError {
    HarnessError::Plot {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// Renders `fig` to `path`: PNG or SVG by the file's extension, replacing the file atomically.
pub(crate) fn write_figure(fig: &impl Figure, path: &Path) -> Result<()> {
    ensure_font();
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "png" => write_png(fig, path),
        "svg" => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, fig.size()).into_drawing_area();
                fig.draw(&root)
                    .and_then(|()| root.present().map_err(msg))
                    .map_err(|m| plot_error(path, m))?;
            }
            write_atomic(path, svg.as_bytes())
        }
        other => Err(plot_error(
            path,
            format!("unknown image format {other:?}: use a .png or .svg file name"),
        )),
    }
}

/// Renders to a temporary PNG beside `path` (plotters' encoder picks the format from the
/// extension), then writes its bytes over `path` by the one atomic write, [`write_atomic`].
fn write_png(fig: &impl Figure, path: &Path) -> Result<()> {
    if let Some(dir) = path.parent()
        && !dir.as_os_str().is_empty()
    {
        std::fs::create_dir_all(dir).map_err(|e| HarnessError::io(dir, e))?;
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{stem}.render-{}.png", std::process::id()));
    let drawn = {
        let root = BitMapBackend::new(&tmp, fig.size()).into_drawing_area();
        fig.draw(&root).and_then(|()| root.present().map_err(msg))
    };
    let bytes = drawn
        .map_err(|m| plot_error(path, m))
        .and_then(|()| std::fs::read(&tmp).map_err(|e| HarnessError::io(&tmp, e)));
    let _ = std::fs::remove_file(&tmp);
    write_atomic(path, &bytes?)
}

/// Line colours: distinct, print-friendly, readable on white.
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The colour of series `i`.
pub(crate) fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The point marker of series `i`, centred on (0, 0) in pixels: filled circle, triangle,
/// square, cross, open circle, then again.
pub(crate) fn marker<DB: DrawingBackend>(
    i: usize,
    c: RGBColor,
) -> DynElement<'static, DB, (i32, i32)> {
    match i % 5 {
        0 => Circle::new((0, 0), 4, c.filled()).into_dyn(),
        1 => TriangleMarker::new((0, 0), 5, c.filled()).into_dyn(),
        2 => Rectangle::new([(-4, -4), (4, 4)], c.filled()).into_dyn(),
        3 => Cross::new((0, 0), 4, c.stroke_width(2)).into_dyn(),
        _ => Circle::new((0, 0), 4, c.stroke_width(2)).into_dyn(),
    }
}

/// A chart with metric axes, as every plot of this module uses.
pub(crate) type MetricChart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draws series `i` as a line with its marker at every point, and its legend entry when
/// `label` is given.
pub(crate) fn draw_marked_line<'a, DB: DrawingBackend + 'a>(
    chart: &mut MetricChart<'a, DB>,
    pts: &[(f64, f64)],
    i: usize,
    label: Option<String>,
) -> std::result::Result<(), String> {
    let c = colour(i);
    chart
        .draw_series(LineSeries::new(pts.to_vec(), c.stroke_width(2)))
        .map_err(msg)?;
    let series = chart
        .draw_series(
            pts.iter()
                .map(|&p| EmptyElement::at(p) + marker::<DB>(i, c)),
        )
        .map_err(msg)?;
    if let Some(label) = label {
        series.label(label).legend(move |(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(-12, 0), (12, 0)], c.stroke_width(2))
                + marker::<DB>(i, c)
        });
    }
    Ok(())
}

/// Draws the points `pts` as markers of series `i`, unjoined, with a legend entry of the
/// marker alone when labelled ([`draw_marked_line`] without the line; the legends differ in
/// type, so the two stay apart).
pub(crate) fn draw_markers<'a, DB: DrawingBackend + 'a>(
    chart: &mut MetricChart<'a, DB>,
    pts: &[(f64, f64)],
    i: usize,
    label: Option<String>,
) -> std::result::Result<(), String> {
    let c = colour(i);
    let series = chart
        .draw_series(
            pts.iter()
                .map(|&p| EmptyElement::at(p) + marker::<DB>(i, c)),
        )
        .map_err(msg)?;
    if let Some(label) = label {
        series
            .label(label)
            .legend(move |(x, y)| EmptyElement::at((x, y)) + marker::<DB>(i, c));
    }
    Ok(())
}

/// A text style of the figure font at `size` pixels, black.
pub(crate) fn text(size: f64) -> TextStyle<'static> {
    TextStyle::from((FONT, size).into_font()).color(&BLACK)
}

/// A text style anchored at its centre.
pub(crate) fn centred(size: f64) -> TextStyle<'static> {
    text(size).pos(Pos::new(HPos::Center, VPos::Center))
}

/// Draws `title` centred in the top `height` pixels of `root` and returns the area below.
pub(crate) fn title_band<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    height: u32,
    size: f64,
) -> Result<DrawingArea<DB, Shift>, String> {
    let (top, rest) = root.split_vertically(height);
    let (w, h) = top.dim_in_pixel();
    top.draw_text(title, &centred(size), (w as i32 / 2, h as i32 / 2 + 2))
        .map_err(msg)?;
    Ok(rest)
}

/// Draws a one-pixel black frame just inside the edges of a chart's plotting area.
pub(crate) fn frame<DB: DrawingBackend, CT: CoordTranslate>(
    area: &DrawingArea<DB, CT>,
) -> Result<(), String> {
    let plot = area.strip_coord_spec();
    let (w, h) = plot.dim_in_pixel();
    plot.draw(&Rectangle::new(
        [(0, 0), (w as i32 - 1, h as i32 - 1)],
        BLACK.stroke_width(1),
    ))
    .map_err(msg)
}
