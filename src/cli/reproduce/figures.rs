//! The figures of `wingc reproduce`: gait snapshots in 3D, amplitude/phase contours over the
//! planform, body angles, the cost curve gamma(w), and the time-simulation plots.

use super::{BasicSummary, FigureRef, OptimalSummary, SearchSummary};
use crate::cli::CliError;
use serde::Serialize;
use std::f64::consts::PI;
use std::path::PathBuf;
use wing_report::output::OutputDir;
use wing_report::plot::{
    contour_over_planform, line_plot, surface_snapshots, ColorMap, ColorScale, ContourPanel, LinePlot, Marker,
    PlanformLayout, Series, SeriesStyle, SurfaceFrame, Surfaces,
};
use wing_runtime::gait::{BasicGait, Curve, GaitResult, GaitSystem};

/// One time simulation of the study (issue 6).
#[derive(Clone, Debug, Serialize)]
pub struct SimRow {
    /// `reduced`, `bilinear` or `nonlinear`.
    pub model: String,
    /// Drive frequency, rad/s.
    pub omega: f64,
    /// Amplitude scale S of the optimal gait's input.
    pub amplitude_scale: f64,
    /// Mean forward velocity over the last periods, m/s (NaN: the integration failed).
    pub mean_velocity: f64,
    /// The gait's v_y.
    pub target_velocity: f64,
    /// `mean_velocity / (S^2 v_y)`.
    pub ratio: f64,
    /// `mean_velocity` over that of the reduced model at the same frequency and scale: the
    /// approximations of (7) and (6) alone (at S < 1 the reduced model itself falls short of
    /// `S^2 v_y`, its shape equation using `K + v Lambda` with the simulated speed).
    pub vs_reduced: f64,
    /// Relative residual of the energy balance.
    pub energy_residual: f64,
    /// Periods simulated.
    pub periods: usize,
    /// Why it failed, when it did.
    pub error: Option<String>,
}

const FIG_DIR: &str = "figures";

fn stem(dir: &OutputDir, name: &str) -> PathBuf {
    dir.path(&format!("{FIG_DIR}/{name}"))
}

fn record(dir: &mut OutputDir, files: Vec<PathBuf>, name: &str, caption: String) -> FigureRef {
    dir.record_all(files);
    FigureRef { png: format!("{FIG_DIR}/{name}.png"), caption }
}

fn title_case(model: &str) -> &'static str {
    if model.contains("high") {
        "high-aspect wing"
    } else if model.contains("low") {
        "low-aspect wing"
    } else {
        "wing"
    }
}

/// Figs. 4-7: snapshots and contours of both basic gaits, on one amplitude scale.
pub fn basic_figures(
    dir: &mut OutputDir,
    systems: &[(GaitSystem, BasicGait)],
    basics: &[(BasicSummary, GaitResult)],
) -> Result<Vec<FigureRef>, CliError> {
    let amax = basics.iter().map(|b| b.0.max_amplitude).fold(0.0, f64::max);
    let amp_scale = ColorScale::new(0.0, amax.max(f64::MIN_POSITIVE), ColorMap::Viridis);
    let mut out = Vec::new();
    for ((sys, _), (sum, r)) in systems.iter().zip(basics) {
        let g = &sys.geometry;
        let layout =
            PlanformLayout::wing(g, 0).ok_or_else(|| CliError::Failed(format!("{} has no wing to draw", sum.model)))?;
        let w = &g.wings[0];
        let range = w.first_mass..w.first_mass + w.n_masses;
        let amp: Vec<f64> = range.clone().map(|i| r.theta.masses[i].value.amplitude).collect();
        let phase: Vec<f64> = range.clone().map(|i| r.theta.masses[i].value.phase).collect();
        let which = title_case(&sum.model);
        let name = format!("basic_{}_contours", sum.model);
        let title =
            format!("Basic gait, {which}: amplitude and phase (w = {} rad/s, v_y = {} m/s)", sum.omega, sum.v_y);
        let files = contour_over_planform(
            &stem(dir, &name),
            &title,
            &layout.planform(),
            &[
                ContourPanel { title: "amplitude |z|", label: "amplitude [m]", values: &amp, scale: amp_scale },
                ContourPanel {
                    title: "phase arg(z)/2π",
                    label: "phase [2π]",
                    values: &phase,
                    scale: ColorScale::phase(),
                },
            ],
        )?;
        out.push(record(
            dir,
            files,
            &name,
            format!(
                "Basic gait (8) of the {which} ({}): amplitude in metres (same colour scale for both wings, 0 to {:.3} m) \
                 and phase in units of 2π over the planform, root at sp = 0, head (+y) up. Shape scaled to swim at \
                 v_y = {} m/s at w = {} rad/s.",
                sum.model, amax, sum.v_y, sum.omega
            ),
        ));
        let snaps: Vec<Vec<f64>> = r.theta.snapshots.iter().map(|s| s.theta[range.clone()].to_vec()).collect();
        let labels = ["t = 0", "t = T/4", "t = T/2", "t = 3T/4"];
        let frames: Vec<SurfaceFrame> = snaps.iter().zip(labels).map(|(z, label)| SurfaceFrame { label, z }).collect();
        let name = format!("basic_{}_snapshots", sum.model);
        let title = format!("Basic gait, {which}: snapshots over one period (w = {} rad/s)", sum.omega);
        let files = surface_snapshots(
            &stem(dir, &name),
            &Surfaces {
                title: &title,
                x: &layout.x,
                y: &layout.y,
                cell: layout.cell,
                frames: &frames,
                z_range: Some((-amax, amax)),
                outlines: &layout.outlines,
                x_label: "span sp [m]",
                y_label: "chord y [m]",
                z_label: "z [m]",
            },
        )?;
        out.push(record(
            dir,
            files,
            &name,
            format!(
                "Basic gait of the {which}: the wing surface z(sp, y) at t = 0, T/4, T/2, 3T/4 (common z range for \
                 both wings); the body is at sp = 0 and swims towards +y."
            ),
        ));
    }
    Ok(out)
}

/// Figs. 8-11: snapshots and contours of the optimal gaits in the body frame, and the body angles.
pub fn optimal_figures(
    dir: &mut OutputDir,
    sys: &GaitSystem,
    optimal: &[(OptimalSummary, GaitResult)],
) -> Result<Vec<FigureRef>, CliError> {
    let g = &sys.geometry;
    let layout = PlanformLayout::body_frame(g);
    let n = g.n_masses();
    let mut out = Vec::new();
    for (sum, r) in optimal {
        let w = sum.omega;
        let amp: Vec<f64> = r.theta.masses.iter().map(|m| m.value.amplitude).collect();
        let phase: Vec<f64> = r.theta.masses.iter().map(|m| m.value.phase).collect();
        let scale = ColorScale::new(0.0, sum.max_amplitude.max(f64::MIN_POSITIVE), ColorMap::Viridis);
        let name = format!("optimal_w{w}_contours");
        let title =
            format!("Optimal gait, triangular wings, w = {w} rad/s ({} branch): amplitude and phase", sum.branch);
        let files = contour_over_planform(
            &stem(dir, &name),
            &title,
            &layout.planform(),
            &[
                ContourPanel { title: "amplitude |z|", label: "amplitude [m]", values: &amp, scale },
                ContourPanel {
                    title: "phase arg(z)/2π",
                    label: "phase [2π]",
                    values: &phase,
                    scale: ColorScale::phase(),
                },
            ],
        )?;
        out.push(record(
            dir,
            files,
            &name,
            format!(
                "Optimal gait (Theorem 1, minimum actuation effort) of the triangular two-wing model at w = {w} rad/s, \
                 body frame seen from above (head +y up, right wing at +x): amplitude in metres and phase in units \
                 of 2π. Symmetric fraction {:.4}, body roll amplitude {:.3e} rad, pitch {:.3e} rad.",
                sum.symmetric_fraction, sum.roll, sum.pitch
            ),
        ));
        let snaps: Vec<Vec<f64>> = r.theta.snapshots.iter().map(|s| s.theta[..n].to_vec()).collect();
        let labels = ["t = 0", "t = T/4", "t = T/2", "t = 3T/4"];
        let frames: Vec<SurfaceFrame> = snaps.iter().zip(labels).map(|(z, label)| SurfaceFrame { label, z }).collect();
        let name = format!("optimal_w{w}_snapshots");
        let title = format!("Optimal gait, triangular wings, w = {w} rad/s: snapshots in the body frame");
        let files = surface_snapshots(
            &stem(dir, &name),
            &Surfaces {
                title: &title,
                x: &layout.x,
                y: &layout.y,
                cell: layout.cell,
                frames: &frames,
                z_range: None,
                outlines: &layout.outlines,
                x_label: "body x [m]",
                y_label: "body y [m]",
                z_label: "z [m]",
            },
        )?;
        out.push(record(
            dir,
            files,
            &name,
            format!(
                "Optimal gait at w = {w} rad/s: both wings z(x, y) in the body frame at t = 0, T/4, T/2, 3T/4 \
                 (the body rectangle drawn at z = 0; body roll and pitch not drawn, see the body-angle figure)."
            ),
        ));
    }
    // body roll and pitch over one period
    let t: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0).collect();
    let mut names = Vec::new();
    let mut ys = Vec::new();
    for (sum, r) in optimal {
        for angle in ["roll", "pitch"] {
            if let Some(a) = r.theta.angles.iter().find(|a| a.name == angle) {
                let (amp, ph) = (a.value.amplitude, a.value.phase);
                ys.push(t.iter().map(|s| (amp * (2.0 * PI * (s + ph)).cos()).to_degrees()).collect::<Vec<f64>>());
                names.push(format!("{angle}, w = {}", sum.omega));
            }
        }
    }
    if !ys.is_empty() {
        let styles = [SeriesStyle::Line, SeriesStyle::Dashed];
        let series: Vec<Series> = names
            .iter()
            .zip(&ys)
            .enumerate()
            .map(|(i, (name, y))| Series { name, x: &t, y, style: styles[i % 2] })
            .collect();
        let name = "optimal_body_angles";
        let files = line_plot(
            &stem(dir, name),
            &LinePlot {
                title: "Body roll and pitch of the optimal gaits over one period",
                x_label: "t / T",
                y_label: "angle [deg]",
                series: &series,
                x_range: Some((0.0, 1.0)),
                ..Default::default()
            },
        )?;
        out.push(record(
            dir,
            files.clone(),
            name,
            "Body roll (rotation about y) and pitch (about x) of the optimal gaits at w = 4 and 8 rad/s over one \
             period, from the harmonic solution theta(t) = Re[th e^{jwt}] (degrees)."
                .into(),
        ));
    }
    Ok(out)
}

/// gamma(w) with both branches, their crossings, the global optimum and the two studied frequencies.
pub fn curve_figure(
    dir: &mut OutputDir,
    curve: &Curve,
    search: &SearchSummary,
    optimal: &[(OptimalSummary, GaitResult)],
) -> Result<Vec<FigureRef>, CliError> {
    let w: Vec<f64> = curve.points.iter().map(|p| p.omega).collect();
    let nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let gs: Vec<f64> = curve.points.iter().map(|p| nan(p.gamma_sym)).collect();
    let ga: Vec<f64> = curve.points.iter().map(|p| nan(p.gamma_anti)).collect();
    let gf: Vec<f64> = curve.points.iter().map(|p| nan(p.gamma)).collect();
    let cx: Vec<f64> = search.crossings.iter().map(|c| c.0).collect();
    let cy: Vec<f64> = search.crossings.iter().map(|c| c.1).collect();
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
    // short labels: they are drawn beside the points as well as in the legend
    let opt_label = "optimum".to_string();
    let labels: Vec<String> = optimal.iter().map(|o| format!("ω = {} ({})", o.0.omega, o.0.branch)).collect();
    let mut markers = vec![Marker { label: &opt_label, x: search.optimum_omega, y: search.optimum_gamma }];
    for (o, l) in optimal.iter().zip(&labels) {
        markers.push(Marker { label: l, x: o.0.omega, y: o.0.gamma });
    }
    let name = "gamma_curve";
    let files = line_plot(
        &stem(dir, name),
        &LinePlot {
            title: "Minimal actuation effort γ(ω) to swim at v_y, triangular wings",
            x_label: "ω [rad/s]",
            y_label: "γ = mean uᵀu [N² m²]",
            series: &series,
            markers: &markers,
            log_x: true,
            log_y: true,
            x_range: Some((search.lo, search.hi)),
            ..Default::default()
        },
    )?;
    let crossings: Vec<String> = search.crossings.iter().map(|c| format!("{:.3}", c.0)).collect();
    Ok(vec![record(
        dir,
        files,
        name,
        format!(
            "γ(ω) = min mean(uᵀu) over gaits swimming at v_y, for symmetric and antisymmetric inputs, on {} log-spaced \
             frequencies of [{}, {}] rad/s (gaps: infeasible). Global optimum at ω = {:.4} rad/s ({} branch, γ = {:.4e}); \
             branch crossings at ω = {} rad/s.",
            curve.points.len(),
            search.lo,
            search.hi,
            search.optimum_omega,
            search.optimum_branch,
            search.optimum_gamma,
            if crossings.is_empty() { "none".into() } else { crossings.join(", ") }
        ),
    )])
}
