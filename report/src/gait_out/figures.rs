//! The figures of a gait: amplitude and phase over the planform, snapshots of the surface
//! over one period, the body angles, and the cost curve of a search. The drawing helpers are
//! shared with the study of `wingc reproduce`, which adds its own titles and scales.

use crate::error::ReportError;
use crate::output::{format_f64, OutputDir};
use crate::plot::{
    contour_over_planform, line_plot, surface_snapshots, ColorMap, ColorScale, ContourPanel, LinePlot, Marker,
    PlanformLayout, Series, SeriesStyle, SurfaceFrame, Surfaces,
};
use std::f64::consts::PI;
use std::ops::Range;
use std::path::{Path, PathBuf};
use wing_runtime::gait::{Curve, GaitResult, GaitSystem};
use wing_runtime::geometry::Angle;

/// Labels of the four snapshots a gait result carries (t = 0, T/4, T/2, 3T/4).
pub const SNAPSHOT_LABELS: [&str; 4] = ["t = 0", "t = T/4", "t = T/2", "t = 3T/4"];

/// Samples per period of the body-angle curves.
const ANGLE_SAMPLES: usize = 200;

/// The masses drawn and where: a single wing in its own span/chord frame (a model with one
/// wing), else every mass in the body frame seen from above.
pub struct GaitView {
    /// Positions and outlines of the drawn masses.
    pub layout: PlanformLayout,
    /// Their indices in theta.
    pub masses: Range<usize>,
}

impl GaitView {
    /// The view that fits `sys`'s geometry (see the type docs).
    pub fn of(sys: &GaitSystem) -> Self {
        let g = &sys.geometry;
        match (g.wings.len(), PlanformLayout::wing(g, 0)) {
            (1, Some(layout)) => {
                let w = &g.wings[0];
                GaitView { layout, masses: w.first_mass..w.first_mass + w.n_masses }
            }
            _ => GaitView { layout: PlanformLayout::body_frame(g), masses: 0..g.n_masses() },
        }
    }

    /// Whether the view is a single wing's (else the body frame).
    pub fn is_single_wing(&self) -> bool {
        self.layout.x_label.starts_with("span")
    }
}

/// Amplitude (on `amp_scale`) and phase of the masses of `view` over the planform.
pub fn draw_contours(
    stem: &Path,
    title: &str,
    view: &GaitView,
    r: &GaitResult,
    amp_scale: ColorScale,
) -> Result<Vec<PathBuf>, ReportError> {
    let masses = &r.theta.masses[view.masses.clone()];
    let amp: Vec<f64> = masses.iter().map(|m| m.value.amplitude).collect();
    let phase: Vec<f64> = masses.iter().map(|m| m.value.phase).collect();
    let panels = [
        ContourPanel { title: "amplitude |z|", label: "amplitude [m]", values: &amp, scale: amp_scale },
        ContourPanel { title: "phase arg(z)/2π", label: "phase [2π]", values: &phase, scale: ColorScale::phase() },
    ];
    Ok(contour_over_planform(stem, title, &view.layout.planform(), &panels)?)
}

/// The surface of the masses of `view` at the gait's four snapshots (`z_range`: common
/// vertical range, `None`: the data's).
pub fn draw_snapshots(
    stem: &Path,
    title: &str,
    view: &GaitView,
    r: &GaitResult,
    z_range: Option<(f64, f64)>,
) -> Result<Vec<PathBuf>, ReportError> {
    let snaps: Vec<Vec<f64>> = r.theta.snapshots.iter().map(|s| s.theta[view.masses.clone()].to_vec()).collect();
    let frames: Vec<SurfaceFrame> =
        snaps.iter().zip(SNAPSHOT_LABELS).map(|(z, label)| SurfaceFrame { label, z }).collect();
    let l = &view.layout;
    let (x_label, y_label) =
        if view.is_single_wing() { ("span sp [m]", "chord y [m]") } else { ("body x [m]", "body y [m]") };
    let surfaces = Surfaces {
        title,
        x: &l.x,
        y: &l.y,
        cell: l.cell,
        frames: &frames,
        z_range,
        outlines: &l.outlines,
        x_label,
        y_label,
        z_label: "z [m]",
    };
    Ok(surface_snapshots(stem, &surfaces)?)
}

/// Body roll and pitch over one period, in degrees, for each `(label, gait)`; `None` when
/// no gait has those angles (rotation fixed).
pub fn draw_body_angles(
    stem: &Path,
    title: &str,
    gaits: &[(String, &GaitResult)],
) -> Result<Option<Vec<PathBuf>>, ReportError> {
    let t: Vec<f64> = (0..=ANGLE_SAMPLES).map(|i| i as f64 / ANGLE_SAMPLES as f64).collect();
    let mut names = Vec::new();
    let mut ys = Vec::new();
    for (label, r) in gaits {
        for angle in [Angle::Roll, Angle::Pitch] {
            if let Some(a) = r.theta.angles.iter().find(|a| a.name == angle) {
                let (amp, ph) = (a.value.amplitude, a.value.phase);
                ys.push(t.iter().map(|s| (amp * (2.0 * PI * (s + ph)).cos()).to_degrees()).collect::<Vec<f64>>());
                names.push(if label.is_empty() { angle.to_string() } else { format!("{angle}, {label}") });
            }
        }
    }
    if ys.is_empty() {
        return Ok(None);
    }
    let styles = [SeriesStyle::Line, SeriesStyle::Dashed];
    let series: Vec<Series> = names
        .iter()
        .zip(&ys)
        .enumerate()
        .map(|(i, (name, y))| Series { name, x: &t, y, style: styles[i % 2] })
        .collect();
    let plot = LinePlot {
        title,
        x_label: "t / T",
        y_label: "angle [deg]",
        series: &series,
        x_range: Some((0.0, 1.0)),
        ..Default::default()
    };
    Ok(Some(line_plot(stem, &plot)?))
}

/// gamma(w) of a search (vertical axis `y_label`), per branch, with `markers` (the optimum, studied frequencies) and
/// the branch crossings `(w, gamma)` as points.
pub fn draw_gamma_curve(
    stem: &Path,
    title: &str,
    y_label: &str,
    curve: &Curve,
    crossings: &[(f64, f64)],
    markers: &[Marker<'_>],
) -> Result<Vec<PathBuf>, ReportError> {
    let w: Vec<f64> = curve.points.iter().map(|p| p.omega).collect();
    let nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let gs: Vec<f64> = curve.points.iter().map(|p| nan(p.gamma_sym)).collect();
    let ga: Vec<f64> = curve.points.iter().map(|p| nan(p.gamma_anti)).collect();
    let gf: Vec<f64> = curve.points.iter().map(|p| nan(p.gamma)).collect();
    let cx: Vec<f64> = crossings.iter().map(|c| c.0).collect();
    let cy: Vec<f64> = crossings.iter().map(|c| c.1).collect();
    let mut series = Vec::new();
    if gs.iter().any(|v| v.is_finite()) {
        series.push(Series { name: "symmetric branch γ_sym(ω)", x: &w, y: &gs, style: SeriesStyle::Line });
    }
    if ga.iter().any(|v| v.is_finite()) {
        series.push(Series { name: "antisymmetric branch γ_anti(ω)", x: &w, y: &ga, style: SeriesStyle::Dashed });
    }
    if gf.iter().any(|v| v.is_finite()) {
        series.push(Series { name: "all inputs γ(ω)", x: &w, y: &gf, style: SeriesStyle::Line });
    }
    if !cx.is_empty() {
        series.push(Series { name: "branch crossings", x: &cx, y: &cy, style: SeriesStyle::Points });
    }
    let plot = LinePlot {
        title,
        x_label: "ω [rad/s]",
        y_label,
        series: &series,
        markers,
        log_x: true,
        log_y: true,
        x_range: Some((curve.lo, curve.hi)),
        ..Default::default()
    };
    Ok(line_plot(stem, &plot)?)
}

/// The amplitude colour scale from 0 to the largest amplitude of the drawn masses.
pub fn amplitude_scale(max_amplitude: f64) -> ColorScale {
    ColorScale::new(0.0, max_amplitude.max(f64::MIN_POSITIVE), ColorMap::Viridis)
}

/// Writes the figures that fit `r` into `out` (SVG and PNG each): `contours`, `snapshots`,
/// `body_angles` (rotation-free models) and, for a search, `gamma_curve`.
pub fn write_figures(out: &mut OutputDir, r: &GaitResult, sys: &GaitSystem) -> Result<(), ReportError> {
    let view = GaitView::of(sys);
    let what = if r.basic.is_some() { "Basic gait" } else { "Optimal gait" };
    let at = if r.omega > 0.0 { format!("w = {} rad/s", format_f64(r.omega)) } else { "unit shape".into() };
    let amax = r.theta.masses[view.masses.clone()].iter().map(|m| m.value.amplitude).fold(0.0, f64::max);
    let title = format!("{what} of {}, {at}: amplitude and phase", r.model);
    out.record_all(draw_contours(&out.path("contours"), &title, &view, r, amplitude_scale(amax))?);
    if !r.theta.snapshots.is_empty() {
        let title = format!("{what} of {}, {at}: snapshots over one period", r.model);
        out.record_all(draw_snapshots(&out.path("snapshots"), &title, &view, r, None)?);
    }
    let title = format!("Body roll and pitch of the {} over one period", what.to_lowercase());
    if let Some(files) = draw_body_angles(&out.path("body_angles"), &title, &[(String::new(), r)])? {
        out.record_all(files);
    }
    if let Some(curve) = &r.curve {
        let label = format!("optimum ω = {:.4} ({})", r.omega, r.branch);
        let markers = r.gamma.map(|g| Marker { label: &label, x: r.omega, y: g });
        let title = format!("Minimal cost γ(ω) to swim at v_y, {}", r.model);
        out.record_all(draw_gamma_curve(
            &out.path("gamma_curve"),
            &title,
            "γ = mean cost",
            curve,
            &[],
            markers.as_slice(),
        )?);
    }
    Ok(())
}
