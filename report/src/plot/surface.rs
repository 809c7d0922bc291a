//! Snapshots of the wing surface in 3D at several instants.

use super::{
    de, draw_colorbar, font_size, render, text, tick_label, titled, ColorMap, ColorScale, DrawResult, Figure, BAR_W,
};
use crate::output::OutputError;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The displacement of every point at one instant.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceFrame<'a> {
    /// Caption of the view, e.g. `"t = T/4"`.
    pub label: &'a str,
    /// Vertical displacement `z` of each point, metres (or the unit of
    /// [`Surfaces::z_label`]).
    pub z: &'a [f64],
}

/// Wing surface(s) `z(x, y)` at several instants, drawn as shaded meshes in 3D
/// on one common z range (the paper's snapshots at t = 0, T/4, T/2, 3T/4).
#[derive(Clone, Copy, Debug, Default)]
pub struct Surfaces<'a> {
    /// Figure title.
    pub title: &'a str,
    /// Horizontal position of each point, metres: the span `sp` of one wing or
    /// the body-frame `x` of two.
    pub x: &'a [f64],
    /// Chord position `y` of each point, metres (forward is +y).
    pub y: &'a [f64],
    /// Lattice spacing `d`: points `d` apart along x or y are joined in the mesh.
    pub cell: f64,
    /// One view per frame, in a grid of two columns.
    pub frames: &'a [SurfaceFrame<'a>],
    /// Common z range of all views; `None`: `-m..m` with `m` the largest |z|.
    pub z_range: Option<(f64, f64)>,
    /// Closed polygons drawn flat at `z = 0` for reference (the body outline,
    /// the planform).
    pub outlines: &'a [Vec<[f64; 2]>],
    /// Axis labels with units.
    pub x_label: &'a str,
    /// Axis labels with units.
    pub y_label: &'a str,
    /// Axis labels with units; also the colour bar's label.
    pub z_label: &'a str,
}

/// Draws one 3D view per frame of `s` (surface coloured by z on a diverging
/// scale shared by all views, with a colour bar) and writes `stem.svg` and
/// `stem.png`; returns their paths.
pub fn surface_snapshots(stem: &Path, s: &Surfaces<'_>) -> Result<Vec<PathBuf>, OutputError> {
    let fig = SurfaceFigure::new(s)?;
    render(stem, &fig)
}

const VIEW_W: u32 = 640;
const VIEW_H: u32 = 470;
const TITLE_H: u32 = 56;

/// A face of the mesh: three or four point indices.
type Face = Vec<usize>;

struct SurfaceFigure<'a> {
    s: &'a Surfaces<'a>,
    faces: Vec<Face>,
    edges: Vec<(usize, usize)>,
    xr: (f64, f64),
    yr: (f64, f64),
    zr: (f64, f64),
    scale: ColorScale,
}

/// Faces and lone edges of the lattice mesh: each `d x d` square of the lattice
/// with four points is a quadrilateral, with three a triangle (the slanted edge
/// of a triangular planform); neighbours not on any face are joined by a line.
fn mesh(x: &[f64], y: &[f64], cell: f64) -> (Vec<Face>, Vec<(usize, usize)>) {
    let (x0, y0) = (x[0], y[0]);
    let key = |i: usize| (((x[i] - x0) / cell).round() as i64, ((y[i] - y0) / cell).round() as i64);
    let mut at: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for i in 0..x.len() {
        at.entry(key(i)).or_default().push(i);
    }
    // The point at exactly (x_i + dx cells, y_i + dy cells), if any: the key is
    // a guess (points of two wings need not share the lattice offset), the
    // distance check decides.
    let find = |i: usize, dx: i64, dy: i64| -> Option<usize> {
        let (tx, ty) = (x[i] + dx as f64 * cell, y[i] + dy as f64 * cell);
        let (kx, ky) = key(i);
        let tol = 0.25 * cell;
        for ox in -1..=1 {
            for oy in -1..=1 {
                if let Some(c) = at.get(&(kx + dx + ox, ky + dy + oy)) {
                    if let Some(&j) = c.iter().find(|&&j| (x[j] - tx).abs() < tol && (y[j] - ty).abs() < tol) {
                        return Some(j);
                    }
                }
            }
        }
        None
    };
    // Every lattice square with at least three points is a face. A square whose
    // lower-left point is a mass is found from that point; one without it (three
    // points: a triangle) from its upper-right point.
    let mut faces = Vec::new();
    let mut on_face = std::collections::HashSet::new();
    for i in 0..x.len() {
        let (r, u, ru) = (find(i, 1, 0), find(i, 0, 1), find(i, 1, 1));
        let corners: Vec<usize> = [Some(i), r, ru, u].into_iter().flatten().collect();
        if corners.len() >= 3 {
            for k in 0..corners.len() {
                let (a, b) = (corners[k], corners[(k + 1) % corners.len()]);
                on_face.insert((a.min(b), a.max(b)));
            }
            faces.push(corners);
        }
    }
    // Triangles missing their lower-left corner: the square whose lower-left
    // lattice point is not a mass, seen from its upper-right point.
    for i in 0..x.len() {
        let (l, d, ld) = (find(i, -1, 0), find(i, 0, -1), find(i, -1, -1));
        if ld.is_none() {
            if let (Some(l), Some(d)) = (l, d) {
                for (a, b) in [(d, i), (i, l), (l, d)] {
                    on_face.insert((a.min(b), a.max(b)));
                }
                faces.push(vec![d, i, l]);
            }
        }
    }
    let mut edges = Vec::new();
    for i in 0..x.len() {
        for j in [find(i, 1, 0), find(i, 0, 1)].into_iter().flatten() {
            if !on_face.contains(&(i.min(j), i.max(j))) {
                edges.push((i, j));
            }
        }
    }
    (faces, edges)
}

impl<'a> SurfaceFigure<'a> {
    fn new(s: &'a Surfaces<'a>) -> Result<Self, OutputError> {
        let n = s.x.len();
        let bad = |m: String| Err(OutputError::Data(format!("surface plot '{}': {m}", s.title)));
        if n == 0 || s.frames.is_empty() {
            return bad("no points or no frames".into());
        }
        if s.y.len() != n {
            return bad(format!("{n} x but {} y coordinates", s.y.len()));
        }
        if !(s.cell.is_finite() && s.cell > 0.0) {
            return bad(format!("cell size {} is not positive", s.cell));
        }
        if s.x.iter().chain(s.y).any(|v| !v.is_finite()) {
            return bad("a point has a non-finite coordinate".into());
        }
        if let Some(f) = s.frames.iter().find(|f| f.z.len() != n) {
            return bad(format!("frame '{}' has {} values for {n} points", f.label, f.z.len()));
        }
        let zr = match s.z_range {
            Some(r) if r.0.is_finite() && r.1.is_finite() && r.0 < r.1 => r,
            Some(r) => return bad(format!("z range {}..{}", r.0, r.1)),
            None => {
                let m = s.frames.iter().flat_map(|f| f.z).filter(|v| v.is_finite()).fold(0.0f64, |m, v| m.max(v.abs()));
                let m = if m > 0.0 { m } else { 1.0 };
                (-m, m)
            }
        };
        let pad = s.cell / 2.0;
        let xs = s.x.iter().chain(s.outlines.iter().flatten().map(|p| &p[0]));
        let ys = s.y.iter().chain(s.outlines.iter().flatten().map(|p| &p[1]));
        let (Some(xr), Some(yr)) = (super::finite_range(xs), super::finite_range(ys)) else {
            return bad("no finite coordinates".into());
        };
        let (faces, edges) = mesh(s.x, s.y, s.cell);
        Ok(Self {
            s,
            faces,
            edges,
            xr: (xr.0 - pad, xr.1 + pad),
            yr: (yr.0 - pad, yr.1 + pad),
            zr,
            scale: ColorScale::new(zr.0, zr.1, ColorMap::Diverging),
        })
    }

    fn grid(&self) -> (usize, usize) {
        let n = self.s.frames.len();
        let cols = if n == 1 { 1 } else { 2 };
        (n.div_ceil(cols), cols)
    }

    fn draw_view<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, frame: &SurfaceFrame<'_>) -> DrawResult {
        let s = self.s;
        let area = area.titled(frame.label, text(font_size::CAPTION)).map_err(de)?;
        let (x0, x1, y0, y1, z0, z1) = (self.xr.0, self.xr.1, self.yr.0, self.yr.1, self.zr.0, self.zr.1);
        // plotters' 3D charts have y up: (x, z, y) of the model -> (X, Y, Z) of the chart.
        let mut chart = ChartBuilder::on(&area).margin(10).build_cartesian_3d(x0..x1, z0..z1, y0..y1).map_err(de)?;
        // Box proportional to the planform, but never flatter than 1:2 in depth
        // (two wings side by side are much wider than deep), and a height that
        // is a fixed share of it, so that small displacements stay visible.
        let (ex, ey) = (x1 - x0, y1 - y0);
        let (w, h) = area.dim_in_pixel();
        let side = (w.min(h + h / 2) as f64) * 0.66;
        let m = ex.max(ey);
        let (bw, bd) = ((side * ex / m).max(0.5 * side), (side * ey / m).max(0.5 * side));
        // The pixel range first: setting it resets the projection.
        chart.set_3d_pixel_range((bw as i32, (side * 0.35) as i32, bd as i32));
        chart.with_projection(|mut p| {
            p.yaw = 0.6;
            p.pitch = 0.6;
            p.scale = 0.9;
            p.into_matrix()
        });
        let (sx, sy, sz) = ((x1 - x0) / 4.0, (y1 - y0) / 4.0, (z1 - z0) / 4.0);
        let fx = |v: &f64| tick_label(*v, sx);
        let fy = |v: &f64| tick_label(*v, sy);
        let fz = |v: &f64| tick_label(*v, sz);
        chart
            .configure_axes()
            .x_labels(4)
            .y_labels(3)
            .z_labels(4)
            .x_formatter(&fx)
            .y_formatter(&fz)
            .z_formatter(&fy)
            .label_style(text(font_size::TICK - 2))
            .light_grid_style(BLACK.mix(0.04))
            .max_light_lines(2)
            .draw()
            .map_err(de)?;

        // Reference outlines at z = 0, below everything else.
        for o in s.outlines.iter().filter(|o| o.len() >= 2) {
            let mut pts: Vec<(f64, f64, f64)> = o.iter().map(|p| (p[0], 0.0, p[1])).collect();
            pts.push(pts[0]);
            chart.draw_series(std::iter::once(PathElement::new(pts, BLACK.mix(0.6).stroke_width(2)))).map_err(de)?;
        }

        let z = |i: usize| if frame.z[i].is_finite() { frame.z[i].clamp(z0, z1) } else { 0.0 };
        let p3 = |i: usize| (s.x[i], z(i), s.y[i]);
        // Painter's algorithm: farthest faces first.
        let coord = chart.as_coord_spec().clone();
        let depth = |f: &Face| {
            f.iter().map(|&i| coord.projected_depth(&s.x[i], &z(i), &s.y[i]) as f64).sum::<f64>() / f.len() as f64
        };
        let mut order: Vec<(f64, usize)> = self.faces.iter().enumerate().map(|(k, f)| (depth(f), k)).collect();
        order.sort_by(|a, b| b.0.total_cmp(&a.0));
        let edge_style = RGBColor(40, 40, 40).mix(0.7).stroke_width(1);
        for (_, k) in order {
            let f = &self.faces[k];
            let mean = f.iter().map(|&i| frame.z[i]).sum::<f64>() / f.len() as f64;
            let pts: Vec<(f64, f64, f64)> = f.iter().map(|&i| p3(i)).collect();
            let mut closed = pts.clone();
            closed.push(pts[0]);
            chart.draw_series(std::iter::once(Polygon::new(pts, self.scale.color(mean).filled()))).map_err(de)?;
            chart.draw_series(std::iter::once(PathElement::new(closed, edge_style))).map_err(de)?;
        }
        for &(a, b) in &self.edges {
            let c = self.scale.color(0.5 * (frame.z[a] + frame.z[b]));
            chart.draw_series(std::iter::once(PathElement::new(vec![p3(a), p3(b)], c.stroke_width(3)))).map_err(de)?;
        }

        // Axis names (plotters' 3D axes have none), placed in pixels: outside the
        // box, beyond the middle of the lower of the two candidate edges.
        let px = |p: (f64, f64, f64)| {
            let (u, v) = coord.translate(&p);
            (u as f64, v as f64)
        };
        let centre = px((0.5 * (x0 + x1), 0.5 * (z0 + z1), 0.5 * (y0 + y1)));
        let lower = |a: (f64, f64, f64), b: (f64, f64, f64)| if px(a).1 >= px(b).1 { px(a) } else { px(b) };
        let outward = |p: (f64, f64), dist: f64| {
            let (dx, dy) = (p.0 - centre.0, p.1 - centre.1);
            let n = dx.hypot(dy).max(1.0);
            (p.0 + dist * dx / n, p.1 + dist * dy / n)
        };
        let xm = 0.5 * (x0 + x1);
        let ym = 0.5 * (y0 + y1);
        let x_at = outward(lower((xm, z0, y0), (xm, z0, y1)), 52.0);
        let y_at = outward(lower((x0, z0, ym), (x1, z0, ym)), 64.0);
        let corners = [(x0, z1, y0), (x0, z1, y1), (x1, z1, y0), (x1, z1, y1)];
        let top_left = corners.iter().map(|&c| px(c)).fold((f64::INFINITY, 0.0), |a, p| if p.0 < a.0 { p } else { a });
        let z_at = (top_left.0, top_left.1 - 22.0);
        let (bx, by) = area.get_base_pixel();
        let centred = text(font_size::TICK).pos(Pos::new(HPos::Center, VPos::Center));
        for (label, (u, v)) in [(s.x_label, x_at), (s.y_label, y_at), (s.z_label, z_at)] {
            let at = (u.round() as i32 - bx, v.round() as i32 - by);
            area.draw_text(label, &centred, at).map_err(de)?;
        }
        Ok(())
    }
}

impl Figure for SurfaceFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let (rows, cols) = self.grid();
        (VIEW_W * cols as u32 + BAR_W, TITLE_H + VIEW_H * rows as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let body = titled(root, self.s.title)?;
        let (w, _) = body.dim_in_pixel();
        let (views, bar) = body.split_horizontally(w - BAR_W);
        let (rows, cols) = self.grid();
        for (area, frame) in views.split_evenly((rows, cols)).iter().zip(self.s.frames) {
            self.draw_view(area, frame)?;
        }
        // A bar of at most about one view's height, centred.
        let (_, bh) = bar.dim_in_pixel();
        let trim = bh.saturating_sub(VIEW_H) / 2;
        draw_colorbar(&bar.margin(trim, trim, 0, 0), &self.scale, self.s.z_label)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

    fn rect(nx: usize, ny: usize, d: f64) -> (Vec<f64>, Vec<f64>) {
        let (mut x, mut y) = (vec![], vec![]);
        for k in 0..ny {
            for i in 1..=nx {
                x.push(i as f64 * d);
                y.push(-(ny as f64) * d / 2.0 + (k as f64 + 0.5) * d);
            }
        }
        (x, y)
    }

    #[test]
    fn mesh_of_a_rectangle_and_a_triangle() {
        let (x, y) = rect(4, 3, 0.01);
        let (faces, edges) = mesh(&x, &y, 0.01);
        assert_eq!(faces.len(), 3 * 2);
        assert!(faces.iter().all(|f| f.len() == 4));
        assert!(edges.is_empty());
        // A staircase: rows of 3, 2, 1 points make triangles on the diagonal.
        let x = [0.01, 0.02, 0.03, 0.01, 0.02, 0.01];
        let y = [0.0, 0.0, 0.0, 0.01, 0.01, 0.02];
        let (faces, edges) = mesh(&x, &y, 0.01);
        let quads = faces.iter().filter(|f| f.len() == 4).count();
        let tris = faces.iter().filter(|f| f.len() == 3).count();
        assert_eq!((quads, tris), (1, 2), "{faces:?}");
        assert!(edges.is_empty());
        // A single row: no faces, only edges.
        let (faces, edges) = mesh(&[0.01, 0.02, 0.03], &[0.0; 3], 0.01);
        assert!(faces.is_empty());
        assert_eq!(edges.len(), 2);
    }

    #[test]
    fn four_snapshots_of_a_travelling_wave() {
        let d = 0.01;
        let (x, y) = rect(14, 14, d);
        let labels = ["t = 0", "t = T/4", "t = T/2", "t = 3T/4"];
        let zs: Vec<Vec<f64>> = (0..4)
            .map(|q| {
                let t = q as f64 * std::f64::consts::FRAC_PI_2;
                x.iter().zip(&y).map(|(x, y)| 0.2 * x * (t + 2.0 * std::f64::consts::PI * y / 0.14).cos()).collect()
            })
            .collect();
        let frames: Vec<SurfaceFrame> = labels.iter().zip(&zs).map(|(l, z)| SurfaceFrame { label: l, z }).collect();
        let s = Surfaces {
            title: "High-aspect wing, basic gait",
            x: &x,
            y: &y,
            cell: d,
            frames: &frames,
            z_range: None,
            outlines: &[vec![[0.0, -0.07], [0.14, -0.07], [0.14, 0.07], [0.0, 0.07]]],
            x_label: "span sp [m]",
            y_label: "chord y [m]",
            z_label: "z [m]",
        };
        let dir = temp_dir();
        let files = surface_snapshots(&dir.path().join("snap"), &s).unwrap();
        let fig = SurfaceFigure::new(&s).unwrap();
        let m = zs.iter().flatten().fold(0.0f64, |m, z| m.max(z.abs()));
        assert!(m > 0.027 && fig.zr == (-m, m), "{:?}", fig.zr);
        let rgb = check_figure(&files, fig.size(), 100, &["High-aspect wing, basic gait", "t = T/4", "z [m]"]);
        // Both ends of the diverging scale appear (crests and troughs).
        let near = |c: RGBColor| {
            rgb.chunks_exact(3)
                .filter(|p| {
                    (p[0] as i32 - c.0 as i32).abs()
                        + (p[1] as i32 - c.1 as i32).abs()
                        + (p[2] as i32 - c.2 as i32).abs()
                        < 40
                })
                .count()
        };
        assert!(near(ColorMap::Diverging.at(0.0)) > 500 && near(ColorMap::Diverging.at(1.0)) > 500);
        keep(&files);
    }

    #[test]
    fn two_wings_and_body() {
        let d = 0.01;
        let wb = 0.06;
        let (sx, sy) = rect(10, 10, d);
        let mut x: Vec<f64> = sx.iter().map(|s| wb / 2.0 + s).collect();
        x.extend(sx.iter().map(|s| -(wb / 2.0 + s)));
        let mut y = sy.clone();
        y.extend(&sy);
        let z0: Vec<f64> = x.iter().map(|x| 0.1 * x * x.signum() * 0.5).collect();
        let z1: Vec<f64> = x.iter().map(|x| 0.1 * x).collect();
        let frames = [SurfaceFrame { label: "t = 0", z: &z0 }, SurfaceFrame { label: "t = T/4", z: &z1 }];
        let body = vec![[-wb / 2.0, -0.05], [wb / 2.0, -0.05], [wb / 2.0, 0.05], [-wb / 2.0, 0.05]];
        let s = Surfaces {
            title: "Two wings",
            x: &x,
            y: &y,
            cell: d,
            frames: &frames,
            z_range: Some((-0.02, 0.02)),
            outlines: &[body],
            x_label: "x [m]",
            y_label: "y [m]",
            z_label: "z [m]",
        };
        let dir = temp_dir();
        let files = surface_snapshots(&dir.path().join("snap_two"), &s).unwrap();
        let fig = SurfaceFigure::new(&s).unwrap();
        // The two wings do not join across the body: 9 x 9 quads each.
        assert_eq!(fig.faces.len(), 2 * 81);
        check_figure(&files, fig.size(), 50, &["Two wings", "t = T/4"]);
        keep(&files);
        let bad = Surfaces { z_range: Some((1.0, -1.0)), ..s };
        assert!(matches!(surface_snapshots(&dir.path().join("bad"), &bad), Err(OutputError::Data(_))));
    }
}
