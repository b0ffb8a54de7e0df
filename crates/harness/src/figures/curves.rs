//! Line figures with 95% confidence intervals: learning curves (Figures 3, 4 and 5a: mean
//! recognition accuracy or position error against the number of stored training cases, with the
//! chance level as a dashed line), and the same drawing against any numeric x (a sweep key, a
//! distance).

use super::canvas::{
    FONT, Figure, colour, draw_marked_line, draw_markers, frame, msg, text, title_band,
};
use crate::protocol::measure::Measure;
use crate::protocol::rows::{CurvePoint, CurveRow, curve};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Image size of a learning-curve figure.
pub(crate) const CURVE_SIZE: (u32, u32) = (800, 560);

/// A point in plot coordinates: x, the mean, and the half-width of its 95% CI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PlotPoint {
    /// Position on the x axis.
    pub x: f64,
    /// Mean.
    pub mean: f64,
    /// Half-width of the 95% confidence interval.
    pub ci95: f64,
}

impl From<CurvePoint> for PlotPoint {
    fn from(p: CurvePoint) -> Self {
        Self {
            x: p.n_train as f64,
            mean: p.mean,
            ci95: p.ci95,
        }
    }
}

/// One line of a figure.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Line {
    /// Legend entry; `None` for the only, unlabelled line.
    pub label: Option<String>,
    /// Points in increasing x.
    pub points: Vec<PlotPoint>,
    /// Chance accuracy of this line's condition (1 / number of places), if known.
    pub chance: Option<f64>,
}

impl Line {
    /// The pooled learning curve of `measure` in `rows`, sorted by training count.
    pub fn from_rows<'a>(
        label: Option<String>,
        rows: impl IntoIterator<Item = &'a CurveRow>,
        measure: Measure,
    ) -> Self {
        Self {
            label,
            points: curve(rows, measure)
                .into_iter()
                .map(PlotPoint::from)
                .collect(),
            chance: None,
        }
    }
}

/// The x-axis title of learning curves.
pub(crate) const TRAINING_CASES: &str = "Number of training cases";

/// A line figure.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CurvePlot {
    /// Title above the plot.
    pub title: String,
    /// The x-axis title ([`TRAINING_CASES`] for learning curves, which start at 0).
    pub x_title: String,
    /// The y-axis measure.
    pub measure: Measure,
    /// The lines, in legend order.
    pub lines: Vec<Line>,
    /// Draw 95% confidence intervals.
    pub error_bars: bool,
    /// Draw each line's points as markers only, unjoined (a scatter of unordered points).
    pub scatter: bool,
    /// The points' x are log₂ of the values: label the whole doublings with their values.
    pub log2_x: bool,
}

/// The y-axis label of a measure.
pub(crate) fn measure_label(measure: Measure) -> &'static str {
    match measure {
        Measure::Accuracy | Measure::AccuracyNearest(_) => "Recognition accuracy",
        m if m.is_position_error() => "Error in estimated position (m)",
        Measure::HeadingErrorDeg => "Error in estimated heading (°)",
        Measure::AccuracyArea => "Mean accuracy over the curve",
        Measure::CoverageM => "Distance to the nearest same-place case (m)",
        Measure::Margin => "Score margin of the true place over the best other",
        Measure::PlaceAreaM2 => "Area of a place (m²)",
        Measure::LooAccuracy | Measure::LooAccuracyPlace(_) => {
            "Leave-one-out accuracy of the grids"
        }
        Measure::AccuracyPlace(_) => "Recognition accuracy of the place",
        Measure::PlacesFound | Measure::TruePlaces => "Number of places",
        Measure::Purity => "Purity",
        Measure::AdjustedRand | Measure::AdjustedRandExpected => "Adjusted Rand index",
        Measure::SecondTourAccuracy => "Accuracy on a second tour",
        Measure::RegistrationsPerStop | Measure::RegistrationsPerStopExpected => {
            "Registrations per stop"
        }
        _ => "Shifts searched per stop",
    }
}

/// `1/k` when `p` is the reciprocal of a whole number `k`, else `p` to two decimals.
fn fraction(p: f64) -> String {
    let k = 1.0 / p;
    if (k - k.round()).abs() < 1e-6 {
        format!("1/{}", k.round())
    } else {
        format!("{p:.2}")
    }
}

/// The chance levels of the lines, largest first, and whether they differ between lines.
fn chance_levels(lines: &[Line]) -> (Vec<f64>, bool) {
    let levels = super::select::distinct_levels(lines.iter().filter_map(|l| l.chance));
    let differ = levels.len() > 1;
    (levels, differ)
}

impl Figure for CurvePlot {
    fn size(&self) -> (u32, u32) {
        CURVE_SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(msg)?;
        let area = title_band(root, &self.title, 40, 19.0)?;
        let xs = || self.lines.iter().flat_map(|l| l.points.iter().map(|p| p.x));
        let learning_curve = self.x_title == TRAINING_CASES;
        let (x_start, x_end) = if learning_curve {
            (0.0, xs().fold(1.0, f64::max) + 1.0)
        } else {
            let lo = xs().fold(f64::INFINITY, f64::min);
            let hi = xs().fold(f64::NEG_INFINITY, f64::max);
            let pad = ((hi - lo) * 0.06).max(0.05);
            if lo.is_finite() {
                (lo - pad, hi + pad)
            } else {
                (0.0, 1.0)
            }
        };
        let y_max = match self.measure {
            m if m.is_fraction() => 1.0,
            _ => {
                let top = self
                    .lines
                    .iter()
                    .flat_map(|l| l.points.iter())
                    .map(|p| p.mean + if self.error_bars { p.ci95 } else { 0.0 })
                    .filter(|v| v.is_finite())
                    .fold(0.0, f64::max);
                (top * 1.08).max(0.1)
            }
        };
        let mut chart = ChartBuilder::on(&area)
            .margin_left(12)
            .margin_right(28)
            .margin_bottom(10)
            .x_label_area_size(52)
            .y_label_area_size(70)
            .build_cartesian_2d(x_start..x_end, 0.0..y_max)
            .map_err(msg)?;
        let x_fmt = |x: &f64| {
            if self.log2_x {
                match (x - x.round()).abs() < 1e-9 {
                    true => format!("{:.0}", x.round().exp2()),
                    false => String::new(),
                }
            } else if learning_curve || (x - x.round()).abs() < 1e-9 {
                format!("{x:.0}")
            } else {
                format!("{x:.2}")
            }
        };
        let y_fmt = |y: &f64| match self.measure {
            m if m.is_fraction() => format!("{y:.1}"),
            _ if y_max < 1.0 => format!("{y:.2}"),
            _ => format!("{y:.1}"),
        };
        chart
            .configure_mesh()
            .light_line_style(TRANSPARENT)
            .bold_line_style(RGBColor(232, 232, 232))
            .axis_style(BLACK.stroke_width(1))
            .x_labels(if learning_curve {
                ((x_end / 5.0).ceil() as usize + 1).clamp(2, 12)
            } else {
                8
            })
            .y_labels(11)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style(text(14.0))
            .axis_desc_style(text(16.0))
            .x_desc(&self.x_title)
            .y_desc(measure_label(self.measure))
            .draw()
            .map_err(msg)?;
        // A closed frame around the plot, as in the paper.
        frame(chart.plotting_area())?;
        let grey = RGBColor(110, 110, 110).to_rgba();
        let mut chance_label = None;
        if self.measure == Measure::Accuracy {
            let (levels, differ) = chance_levels(&self.lines);
            for (k, &p) in levels.iter().enumerate() {
                // Levels that differ between lines take the colour of their line.
                let c = if differ {
                    let i = self.lines.iter().position(|l| l.chance == Some(p));
                    i.map_or(grey, |i| colour(i).mix(0.75))
                } else {
                    grey
                };
                chart
                    .draw_series(DashedLineSeries::new(
                        [(x_start, p), (x_end, p)],
                        6,
                        5,
                        c.stroke_width(1),
                    ))
                    .map_err(msg)?;
                if k == 0 {
                    chance_label = Some(if differ {
                        "chance level 1/k (dashed)".to_string()
                    } else {
                        format!("chance level ({})", fraction(p))
                    });
                }
            }
        }
        let n_lines = self.lines.len();
        for (i, line) in self.lines.iter().enumerate() {
            let c = colour(i);
            // Spread the error bars of different lines apart a little so they stay readable.
            let width = if learning_curve {
                0.5
            } else {
                (x_end - x_start) * 0.02
            };
            let dodge = if self.error_bars && n_lines > 1 {
                (i as f64 - (n_lines - 1) as f64 / 2.0) * (width / n_lines as f64)
            } else {
                0.0
            };
            let pts: Vec<(f64, f64)> = line.points.iter().map(|p| (p.x + dodge, p.mean)).collect();
            if self.error_bars {
                chart
                    .draw_series(line.points.iter().map(|p| {
                        let lo = (p.mean - p.ci95).max(0.0);
                        let hi = (p.mean + p.ci95).min(y_max);
                        ErrorBar::new_vertical(
                            p.x + dodge,
                            lo,
                            p.mean,
                            hi,
                            c.mix(0.85).stroke_width(1),
                            6,
                        )
                    }))
                    .map_err(msg)?;
            }
            match self.scatter {
                true => draw_markers(&mut chart, &pts, i, line.label.clone())?,
                false => draw_marked_line(&mut chart, &pts, i, line.label.clone())?,
            }
        }
        if let Some(label) = &chance_label {
            // An empty series carries the chance entry, so that it comes last in the legend.
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                .map_err(msg)?
                .label(label.clone())
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(-13, 0), (-6, 0)], grey.stroke_width(1))
                        + PathElement::new(vec![(-3, 0), (3, 0)], grey.stroke_width(1))
                        + PathElement::new(vec![(6, 0), (13, 0)], grey.stroke_width(1))
                });
        }
        if chance_label.is_some() || self.lines.iter().any(|l| l.label.is_some()) {
            let position = match self.measure {
                m if !m.is_fraction() => SeriesLabelPosition::UpperRight,
                _ => SeriesLabelPosition::LowerRight,
            };
            chart
                .configure_series_labels()
                .position(position)
                .margin(14)
                .legend_area_size(34)
                .label_font((FONT, 14.0))
                .background_style(WHITE.mix(0.92))
                .border_style(BLACK.stroke_width(1))
                .draw()
                .map_err(msg)?;
        }
        Ok(())
    }
}
