//! A heat map over a two-parameter grid (a sweep's recorded value per point): one coloured
//! cell per grid point, the grid values as tick labels, a colour bar; NaN cells grey.

use super::{
    de, draw_colorbar, finite_range, font_size, render, text, tick_label, titled, ColorMap, ColorScale, DrawResult,
    Figure, BAR_W,
};
use crate::output::OutputError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// What a heat map shows.
#[derive(Clone, Debug)]
pub struct HeatMap<'a> {
    /// Title at the top.
    pub title: &'a str,
    /// The horizontal parameter's name and its grid values.
    pub x_label: &'a str,
    /// Grid values along x, in order.
    pub x: &'a [f64],
    /// The vertical parameter's name.
    pub y_label: &'a str,
    /// Grid values along y, in order.
    pub y: &'a [f64],
    /// `values[i * x.len() + j]` at `(x[j], y[i])`; NaN where there is no value.
    pub values: &'a [f64],
    /// The colour bar's label (the quantity and its unit).
    pub value_label: &'a str,
}

struct HeatFigure<'a> {
    h: &'a HeatMap<'a>,
    scale: ColorScale,
}

impl Figure for HeatFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (960, 720)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let h = self.h;
        let area = titled(root, h.title)?;
        let (w, _) = area.dim_in_pixel();
        let (plot, bar) = area.split_horizontally(w.saturating_sub(BAR_W));
        let (nx, ny) = (h.x.len(), h.y.len());
        let mut chart = ChartBuilder::on(&plot)
            .margin(16)
            .x_label_area_size(60)
            .y_label_area_size(90)
            // a segmented range a..b has b - a + 1 segments: one per grid value here
            .build_cartesian_2d((0..nx as i32 - 1).into_segmented(), (0..ny as i32 - 1).into_segmented())
            .map_err(de)?;
        // a grid value under the centre of its cell, nothing elsewhere
        let label_of = |values: &[f64], v: &SegmentValue<i32>| match v {
            SegmentValue::CenterOf(i) if (*i as usize) < values.len() => {
                let step = if values.len() > 1 {
                    (values[values.len() - 1] - values[0]).abs() / values.len() as f64
                } else {
                    values[0].abs()
                };
                tick_label(values[*i as usize], step)
            }
            _ => String::new(),
        };
        let fx = |v: &SegmentValue<i32>| label_of(h.x, v);
        let fy = |v: &SegmentValue<i32>| label_of(h.y, v);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(nx)
            .y_labels(ny)
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .x_label_style(text(font_size::TICK))
            .y_label_style(text(font_size::TICK))
            .x_desc(h.x_label)
            .y_desc(h.y_label)
            .axis_desc_style(text(font_size::AXIS))
            .draw()
            .map_err(de)?;
        chart
            .draw_series((0..ny).flat_map(|i| {
                (0..nx).map(move |j| {
                    let v = h.values.get(i * nx + j).copied().unwrap_or(f64::NAN);
                    let (x0, y0) = (SegmentValue::Exact(j as i32), SegmentValue::Exact(i as i32));
                    let (x1, y1) = (SegmentValue::Exact(j as i32 + 1), SegmentValue::Exact(i as i32 + 1));
                    Rectangle::new([(x0, y0), (x1, y1)], self.scale.color(v).filled())
                })
            }))
            .map_err(de)?;
        draw_colorbar(&bar, &self.scale, h.value_label)
    }
}

/// Draws `h` to `stem.svg` and `stem.png`; returns the paths. A map without any finite
/// value is drawn grey with a unit scale.
pub fn heat_map(stem: &Path, h: &HeatMap<'_>) -> Result<Vec<PathBuf>, OutputError> {
    let (lo, hi) = finite_range(h.values.iter()).unwrap_or((0.0, 1.0));
    render(stem, &HeatFigure { h, scale: ColorScale::new(lo, hi, ColorMap::Viridis) })
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{check_figure, temp_dir};
    use super::*;

    #[test]
    fn a_heat_map_draws_every_cell_and_its_labels() {
        let dir = temp_dir();
        let x = [0.1, 0.12, 0.14];
        let y = [0.1, 0.2];
        let values = [1.0, 2.0, 3.0, 4.0, f64::NAN, 6.0];
        let h = HeatMap {
            title: "gamma* over span and root chord",
            x_label: "l_w [m]",
            x: &x,
            y_label: "l_b [m]",
            y: &y,
            values: &values,
            value_label: "gait.gamma",
        };
        let files = heat_map(&dir.path().join("heat"), &h).expect("figure");
        // six cells (five colours and the grey of NaN) plus axes and the bar
        check_figure(&files, (960, 720), 6, &["gamma* over span and root chord", "l_w [m]", "0.12"]);
    }
}
