//! The figures of `wingc reproduce`: gait snapshots in 3D, amplitude/phase contours over the
//! planform, body angles and the cost curve gamma(w), with the study's titles, shared
//! scales and captions (the drawing is [`crate::gait_out::figures`]'s).

use super::{AnimationRef, BasicSummary, FigureRef, OptimalSummary, SearchSummary};
use crate::error::ReportError;
use crate::gait_out::figures::{
    amplitude_scale, draw_body_angles, draw_contours, draw_gamma_curve, draw_snapshots, GaitView,
};
use crate::output::OutputDir;
use crate::plot::Marker;
use crate::view::animation::animation_gif;
use crate::view::{write_view, Motion, ViewOptions, ViewScene};
use std::path::PathBuf;
use wing_runtime::gait::{BasicGait, Curve, GaitResult, GaitSystem};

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
) -> Result<Vec<FigureRef>, ReportError> {
    let amax = basics.iter().map(|b| b.0.max_amplitude).fold(0.0, f64::max);
    let mut out = Vec::new();
    for ((sys, _), (sum, r)) in systems.iter().zip(basics) {
        let view = GaitView::of(sys);
        if !view.is_single_wing() {
            return Err(ReportError::Failed(format!("{} is not a single wing", sum.model)));
        }
        let which = title_case(&sum.model);
        let name = format!("basic_{}_contours", sum.model);
        let title =
            format!("Basic gait, {which}: amplitude and phase (w = {} rad/s, v_y = {} m/s)", sum.omega, sum.v_y);
        let files = draw_contours(&stem(dir, &name), &title, &view, r, amplitude_scale(amax))?;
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
        let name = format!("basic_{}_snapshots", sum.model);
        let title = format!("Basic gait, {which}: snapshots over one period (w = {} rad/s)", sum.omega);
        let files = draw_snapshots(&stem(dir, &name), &title, &view, r, Some((-amax, amax)))?;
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
) -> Result<Vec<FigureRef>, ReportError> {
    let view = GaitView::of(sys);
    let mut out = Vec::new();
    for (sum, r) in optimal {
        let w = sum.omega;
        let name = format!("optimal_w{w}_contours");
        let title =
            format!("Optimal gait, triangular wings, w = {w} rad/s ({} branch): amplitude and phase", sum.branch);
        let files = draw_contours(&stem(dir, &name), &title, &view, r, amplitude_scale(sum.max_amplitude))?;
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
        let name = format!("optimal_w{w}_snapshots");
        let title = format!("Optimal gait, triangular wings, w = {w} rad/s: snapshots in the body frame");
        let files = draw_snapshots(&stem(dir, &name), &title, &view, r, None)?;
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
    let gaits: Vec<(String, &GaitResult)> = optimal.iter().map(|(s, r)| (format!("w = {}", s.omega), r)).collect();
    let name = "optimal_body_angles";
    let title = "Body roll and pitch of the optimal gaits over one period";
    if let Some(files) = draw_body_angles(&stem(dir, name), title, &gaits)? {
        out.push(record(
            dir,
            files,
            name,
            "Body roll (rotation about y) and pitch (about x) of the optimal gaits at w = 4 and 8 rad/s over one \
             period, from the harmonic solution theta(t) = Re[th e^{jwt}] (degrees)."
                .into(),
        ));
    }
    Ok(out)
}

/// Size and frames of the animated GIFs (a divisor of the views' keys per period).
const GIF_SIZE: (u16, u16) = (480, 320);
const GIF_FRAMES: usize = 32;

/// Animated 3D views of the optimal gaits (docs/view.md): `views/optimal_wW.glb` and `.html`,
/// and `views/optimal_wW.gif` for the report, all of one scene with the automatic
/// exaggeration, which the caption states.
pub fn optimal_views(
    dir: &mut OutputDir,
    sys: &GaitSystem,
    optimal: &[(OptimalSummary, GaitResult)],
    model_hash: u64,
    tunables: &[(String, f64)],
) -> Result<Vec<AnimationRef>, ReportError> {
    let mut out = Vec::new();
    for (sum, r) in optimal {
        let scene = ViewScene::build(
            &sys.geometry,
            &sys.name,
            &Motion::Gait { gait: r, higher: &[] },
            &ViewOptions::default(),
        )?;
        let stem = format!("views/optimal_w{}", sum.omega);
        let provenance = serde_json::json!({
            "model": sys.name,
            "model_hash": wing_runtime::gait::result::model_hash_text(model_hash),
            "tunables": tunables.iter().map(|(n, v)| (n.clone(), serde_json::Value::from(*v))).collect::<serde_json::Map<_, _>>(),
            "gait": format!("{}/gait.json", sum.dir),
        });
        write_view(dir, &stem, &scene, &provenance)?;
        let gif = animation_gif(&scene, GIF_SIZE.0, GIF_SIZE.1, GIF_FRAMES)?;
        dir.write_bytes(&format!("{stem}.gif"), &gif)?;
        out.push(AnimationRef {
            gif: format!("{stem}.gif"),
            glb: format!("{stem}.glb"),
            html: format!("{stem}.html"),
            caption: format!(
                "Optimal gait at w = {} rad/s over one period (T = {:.4} s), triangular wings and body seen from the \
                 front right, above; {}. The same scene as a glTF binary for Blender or any glTF viewer, and as a \
                 player that turns and scrubs.",
                sum.omega,
                scene.period,
                scene.exaggeration_note()
            ),
        });
    }
    Ok(out)
}

/// gamma(w) with both branches, their crossings, the global optimum and the two studied frequencies.
pub fn curve_figure(
    dir: &mut OutputDir,
    curve: &Curve,
    search: &SearchSummary,
    optimal: &[(OptimalSummary, GaitResult)],
) -> Result<Vec<FigureRef>, ReportError> {
    // short labels: they are drawn beside the points as well as in the legend
    let opt_label = "optimum".to_string();
    let labels: Vec<String> = optimal.iter().map(|o| format!("ω = {} ({})", o.0.omega, o.0.branch)).collect();
    let mut markers = vec![Marker { label: &opt_label, x: search.optimum_omega, y: search.optimum_gamma }];
    for (o, l) in optimal.iter().zip(&labels) {
        markers.push(Marker { label: l, x: o.0.omega, y: o.0.gamma });
    }
    let name = "gamma_curve";
    let files = draw_gamma_curve(
        &stem(dir, name),
        "Minimal actuation effort γ(ω) to swim at v_y, triangular wings",
        "γ = mean uᵀu [N² m²]",
        curve,
        &search.crossings,
        &markers,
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
