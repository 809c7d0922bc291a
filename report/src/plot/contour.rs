//! Colour maps of values over the planform (amplitude and phase contours).

use super::{de, draw_colorbar, font_size, render, text, tick_label, titled, ColorScale, DrawResult, Figure, BAR_W};
use crate::output::OutputError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Where the values of a [`contour_over_planform`] figure sit: the lattice
/// points of one or two wings, seen from above.
#[derive(Clone, Copy, Debug, Default)]
pub struct Planform<'a> {
    /// Horizontal coordinate of each point, metres: the span `sp` for one wing,
    /// or the body-frame `x` for two wings side by side.
    pub x: &'a [f64],
    /// Vertical coordinate of each point, metres: the chord position `y`
    /// (forward, the swimming direction, is up).
    pub y: &'a [f64],
    /// Lattice spacing `d`, metres: each point is drawn as a `d x d` cell centred on it.
    pub cell: f64,
    /// Closed polygons drawn as outlines in the same coordinates (planforms, the body).
    pub outlines: &'a [Vec<[f64; 2]>],
    /// Label of the horizontal axis, with its unit, e.g. `"span sp [m]"`.
    pub x_label: &'a str,
    /// Label of the vertical axis, with its unit, e.g. `"chord y [m]"`.
    pub y_label: &'a str,
}

/// One quantity drawn over the planform, with its own colour bar.
#[derive(Clone, Copy, Debug)]
pub struct ContourPanel<'a> {
    /// Panel title, e.g. `"amplitude |z|"`.
    pub title: &'a str,
    /// Colour-bar label with the unit, e.g. `"amplitude [m]"` or `"phase [2π]"`.
    pub label: &'a str,
    /// One value per point of the [`Planform`]; NaN is drawn grey (no value).
    pub values: &'a [f64],
    /// The colour scale (give the same one to figures that must be comparable).
    pub scale: ColorScale,
}

/// Draws the figure `title` with one panel per entry of `panels` side by side,
/// each a map of its values over the planform (cells of size `d`, equal scales
/// on both axes) with a colour bar; writes `stem.svg` and `stem.png` and
/// returns their paths.
///
/// Used for the amplitude (metres) and phase (units of 2 pi, cyclic colour map,
/// [`ColorScale::phase`]) of a gait, docs/model.md#reporting-conventions.
pub fn contour_over_planform(
    stem: &Path,
    title: &str,
    planform: &Planform<'_>,
    panels: &[ContourPanel<'_>],
) -> Result<Vec<PathBuf>, OutputError> {
    let fig = ContourFigure::new(title, planform, panels, panels.len())?;
    render(stem, &fig)
}

/// As [`contour_over_planform`], with the panels in rows of `columns` (the last row may
/// be shorter): a comparison of two gaits reads best as one row per quantity.
pub fn contour_grid_over_planform(
    stem: &Path,
    title: &str,
    planform: &Planform<'_>,
    panels: &[ContourPanel<'_>],
    columns: usize,
) -> Result<Vec<PathBuf>, OutputError> {
    let fig = ContourFigure::new(title, planform, panels, columns)?;
    render(stem, &fig)
}

// Layout constants (pixels).
const TITLE_H: u32 = 56;
const CAPTION_H: u32 = 40;
const MARGIN: u32 = 16;
const Y_LABEL_AREA: u32 = 92;
const X_LABEL_AREA: u32 = 64;

struct ContourFigure<'a> {
    title: &'a str,
    planform: &'a Planform<'a>,
    panels: &'a [ContourPanel<'a>],
    /// Panels per row (at least 1, at most the number of panels).
    columns: usize,
    /// Data extent drawn: x range, y range.
    xr: (f64, f64),
    yr: (f64, f64),
    /// Plotting-area size of one panel, pixels.
    plot_w: u32,
    plot_h: u32,
}

impl<'a> ContourFigure<'a> {
    fn new(
        title: &'a str,
        planform: &'a Planform<'a>,
        panels: &'a [ContourPanel<'a>],
        columns: usize,
    ) -> Result<Self, OutputError> {
        let n = planform.x.len();
        let bad = |m: String| Err(OutputError::Data(format!("contour plot '{title}': {m}")));
        if n == 0 {
            return bad("no points".into());
        }
        if planform.y.len() != n {
            return bad(format!("{} x but {} y coordinates", n, planform.y.len()));
        }
        if !(planform.cell.is_finite() && planform.cell > 0.0) {
            return bad(format!("cell size {} is not positive", planform.cell));
        }
        if panels.is_empty() {
            return bad("no panel".into());
        }
        if columns == 0 {
            return bad("zero panels per row".into());
        }
        let columns = columns.min(panels.len());
        for p in panels {
            if p.values.len() != n {
                return bad(format!("panel '{}' has {} values for {n} points", p.title, p.values.len()));
            }
            if !p.scale.is_valid() {
                return bad(format!("panel '{}' has colour scale {}..{}", p.title, p.scale.min, p.scale.max));
            }
        }
        let coords_x = planform.x.iter().chain(planform.outlines.iter().flatten().map(|p| &p[0]));
        let coords_y = planform.y.iter().chain(planform.outlines.iter().flatten().map(|p| &p[1]));
        let h = planform.cell / 2.0;
        let (Some(xr), Some(yr)) = (super::finite_range(coords_x), super::finite_range(coords_y)) else {
            return bad("no finite coordinates".into());
        };
        // Half a cell plus a little air around the outermost cells.
        let pad = h + 0.5 * planform.cell;
        let (mut xr, mut yr) = ((xr.0 - pad, xr.1 + pad), (yr.0 - pad, yr.1 + pad));
        // Plotting area with equal metres per pixel on both axes: fix the height,
        // let the width follow, within bounds that keep the figure readable.
        let (ex, ey) = (xr.1 - xr.0, yr.1 - yr.0);
        let mut plot_h = 560.0;
        let mut plot_w = plot_h * ex / ey;
        if plot_w > 900.0 {
            plot_w = 900.0;
            plot_h = (plot_w * ey / ex).max(300.0);
        } else if plot_w < 320.0 {
            plot_w = 320.0;
        }
        // Where the bounds broke the aspect ratio, widen the data range instead.
        let (px, py) = (ex / plot_w, ey / plot_h);
        if px > py {
            let grow = (px * plot_h - ey) / 2.0;
            yr = (yr.0 - grow, yr.1 + grow);
        } else {
            let grow = (py * plot_w - ex) / 2.0;
            xr = (xr.0 - grow, xr.1 + grow);
        }
        Ok(Self {
            title,
            planform,
            panels,
            columns,
            xr,
            yr,
            plot_w: plot_w.round() as u32,
            plot_h: plot_h.round() as u32,
        })
    }

    fn chart_w(&self) -> u32 {
        self.plot_w + Y_LABEL_AREA + 2 * MARGIN
    }

    fn panel_w(&self) -> u32 {
        self.chart_w() + BAR_W
    }

    fn panel_h(&self) -> u32 {
        CAPTION_H + self.plot_h + X_LABEL_AREA + 2 * MARGIN
    }

    fn rows(&self) -> usize {
        self.panels.len().div_ceil(self.columns)
    }

    fn draw_panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, panel: &ContourPanel<'_>) -> DrawResult {
        let area = area.titled(panel.title, text(font_size::CAPTION)).map_err(de)?;
        let (chart_area, bar_area) = area.split_horizontally(self.chart_w());
        let pf = self.planform;
        let mut chart = ChartBuilder::on(&chart_area)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(self.xr.0..self.xr.1, self.yr.0..self.yr.1)
            .map_err(de)?;
        let n_x = (self.plot_w / 90).clamp(3, 10) as usize;
        let n_y = (self.plot_h / 70).clamp(3, 10) as usize;
        let (sx, sy) = ((self.xr.1 - self.xr.0) / n_x as f64, (self.yr.1 - self.yr.0) / n_y as f64);
        let fx = |v: &f64| tick_label(*v, sx);
        let fy = |v: &f64| tick_label(*v, sy);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(n_x)
            .y_labels(n_y)
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .label_style(text(font_size::TICK))
            .x_desc(pf.x_label)
            .y_desc(pf.y_label)
            .axis_desc_style(text(font_size::AXIS))
            .draw()
            .map_err(de)?;
        let h = pf.cell / 2.0;
        chart
            .draw_series(
                pf.x.iter().zip(pf.y).zip(panel.values).filter(|((x, y), _)| x.is_finite() && y.is_finite()).map(
                    |((&x, &y), &v)| Rectangle::new([(x - h, y - h), (x + h, y + h)], panel.scale.color(v).filled()),
                ),
            )
            .map_err(de)?;
        for outline in pf.outlines.iter().filter(|o| o.len() >= 2) {
            let mut pts: Vec<(f64, f64)> = outline.iter().map(|p| (p[0], p[1])).collect();
            pts.push(pts[0]);
            chart.draw_series(std::iter::once(PathElement::new(pts, BLACK.stroke_width(2)))).map_err(de)?;
        }
        draw_colorbar(&bar_area, &panel.scale, panel.label)
    }
}

impl Figure for ContourFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let w = self.panel_w() * self.columns as u32;
        let h = TITLE_H + self.panel_h() * self.rows() as u32;
        (w, h)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let body = titled(root, self.title)?;
        // every panel has the same size, so an even split is the layout
        let cells = body.split_evenly((self.rows(), self.columns));
        for (panel, cell) in self.panels.iter().zip(&cells) {
            self.draw_panel(cell, panel)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::super::ColorMap;
    use super::*;

    /// A triangular planform of docs/model.md#frames-body-and-lattice (tip at span l, root chord l),
    /// spacing d: the lattice points and the polygon, in (span, chord).
    fn triangle(l: f64, d: f64) -> (Vec<f64>, Vec<f64>, Vec<[f64; 2]>) {
        let (mut xs, mut ys) = (vec![], vec![]);
        let rows = (l / d).round() as i64;
        for k in 0..rows {
            let y = -l / 2.0 + (k as f64 + 0.5) * d;
            for i in 1..=rows {
                let x = i as f64 * d;
                // Inside the triangle (0,-l/2), (0,l/2), (l,0): |y| <= (l - x)/2.
                if y.abs() <= (l - x) / 2.0 + 1e-9 * d {
                    xs.push(x);
                    ys.push(y);
                }
            }
        }
        (xs, ys, vec![[0.0, -l / 2.0], [0.0, l / 2.0], [l, 0.0]])
    }

    #[test]
    fn amplitude_and_phase_panels_for_one_wing() {
        let (x, y, poly) = triangle(0.2, 0.01);
        let amp: Vec<f64> = x.iter().zip(&y).map(|(x, y)| 0.01 * (x * x + y * y).sqrt() / 0.2).collect();
        let phase: Vec<f64> = y.iter().zip(&x).map(|(y, x)| (0.3 - 2.0 * y + 0.5 * x).rem_euclid(1.0)).collect();
        let outlines = vec![poly];
        let pf =
            Planform { x: &x, y: &y, cell: 0.01, outlines: &outlines, x_label: "span sp [m]", y_label: "chord y [m]" };
        let panels = [
            ContourPanel {
                title: "amplitude |z|",
                label: "amplitude [m]",
                values: &amp,
                scale: ColorScale::new(0.0, 0.012, ColorMap::Viridis),
            },
            ContourPanel {
                title: "phase arg(z)/2π", label: "phase [2π]", values: &phase, scale: ColorScale::phase()
            },
        ];
        let dir = temp_dir();
        let files = contour_over_planform(&dir.path().join("contour"), "Basic gait, triangle", &pf, &panels).unwrap();
        let fig = ContourFigure::new("Basic gait, triangle", &pf, &panels, panels.len()).unwrap();
        let rgb = check_figure(&files, fig.size(), 50, &["Basic gait, triangle", "amplitude [m]", "phase [2π]"]);
        // The cyclic map's red and the viridis yellow both show up.
        let has = |c: RGBColor| {
            rgb.chunks_exact(3).any(|p| (p[0] as i32 - c.0 as i32).abs() + (p[1] as i32 - c.1 as i32).abs() < 12)
        };
        assert!(has(ColorMap::Viridis.at(1.0)) && has(ColorMap::Cyclic.at(0.0)));
        keep(&files);
    }

    #[test]
    fn two_wings_in_the_body_frame() {
        let (sx, sy, poly) = triangle(0.2, 0.01);
        let wb = 0.06;
        let mut x: Vec<f64> = sx.iter().map(|s| wb / 2.0 + s).collect();
        x.extend(sx.iter().map(|s| -(wb / 2.0 + s)));
        let mut y = sy.clone();
        y.extend(&sy);
        let amp: Vec<f64> = x.iter().map(|x| x.abs()).collect();
        let right: Vec<[f64; 2]> = poly.iter().map(|p| [wb / 2.0 + p[0], p[1]]).collect();
        let left: Vec<[f64; 2]> = poly.iter().map(|p| [-(wb / 2.0 + p[0]), p[1]]).collect();
        let body = vec![[-wb / 2.0, -0.1], [wb / 2.0, -0.1], [wb / 2.0, 0.1], [-wb / 2.0, 0.1]];
        let outlines = vec![right, left, body];
        let pf = Planform { x: &x, y: &y, cell: 0.01, outlines: &outlines, x_label: "x [m]", y_label: "y [m]" };
        let panels = [ContourPanel {
            title: "amplitude",
            label: "amplitude [m]",
            values: &amp,
            scale: ColorScale::new(0.0, 0.25, ColorMap::Viridis),
        }];
        let dir = temp_dir();
        let files = contour_over_planform(&dir.path().join("two"), "Two wings", &pf, &panels).unwrap();
        let fig = ContourFigure::new("Two wings", &pf, &panels, 1).unwrap();
        // A wide figure: two wings and the body side by side.
        let (w, h) = fig.size();
        assert!(w > h);
        check_figure(&files, (w, h), 30, &["Two wings"]);
        keep(&files);
    }

    /// Four panels in rows of two: the figure is two panels wide and two tall, the panels
    /// fill it row by row, and each panel's colours (its cells and its colour bar) stay in
    /// its own quadrant.
    #[test]
    fn panels_in_a_grid_of_rows() {
        let (x, y, poly) = triangle(0.2, 0.01);
        let ones = vec![1.0; x.len()];
        let outlines = vec![poly];
        let pf =
            Planform { x: &x, y: &y, cell: 0.01, outlines: &outlines, x_label: "span sp [m]", y_label: "chord y [m]" };
        let (viridis, diverging) =
            (ColorScale::new(0.0, 1.0, ColorMap::Viridis), ColorScale::new(-1.0, 1.0, ColorMap::Diverging));
        let panel = |title, scale| ContourPanel { title, label: "value", values: &ones, scale };
        // row-major: both viridis panels in the top row (a column-major layout would put
        // them in the left column)
        let panels = [
            panel("top-left-panel", viridis),
            panel("top-right-panel", viridis),
            panel("bottom-left-panel", diverging),
            panel("bottom-right-panel", diverging),
        ];
        let dir = temp_dir();
        let files = contour_grid_over_planform(&dir.path().join("grid"), "Grid", &pf, &panels, 2).unwrap();
        let fig = ContourFigure::new("Grid", &pf, &panels, 2).unwrap();
        let one_row = ContourFigure::new("Grid", &pf, &panels, 4).unwrap();
        let (w, h) = fig.size();
        assert_eq!(2 * w, one_row.size().0);
        assert_eq!(h, TITLE_H + 2 * fig.panel_h());
        let rgb = check_figure(&files, (w, h), 30, &["Grid", "top-left-panel", "bottom-right-panel"]);
        let (yellow, red) = (ColorMap::Viridis.at(1.0), ColorMap::Diverging.at(1.0));
        let near = |p: &[u8], c: RGBColor| {
            (p[0] as i32 - c.0 as i32).abs() + (p[1] as i32 - c.1 as i32).abs() + (p[2] as i32 - c.2 as i32).abs() < 12
        };
        let row_split = (TITLE_H + fig.panel_h()) as usize;
        let (w, h) = (w as usize, h as usize);
        let quadrant_has = |right: bool, bottom: bool, c: RGBColor| {
            (0..h).filter(|r| (*r >= row_split) == bottom).any(|r| {
                (0..w).filter(|q| (*q >= w / 2) == right).any(|q| near(&rgb[3 * (r * w + q)..3 * (r * w + q) + 3], c))
            })
        };
        for right in [false, true] {
            assert!(quadrant_has(right, false, yellow) && !quadrant_has(right, false, red));
            assert!(quadrant_has(right, true, red) && !quadrant_has(right, true, yellow));
        }
        assert!(contour_grid_over_planform(&dir.path().join("none"), "Grid", &pf, &panels, 0).is_err());
        keep(&files);
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let x = [0.01, 0.02];
        let y = [0.0, 0.0];
        let v = [1.0];
        let pf = Planform { x: &x, y: &y, cell: 0.01, outlines: &[], x_label: "x", y_label: "y" };
        let panel = ContourPanel { title: "t", label: "l", values: &v, scale: ColorScale::phase() };
        let dir = temp_dir();
        let stem = dir.path().join("bad");
        assert!(matches!(contour_over_planform(&stem, "t", &pf, &[panel]), Err(OutputError::Data(_))));
        let v2 = [1.0, 2.0];
        let flat = ContourPanel { values: &v2, scale: ColorScale::new(1.0, 1.0, ColorMap::Viridis), ..panel };
        assert!(contour_over_planform(&stem, "t", &pf, &[flat]).is_err());
        let zero = Planform { cell: 0.0, ..pf };
        assert!(contour_over_planform(&stem, "t", &zero, &[ContourPanel { values: &v2, ..panel }]).is_err());
        assert!(!stem.with_extension("svg").exists());
    }
}
