//! Crossover figures (Figure 5b): the number of training cases at which the mean accuracy curve
//! first reaches a threshold, against a sweep key, one line per series; and the same numbers
//! as a small CSV.

use super::canvas::{FONT, Figure, draw_marked_line, frame, msg, text, title_band};
use super::select::{label, selected};
use crate::experiment::file::FigureSpec;
use crate::protocol::measure::Measure;
use crate::protocol::rows::{cases_to, curve};
use crate::study::results::StudyResults;
use plotters::coord::Shift;
use plotters::prelude::*;

/// One point of a crossover line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CrossoverPoint {
    /// The x key's value as written in the CSV.
    pub x_label: String,
    /// The x key's value as a number (NaN if it is not one).
    pub x: f64,
    /// Training cases needed to reach the threshold; `None` if the curve never does.
    pub cases: Option<f64>,
}

/// One line: the series' sweep values and its points in condition order.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CrossoverLine {
    /// `(key, value)` of the sweep keys that tell this line apart (the series key).
    pub identity: Vec<(String, String)>,
    /// Points in condition order.
    pub points: Vec<CrossoverPoint>,
    /// Ring scans per position of the line's first condition (for its legend).
    pub scans_per_position: Option<usize>,
}

/// The crossover table of a figure: its lines, and the column names of its CSV.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CrossoverTable {
    /// The x key.
    pub x_key: String,
    /// The identity keys (normally just the series key), in sweep order.
    pub keys: Vec<String>,
    /// The accuracy threshold.
    pub threshold: f64,
    /// Lines in order of first appearance.
    pub lines: Vec<CrossoverLine>,
    /// The largest training count of the study (the y-axis end).
    pub max_train: usize,
}

/// Computes the crossover table of `spec` (which must name `x`) from `results`.
pub(crate) fn crossover_table(spec: &FigureSpec, results: &StudyResults) -> CrossoverTable {
    let x_key = spec.x.clone().unwrap_or_default();
    let mut excluded: Vec<&str> = spec.filter.keys().map(String::as_str).collect();
    excluded.push(&x_key);
    let mut lines: Vec<CrossoverLine> = Vec::new();
    for (identity, c, rows) in selected(&results.conditions, &spec.filter, &excluded) {
        let curve = curve(rows, Measure::Accuracy);
        let x_label = c.value(&x_key).unwrap_or("").to_string();
        let point = CrossoverPoint {
            x: x_label.parse().unwrap_or(f64::NAN),
            x_label,
            cases: cases_to(&curve, spec.threshold),
        };
        match lines.iter_mut().find(|l| l.identity == identity) {
            Some(l) => l.points.push(point),
            None => lines.push(CrossoverLine {
                identity,
                points: vec![point],
                scans_per_position: Some(c.settings.strategy().scans_per_position),
            }),
        }
    }
    let keys = lines
        .first()
        .map(|l| l.identity.iter().map(|(k, _)| k.clone()).collect())
        .unwrap_or_default();
    let max_train = results
        .conditions
        .iter()
        .flat_map(|(_, rows)| rows.iter().map(|r| r.n_train))
        .max()
        .unwrap_or(1);
    CrossoverTable {
        x_key,
        keys,
        threshold: spec.threshold,
        lines,
        max_train,
    }
}

impl CrossoverTable {
    /// The CSV text: `<series key>,<x key>,threshold,cases_to_threshold`, one row per point,
    /// the threshold as written, the (interpolated) case count to three decimals, and an empty
    /// cell where the threshold is not reached.
    pub fn to_csv(&self) -> String {
        let mut cols: Vec<String> = self.keys.clone();
        cols.extend([
            self.x_key.clone(),
            "threshold".into(),
            "cases_to_threshold".into(),
        ]);
        let mut out = cols.join(",");
        out.push('\n');
        for line in &self.lines {
            for p in &line.points {
                let mut row: Vec<String> = line.identity.iter().map(|(_, v)| v.clone()).collect();
                row.push(p.x_label.clone());
                row.push(format!("{}", self.threshold));
                row.push(p.cases.map(|c| format!("{c:.3}")).unwrap_or_default());
                out.push_str(&row.join(","));
                out.push('\n');
            }
        }
        out
    }

    /// The points that never reach the threshold, one line per series, in words, e.g.
    /// `one position (45 scans): 5 places, 6 places`.
    pub fn not_reached(&self) -> Vec<String> {
        self.lines
            .iter()
            .filter_map(|l| {
                let xs: Vec<String> = l
                    .points
                    .iter()
                    .filter(|p| p.cases.is_none())
                    .map(|p| crate::experiment::words::describe(&self.x_key, &p.x_label, None))
                    .collect();
                if xs.is_empty() {
                    return None;
                }
                let at = xs.join(", ");
                Some(match label(&l.identity, l.scans_per_position) {
                    Some(who) => format!("{who}: {at}"),
                    None => at,
                })
            })
            .collect()
    }
}

/// A crossover figure ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CrossoverPlot {
    /// Title above the plot.
    pub title: String,
    /// The numbers.
    pub table: CrossoverTable,
}

impl Figure for CrossoverPlot {
    fn size(&self) -> (u32, u32) {
        super::curves::CURVE_SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(msg)?;
        let area = title_band(root, &self.title, 40, 19.0)?;
        let t = &self.table;
        let xs = t.lines.iter().flat_map(|l| l.points.iter().map(|p| p.x));
        let xs: Vec<f64> = xs.filter(|x| x.is_finite()).collect();
        let x_lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let x_hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let (x_lo, x_hi) = if x_lo.is_finite() {
            (x_lo - 0.5, x_hi + 0.5)
        } else {
            (0.0, 1.0)
        };
        let y_max = t.max_train as f64 + 1.0;
        let mut chart = ChartBuilder::on(&area)
            .margin_left(12)
            .margin_right(28)
            .margin_bottom(10)
            .x_label_area_size(52)
            .y_label_area_size(70)
            .build_cartesian_2d(x_lo..x_hi, 0.0..y_max)
            .map_err(msg)?;
        let whole = |v: &f64| {
            if (v - v.round()).abs() < 1e-9 {
                format!("{v:.0}")
            } else {
                format!("{v:.1}")
            }
        };
        let y_desc = format!(
            "Training cases to reach {}% accuracy",
            (t.threshold * 100.0 * 10.0).round() / 10.0
        );
        chart
            .configure_mesh()
            .light_line_style(TRANSPARENT)
            .bold_line_style(RGBColor(232, 232, 232))
            .axis_style(BLACK.stroke_width(1))
            .x_labels(((x_hi - x_lo).round() as usize + 1).clamp(2, 12))
            .y_labels(10)
            .x_label_formatter(&whole)
            .y_label_formatter(&whole)
            .label_style(text(14.0))
            .axis_desc_style(text(16.0))
            .x_desc(crate::experiment::words::axis_title(&t.x_key))
            .y_desc(y_desc)
            .draw()
            .map_err(msg)?;
        frame(chart.plotting_area())?;
        for (i, line) in t.lines.iter().enumerate() {
            let pts: Vec<(f64, f64)> = line
                .points
                .iter()
                .filter_map(|p| p.cases.map(|y| (p.x, y)))
                .filter(|(x, _)| x.is_finite())
                .collect();
            draw_marked_line(
                &mut chart,
                &pts,
                i,
                label(&line.identity, line.scans_per_position),
            )?;
        }
        if t.lines.iter().any(|l| !l.identity.is_empty()) {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .margin(14)
                .legend_area_size(34)
                .label_font((FONT, 14.0))
                .background_style(WHITE.mix(0.92))
                .border_style(BLACK.stroke_width(1))
                .draw()
                .map_err(msg)?;
        }
        let missing = t.not_reached();
        if !missing.is_empty() {
            // A note in the lower right corner, right-aligned, listing what never got there.
            let plot = chart.plotting_area().strip_coord_spec();
            let (w, h) = plot.dim_in_pixel();
            let mut lines = vec![format!(
                "Not reached within {} training cases:",
                t.max_train
            )];
            lines.extend(missing);
            let style = text(13.0).color(&RGBColor(70, 70, 70));
            let n = lines.len() as i32;
            for (k, l) in lines.iter().enumerate() {
                let width = plot.estimate_text_size(l, &style).map_or(0, |s| s.0 as i32);
                let y = h as i32 - 12 - (n - k as i32) * 18;
                plot.draw_text(l, &style, (w as i32 - 14 - width, y))
                    .map_err(msg)?;
            }
        }
        Ok(())
    }
}
