//! Line plots: several named series, gaps, log axes, marked points.

use super::{de, finite_range, font_size, render, text, tick_label, titled, widen, DrawResult, Figure};
use crate::output::OutputError;
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A line through the points.
    Line,
    /// A dashed line through the points (a second family of curves).
    Dashed,
    /// Markers at the points, no line.
    Points,
    /// A line with a marker at every point.
    LinePoints,
}

/// One named curve `y(x)`.
///
/// Points whose `y` (or `x`) is NaN or infinite are gaps: the line is broken
/// there (an infeasible frequency of gamma(w), for instance). On a logarithmic
/// axis, non-positive values are gaps as well.
#[derive(Clone, Copy, Debug)]
pub struct Series<'a> {
    /// Legend entry.
    pub name: &'a str,
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates, one per abscissa.
    pub y: &'a [f64],
    /// Line, dashed line, points or both.
    pub style: SeriesStyle,
}

/// A special point, drawn as a black-edged marker with its label next to it
/// and in the legend (the global optimum, the crossing of two branches).
#[derive(Clone, Copy, Debug)]
pub struct Marker<'a> {
    /// Label, e.g. `"optimum ω = 3.91 rad/s"`.
    pub label: &'a str,
    /// Position.
    pub x: f64,
    /// Position.
    pub y: f64,
}

/// A line plot: title, axis labels with units, series and markers. `Default`
/// is an empty plot with linear axes, for `..Default::default()`.
#[derive(Clone, Copy, Debug, Default)]
pub struct LinePlot<'a> {
    /// Figure title.
    pub title: &'a str,
    /// Horizontal axis label with unit, e.g. `"ω [rad/s]"`.
    pub x_label: &'a str,
    /// Vertical axis label with unit, e.g. `"γ [N² m²]"`.
    pub y_label: &'a str,
    /// The curves.
    pub series: &'a [Series<'a>],
    /// Special points.
    pub markers: &'a [Marker<'a>],
    /// Logarithmic horizontal axis.
    pub log_x: bool,
    /// Logarithmic vertical axis.
    pub log_y: bool,
    /// Horizontal range; `None`: that of the data.
    pub x_range: Option<(f64, f64)>,
    /// Vertical range; `None`: that of the data, with a margin.
    pub y_range: Option<(f64, f64)>,
}

/// Draws `plot` and writes `stem.svg` and `stem.png`; returns their paths.
/// Fails (without writing) when a series has `x` and `y` of different lengths,
/// when there is nothing finite to draw and no range is given, or when a range
/// on a logarithmic axis is not positive.
pub fn line_plot(stem: &Path, plot: &LinePlot<'_>) -> Result<Vec<PathBuf>, OutputError> {
    let fig = LineFigure::new(plot)?;
    render(stem, &fig)
}

/// Colour-blind-safe palette (Okabe and Ito), black left out for the markers.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
];

const MARKER_COLORS: [RGBColor; 3] = [RGBColor(0, 0, 0), RGBColor(200, 30, 30), RGBColor(240, 228, 66)];

struct LineFigure<'a> {
    plot: &'a LinePlot<'a>,
    xr: (f64, f64),
    yr: (f64, f64),
}

fn usable(v: f64, log: bool) -> bool {
    v.is_finite() && (!log || v > 0.0)
}

/// Data range of the usable values, with a relative margin on a linear axis and
/// a multiplicative one on a log axis.
fn auto_range<'a, I: Iterator<Item = &'a f64>>(values: I, log: bool, margin: f64) -> Option<(f64, f64)> {
    if log {
        let (lo, hi) = finite_range(values.filter(|v| **v > 0.0))?;
        let (lo, hi) = if lo > 0.0 { (lo, hi) } else { (hi / 10.0, hi) };
        let f = (hi / lo).powf(margin).max(1.0 + 1e-9);
        if hi / lo < 1.0 + 1e-12 {
            return Some((lo / 2.0, hi * 2.0));
        }
        Some((lo / f, hi * f))
    } else {
        let (lo, hi) = finite_range(values)?;
        let pad = (hi - lo) * margin;
        Some((lo - pad, hi + pad))
    }
}

impl<'a> LineFigure<'a> {
    fn new(plot: &'a LinePlot<'a>) -> Result<Self, OutputError> {
        let bad = |m: String| Err(OutputError::Data(format!("line plot '{}': {m}", plot.title)));
        for s in plot.series {
            if s.x.len() != s.y.len() {
                return bad(format!("series '{}' has {} x and {} y values", s.name, s.x.len(), s.y.len()));
            }
        }
        // Only points that can be drawn on both axes decide the ranges.
        let pts = || {
            plot.series
                .iter()
                .flat_map(|s| s.x.iter().zip(s.y))
                .chain(plot.markers.iter().map(|m| (&m.x, &m.y)))
                .filter(|(x, y)| usable(**x, plot.log_x) && usable(**y, plot.log_y))
        };
        let check = |r: (f64, f64), log: bool, axis: &str| -> Result<(f64, f64), OutputError> {
            if !(r.0.is_finite() && r.1.is_finite() && r.0 < r.1) || (log && r.0 <= 0.0) {
                return Err(OutputError::Data(format!(
                    "line plot '{}': {axis} range {}..{} cannot be drawn{}",
                    plot.title,
                    r.0,
                    r.1,
                    if log { " on a log axis" } else { "" }
                )));
            }
            Ok(r)
        };
        let xr = match plot.x_range {
            Some(r) => r,
            None => match auto_range(pts().map(|p| p.0), plot.log_x, 0.0) {
                Some(r) if plot.log_x => r,
                Some(r) => widen(r.0, r.1),
                None => return bad("nothing finite to draw and no x range".into()),
            },
        };
        let yr = match plot.y_range {
            Some(r) => r,
            None => match auto_range(pts().map(|p| p.1), plot.log_y, 0.05) {
                Some(r) if plot.log_y => r,
                Some(r) => widen(r.0, r.1),
                None => return bad("nothing finite to draw and no y range".into()),
            },
        };
        Ok(Self { plot, xr: check(xr, plot.log_x, "x")?, yr: check(yr, plot.log_y, "y")? })
    }

    /// The corner of the plot with the fewest data points, where the legend
    /// hides the least (upper right on a tie).
    fn legend_corner(&self) -> SeriesLabelPosition {
        let p = self.plot;
        let norm = |v: f64, r: (f64, f64), log: bool| {
            if log {
                (v.ln() - r.0.ln()) / (r.1.ln() - r.0.ln())
            } else {
                (v - r.0) / (r.1 - r.0)
            }
        };
        let pts: Vec<(f64, f64)> = p
            .series
            .iter()
            .flat_map(|s| s.x.iter().zip(s.y))
            .filter(|(x, y)| usable(**x, p.log_x) && usable(**y, p.log_y))
            .map(|(&x, &y)| (norm(x, self.xr, p.log_x), norm(y, self.yr, p.log_y)))
            .collect();
        // Legend boxes take roughly this share of the plot from a corner.
        let (fx, fy) = (0.35, 0.3);
        let count = |right: bool, top: bool| {
            pts.iter()
                .filter(|(u, v)| {
                    let inx = if right { *u >= 1.0 - fx } else { *u <= fx };
                    let iny = if top { *v >= 1.0 - fy } else { *v <= fy };
                    inx && iny
                })
                .count()
        };
        [
            (SeriesLabelPosition::UpperRight, count(true, true)),
            (SeriesLabelPosition::UpperLeft, count(false, true)),
            (SeriesLabelPosition::LowerRight, count(true, false)),
            (SeriesLabelPosition::LowerLeft, count(false, false)),
        ]
        .into_iter()
        .min_by_key(|c| c.1)
        .map_or(SeriesLabelPosition::UpperRight, |c| c.0)
    }

    fn draw_chart<DB, X, Y>(&self, area: &DrawingArea<DB, Shift>, x_spec: X, y_spec: Y) -> DrawResult
    where
        DB: DrawingBackend,
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
        Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let p = self.plot;
        let mut chart = ChartBuilder::on(area)
            .margin(20)
            .margin_right(36)
            .x_label_area_size(70)
            .y_label_area_size(110)
            .build_cartesian_2d(x_spec, y_spec)
            .map_err(de)?;
        let step_of = |r: (f64, f64), log: bool| if log { 0.0 } else { (r.1 - r.0) / 10.0 };
        let (sx, sy) = (step_of(self.xr, p.log_x), step_of(self.yr, p.log_y));
        let fx = move |v: &f64| if p.log_x { log_label(*v) } else { tick_label(*v, sx) };
        let fy = move |v: &f64| if p.log_y { log_label(*v) } else { tick_label(*v, sy) };
        chart
            .configure_mesh()
            .x_labels(10)
            .y_labels(10)
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .label_style(text(font_size::TICK))
            .x_desc(p.x_label)
            .y_desc(p.y_label)
            .axis_desc_style(text(font_size::AXIS))
            .bold_line_style(BLACK.mix(0.15))
            .light_line_style(BLACK.mix(0.05))
            .draw()
            .map_err(de)?;

        for (si, s) in p.series.iter().enumerate() {
            let color = PALETTE[si % PALETTE.len()];
            let line_style = color.stroke_width(3);
            let mut labelled = false;
            for run in drawable_runs(s, p.log_x, p.log_y).iter().filter(|r| !r.is_empty()) {
                let anno = match s.style {
                    SeriesStyle::Line | SeriesStyle::LinePoints => {
                        chart.draw_series(LineSeries::new(run.iter().copied(), line_style)).map_err(de)?
                    }
                    SeriesStyle::Dashed => {
                        chart.draw_series(DashedLineSeries::new(run.iter().copied(), 12, 7, line_style)).map_err(de)?
                    }
                    SeriesStyle::Points => {
                        chart.draw_series(run.iter().map(|&c| Circle::new(c, 4, color.filled()))).map_err(de)?
                    }
                };
                if !labelled {
                    labelled = true;
                    let style = s.style;
                    anno.label(s.name).legend(move |(x, y)| match style {
                        SeriesStyle::Points => Circle::new((x + 12, y), 5, color.filled()).into_dyn(),
                        _ => PathElement::new(vec![(x, y), (x + 24, y)], line_style).into_dyn(),
                    });
                }
                if s.style == SeriesStyle::LinePoints {
                    chart.draw_series(run.iter().map(|&c| Circle::new(c, 3, color.filled()))).map_err(de)?;
                }
            }
        }

        for (mi, m) in p.markers.iter().enumerate() {
            if !(usable(m.x, p.log_x) && usable(m.y, p.log_y)) {
                continue;
            }
            let fill = MARKER_COLORS[mi % MARKER_COLORS.len()];
            let shape = move |c: (f64, f64)| {
                EmptyElement::at(c)
                    + Circle::new((0, 0), 9, fill.filled())
                    + Circle::new((0, 0), 9, BLACK.stroke_width(2))
            };
            chart.draw_series(std::iter::once(shape((m.x, m.y)))).map_err(de)?.label(m.label).legend(move |(x, y)| {
                EmptyElement::at((x + 12, y))
                    + Circle::new((0, 0), 7, fill.filled())
                    + Circle::new((0, 0), 7, BLACK.stroke_width(2))
            });
            // The label beside the point, so that the figure reads without the legend.
            let label = EmptyElement::at((m.x, m.y)) + Text::new(m.label.to_string(), (12, -26), text(font_size::TICK));
            chart.draw_series(std::iter::once(label)).map_err(de)?;
        }

        if !p.series.is_empty() || !p.markers.is_empty() {
            chart
                .configure_series_labels()
                .position(self.legend_corner())
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.5))
                .label_font(text(font_size::TICK))
                .margin(12)
                .draw()
                .map_err(de)?;
        }
        Ok(())
    }
}

/// Runs of consecutive drawable points of `s` (finite, and positive on a log axis); a gap
/// starts a new run, so that a line is broken where the data is missing.
fn drawable_runs(s: &Series<'_>, log_x: bool, log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = vec![vec![]];
    for (&x, &y) in s.x.iter().zip(s.y) {
        if usable(x, log_x) && usable(y, log_y) {
            if let Some(r) = runs.last_mut() {
                r.push((x, y));
            }
        } else if runs.last().is_some_and(|r| !r.is_empty()) {
            runs.push(vec![]);
        }
    }
    runs
}

/// Labelled and grid-only ticks of a log axis over `lo..hi`: decades, or
/// 1-2-5 (1 to 9) steps when that many decades would give fewer than four labels.
fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let (d0, d1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let ticks = |mults: &[f64]| -> Vec<f64> {
        (d0..=d1)
            .flat_map(|d| mults.iter().map(move |m| m * 10f64.powi(d)))
            .filter(|v| *v >= lo * (1.0 - 1e-12) && *v <= hi * (1.0 + 1e-12))
            .collect()
    };
    let all = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
    let mut bold = ticks(&[1.0]);
    if bold.len() < 4 {
        bold = ticks(&[1.0, 2.0, 5.0]);
    }
    if bold.len() < 4 {
        bold = ticks(&all);
    }
    // Grid lines at every 1..9 multiple while there are not too many decades.
    let light = if d1 - d0 <= 6 { ticks(&all) } else { bold.clone() };
    (bold, light)
}

/// Tick label on a log axis: plain numbers for moderate magnitudes, else exponent form.
fn log_label(v: f64) -> String {
    if v <= 0.0 {
        return String::new();
    }
    if (1e-3..1e5).contains(&v) {
        let decimals = (-(v.log10().floor())).max(0.0) as usize;
        let s = format!("{v:.decimals$}");
        // Key points of a log axis are round numbers; avoid "2.0000".
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.0e}")
    }
}

impl Figure for LineFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 720)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let area = titled(root, self.plot.title)?;
        let (x0, x1, y0, y1) = (self.xr.0, self.xr.1, self.yr.0, self.yr.1);
        let log = |lo: f64, hi: f64| {
            let (bold, light) = log_ticks(lo, hi);
            (lo..hi).log_scale().with_key_points(bold).with_light_points(light)
        };
        match (self.plot.log_x, self.plot.log_y) {
            (false, false) => self.draw_chart(&area, x0..x1, y0..y1),
            (true, false) => self.draw_chart(&area, log(x0, x1), y0..y1),
            (false, true) => self.draw_chart(&area, x0..x1, log(y0, y1)),
            (true, true) => self.draw_chart(&area, log(x0, x1), log(y0, y1)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

    #[test]
    fn gamma_curve_with_branches_gaps_and_markers() {
        let w: Vec<f64> = (0..200).map(|i| 0.2 * (250.0f64).powf(i as f64 / 199.0)).collect();
        // Two made-up branches with an infeasible stretch at low frequency.
        let sym: Vec<f64> =
            w.iter().map(|&w| if w < 0.5 { f64::INFINITY } else { 1e-3 * (1.0 + (w - 4.0).powi(2)) }).collect();
        let anti: Vec<f64> =
            w.iter().map(|&w| if w < 0.4 { f64::NAN } else { 1e-3 * (2.0 + 0.5 * (w - 8.0).powi(2)) }).collect();
        let series = [
            Series { name: "symmetric", x: &w, y: &sym, style: SeriesStyle::Line },
            Series { name: "antisymmetric", x: &w, y: &anti, style: SeriesStyle::Dashed },
        ];
        let markers =
            [Marker { label: "optimum ω = 4", x: 4.0, y: 1e-3 }, Marker { label: "crossing", x: 5.5, y: 3.2e-3 }];
        let plot = LinePlot {
            title: "Actuation effort γ(ω)",
            x_label: "ω [rad/s]",
            y_label: "γ [N² m²]",
            series: &series,
            markers: &markers,
            log_x: true,
            log_y: true,
            x_range: None,
            y_range: None,
        };
        let dir = temp_dir();
        let files = line_plot(&dir.path().join("gamma"), &plot).unwrap();
        let rgb = check_figure(&files, (1100, 720), 10, &["Actuation effort γ(ω)", "symmetric", "optimum ω = 4"]);
        // Both series colours are present.
        for c in &PALETTE[..2] {
            assert!(rgb.chunks_exact(3).any(|p| (p[0], p[1], p[2]) == (c.0, c.1, c.2)), "{c:?} missing");
        }
        keep(&files);
    }

    #[test]
    fn velocity_against_time_linear_axes() {
        let t: Vec<f64> = (0..400).map(|i| i as f64 * 0.01).collect();
        let v1: Vec<f64> = t.iter().map(|t| 0.4 * (1.0 - (-t).exp()) + 0.02 * (8.0 * t).sin()).collect();
        let v2: Vec<f64> = t.iter().map(|t| 0.35 * (1.0 - (-t).exp())).collect();
        let target = vec![0.4; t.len()];
        let series = [
            Series { name: "reduced (10)", x: &t, y: &v1, style: SeriesStyle::Line },
            Series { name: "nonlinear (6)", x: &t, y: &v2, style: SeriesStyle::LinePoints },
            Series { name: "target v_y", x: &t, y: &target, style: SeriesStyle::Dashed },
        ];
        let plot = LinePlot {
            title: "Forward velocity",
            x_label: "t [s]",
            y_label: "v_y [m/s]",
            series: &series,
            markers: &[],
            log_x: false,
            log_y: false,
            x_range: None,
            y_range: Some((0.0, 0.5)),
        };
        let dir = temp_dir();
        let files = line_plot(&dir.path().join("velocity"), &plot).unwrap();
        check_figure(&files, (1100, 720), 10, &["Forward velocity", "t [s]", "v_y [m/s]"]);
        keep(&files);
    }

    #[test]
    fn bad_input_is_an_error() {
        let dir = temp_dir();
        let stem = dir.path().join("bad");
        let mismatch = [Series { name: "a", x: &[1.0, 2.0], y: &[1.0], style: SeriesStyle::Line }];
        let plot = LinePlot { title: "t", series: &mismatch, ..Default::default() };
        assert!(matches!(line_plot(&stem, &plot), Err(OutputError::Data(_))));
        // Non-positive x on a log axis: nothing to draw.
        let nothing = [Series { name: "a", x: &[-1.0, 0.0], y: &[1.0, 2.0], style: SeriesStyle::Line }];
        let plot = LinePlot { title: "t", series: &nothing, log_x: true, ..Default::default() };
        assert!(matches!(line_plot(&stem, &plot), Err(OutputError::Data(_))));
        let neg = LinePlot { x_range: Some((-1.0, 1.0)), ..plot };
        assert!(line_plot(&stem, &neg).is_err());
        // Nothing was written by the failed calls.
        assert!(!dir.path().join("bad.svg").exists() && !dir.path().join("bad.png").exists());
        // An empty plot with explicit ranges is drawable.
        let empty =
            LinePlot { title: "empty", x_range: Some((0.0, 1.0)), y_range: Some((0.0, 1.0)), ..Default::default() };
        assert_eq!(line_plot(&stem, &empty).unwrap().len(), 2);
    }

    #[test]
    fn log_ticks_cover_the_range() {
        let (bold, light) = log_ticks(0.2, 50.0);
        assert_eq!(bold, vec![0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0]);
        assert!(light.len() > bold.len());
        let (bold, _) = log_ticks(1e-6, 1.0);
        assert_eq!(bold.len(), 7);
        let (bold, _) = log_ticks(2.5, 8.5);
        assert_eq!(bold, vec![3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
    }

    #[test]
    fn log_labels_are_round() {
        assert_eq!(log_label(0.2), "0.2");
        assert_eq!(log_label(2.0), "2");
        assert_eq!(log_label(50.0), "50");
        assert_eq!(log_label(1e-6), "1e-6");
    }
}
