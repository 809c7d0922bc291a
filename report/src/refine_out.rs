//! A refined gait on disk and on screen (docs/refinement.md): gait.json in the usual format
//! (docs/gait-json.md) plus `harmonics` and `refinement`, the text summary, and the
//! frequency study of `wingc gait refine --search` (table, JSON, figure).

use crate::error::ReportError;
use crate::gait_out::{self, Annotations};
use crate::output::{format_f64, OutputDir, Table};
use crate::plot::{line_plot, LinePlot, Series, SeriesStyle};
use serde::Serialize;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use wing_compiler::emit::Real;
use wing_runtime::gait::result::{InputHarmonic, ReIm};
use wing_runtime::gait::{Factored, GaitKind, GaitResult, GaitSystem, ShapeReport};
use wing_runtime::refine::Refinement;

/// The refined gait as a [`GaitResult`] built on the Theorem-1 result `base` at the same
/// frequency: kind `refined`, `inputs` the first harmonic, `theta` its linear response
/// `A(w)^-1 B z_1` (the shape the figures show), `harmonics` every harmonic; `gamma` stays
/// the bilinear `gamma(w)` (the nonlinear effort is `refinement.effort`).
pub fn refined_gait(sys: &GaitSystem, base: &GaitResult, r: &Refinement) -> Result<GaitResult, ReportError> {
    let zero = vec![num_complex::Complex64::new(0.0, 0.0); sys.n_inputs];
    let z1 = r.harmonics.iter().find(|h| h.order == 1).map_or(zero, |h| h.z.clone());
    let fac = Factored::new(sys, r.omega).map_err(|e| ReportError::Failed(e.to_string()))?;
    let th = fac.response(sys, &z1);
    let harmonics = r
        .harmonics
        .iter()
        .map(|h| InputHarmonic { order: h.order, inputs: h.z.iter().map(|z| ReIm { re: z.re, im: z.im }).collect() })
        .collect();
    let mut gait = GaitResult {
        kind: GaitKind::Refined,
        inputs: GaitResult::input_entries(sys, &z1),
        theta: ShapeReport::new(sys, &th, Some(r.omega)),
        checks: None,
        curve: None,
        harmonics: Some(harmonics),
        ..base.clone()
    };
    // the validity of this gait's own shape, not of the gait it started from
    gait.refresh_validity(&sys.geometry);
    Ok(gait)
}

/// The `refinement` object of gait.json.
pub fn refinement_json(r: &Refinement) -> Value {
    let ratio = |e: Option<f64>| match (e, r.bilinear_gamma) {
        (Some(e), Some(g)) if g > 0.0 => Some(e / g),
        _ => None,
    };
    json!({
        "reached": r.reached,
        "nonlinear_mean_velocity": r.nonlinear_mean_velocity,
        "target_velocity": r.target_velocity,
        "mean_velocity_vector": r.mean_velocity,
        "effort": r.effort,
        "effort_over_gamma": ratio(Some(r.effort)),
        "bilinear_gamma": r.bilinear_gamma,
        "theorem1_nonlinear_velocity": r.start_velocity,
        "amplitude_only_scale": r.amplitude_only.scale,
        "amplitude_only_effort": r.amplitude_only.effort,
        "amplitude_only_effort_over_gamma": ratio(r.amplitude_only.effort),
        "amplitude_only_tried": r.amplitude_only.tried,
        "amplitude_only_why": r.amplitude_only.why,
        "periodic_residual": r.periodic_residual,
        "floquet_max": r.floquet_max,
        "floquet_converged": r.floquet_converged,
        "iterations": r.iterations,
        "kkt_residual": r.kkt,
        "converged": r.converged,
        "stop": r.stop,
        "history": r.history.iter().map(|h| json!({"effort": h.0, "speed": h.1, "kkt": h.2})).collect::<Vec<_>>(),
        "fastest_search": r.fastest_rings,
        "parameters": r.parameters,
        "parameter_orders": r.parameter_orders,
        "gradient_residual": r.gradient_residual,
        "periodic_solves": r.periodic_solves,
        "periods_integrated": r.periods_integrated,
        "wall_s": r.wall_s,
    })
}

/// gait.json's extra top-level objects: `refinement` (`harmonics` is a field of the result).
pub fn annotations(r: &Refinement) -> Annotations {
    Annotations::from_iter([("refinement".to_string(), refinement_json(r))])
}

/// Writes DIR (the usual gait directory plus `refinement`); returns the files written.
pub fn write_refined(
    dir: &Path,
    gait: &GaitResult,
    sys: &GaitSystem,
    params: &[(String, f64)],
    r: &Refinement,
) -> Result<Vec<PathBuf>, ReportError> {
    gait_out::write_gait_dir_annotated(dir, gait, sys, params, Real::Double, &annotations(r))
}

/// `v` or `-` for a missing value.
fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), format_f64)
}

/// The text summary of a refinement.
pub fn summary(r: &Refinement) -> String {
    let mut s = String::new();
    let verdict = if r.reached { "reached" } else { "NOT reached (the fastest gait found)" };
    s.push_str(&format!(
        "nonlinear refinement at w = {} rad/s: v_y = {} m/s {verdict}\n",
        format_f64(r.omega),
        format_f64(r.target_velocity)
    ));
    let rows = [
        ("bilinear gamma(w)", format!("{} N^2 m^2", opt(r.bilinear_gamma))),
        (
            "Theorem-1 gait, nonlinear speed",
            r.start_velocity.map_or("no periodic state".into(), |v| format!("{v:.6} m/s")),
        ),
        ("amplitude-only scale S", opt(r.amplitude_only.scale)),
        ("amplitude-only effort", format!("{} N^2 m^2", opt(r.amplitude_only.effort))),
        ("refined nonlinear speed", format!("{:.6} m/s", r.nonlinear_mean_velocity)),
        ("refined effort", format!("{} N^2 m^2", format_f64(r.effort))),
        ("periodic residual", format!("{:.3e}", r.periodic_residual)),
        (
            "largest Floquet multiplier",
            format!("{:.6}{}", r.floquet_max, if r.floquet_converged { "" } else { " (not converged)" }),
        ),
        (
            "SQP iterations (KKT residual)",
            format!("{} ({})", r.iterations, r.kkt.map_or("-".into(), |k| format!("{k:.2e}"))),
        ),
        ("periodic solves / periods", format!("{} / {}", r.periodic_solves, r.periods_integrated)),
        ("wall time", format!("{:.1} s", r.wall_s)),
    ];
    for (k, v) in rows {
        s.push_str(&format!("  {k:<32} {v}\n"));
    }
    if let Some(why) = &r.amplitude_only.why {
        s.push_str(&format!("  amplitude scaling alone: {why}\n"));
    }
    for ring in &r.fastest_rings {
        s.push_str(&format!(
            "  fastest at effort {:.4e} N^2 m^2 (|p| = {:.3}): {:.6} m/s\n",
            ring.effort, ring.radius, ring.speed
        ));
    }
    if let Some(stop) = &r.stop {
        s.push_str(&format!("  stopped: {stop}\n"));
    }
    s
}

/// One frequency of the `--search` study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SearchRow {
    /// Frequency, rad/s.
    pub omega: f64,
    /// Whether it is a local minimum of the bilinear `gamma(w)` (else a grid point between).
    pub bilinear_minimum: bool,
    /// `gamma(w)`.
    pub gamma: Option<f64>,
    /// The refinement there (None when it failed; `error` says why).
    pub refinement: Option<Value>,
    /// The nonlinear effort when the target was reached.
    pub nonlinear_effort: Option<f64>,
    /// Why the refinement failed.
    pub error: Option<String>,
}

/// The rows as a table.
fn search_table(rows: &[SearchRow]) -> Table {
    let col = |f: &dyn Fn(&SearchRow) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
    Table::new()
        .column("omega", col(&|r| r.omega))
        .column("bilinear_minimum", col(&|r| f64::from(u8::from(r.bilinear_minimum))))
        .column("gamma", col(&|r| r.gamma.unwrap_or(f64::NAN)))
        .column("nonlinear_effort", col(&|r| r.nonlinear_effort.unwrap_or(f64::NAN)))
}

/// The search study's verdict: the frequencies of the least bilinear and nonlinear effort.
pub fn search_verdict(rows: &[SearchRow]) -> Value {
    let best = |f: &dyn Fn(&SearchRow) -> Option<f64>| {
        rows.iter().filter_map(|r| f(r).map(|v| (r.omega, v))).min_by(|a, b| a.1.total_cmp(&b.1))
    };
    let bil = best(&|r| r.gamma);
    let nl = best(&|r| r.nonlinear_effort);
    json!({
        "bilinear_optimum": bil.map(|b| json!({"omega": b.0, "gamma": b.1})),
        // certified: its optimizer met the KKT tolerance on accurate gradients (otherwise the
        // effort is that of a gait reaching the speed, an upper bound of the optimum)
        "nonlinear_optimum": nl.map(|b| {
            let refinement = rows.iter().find(|r| r.omega == b.0).and_then(|r| r.refinement.as_ref());
            let certified = refinement.and_then(|v| v["converged"].as_bool()).unwrap_or(false);
            json!({"omega": b.0, "effort": b.1, "certified": certified})
        }),
        "same_frequency": match (bil, nl) { (Some(a), Some(b)) => Some(a.0 == b.0), _ => None },
    })
}

/// Writes the search study into DIR: search.json, search.csv and the figure
/// `effort_curve` (gamma and the nonlinear effort against w).
pub fn write_search(dir: &Path, rows: &[SearchRow], curve: (&[f64], &[f64])) -> Result<Vec<PathBuf>, ReportError> {
    let mut out = OutputDir::create(dir)?;
    let doc =
        json!({"rows": rows, "verdict": search_verdict(rows), "gamma_curve": {"omega": curve.0, "gamma": curve.1}});
    out.write_csv("search.csv", &search_table(rows))?;
    let w: Vec<f64> = rows.iter().map(|r| r.omega).collect();
    let e: Vec<f64> = rows.iter().map(|r| r.nonlinear_effort.unwrap_or(f64::NAN)).collect();
    let series = [
        Series { name: "bilinear γ(ω)", x: curve.0, y: curve.1, style: SeriesStyle::Line },
        Series { name: "nonlinear refined effort", x: &w, y: &e, style: SeriesStyle::LinePoints },
    ];
    let title = "Effort to swim at v_y: bilinear optimum and nonlinear refinement";
    out.record_all(effort_plot(&out.path("effort_curve"), title, &series)?);
    // the manifest last: a run cut short leaves no search.json beside stale files
    out.write_json("search.json", &doc)?;
    Ok(out.files().to_vec())
}

/// Efforts against frequency on log-log axes (`series`: gamma(w) and nonlinear efforts).
pub fn effort_plot(stem: &Path, title: &str, series: &[Series<'_>]) -> Result<Vec<PathBuf>, ReportError> {
    let plot = LinePlot {
        title,
        x_label: "ω [rad/s]",
        y_label: "mean(uᵀu) [N² m²]",
        series,
        log_x: true,
        log_y: true,
        ..Default::default()
    };
    Ok(line_plot(stem, &plot)?)
}

/// The search study as text.
pub fn search_summary(rows: &[SearchRow]) -> String {
    let mut s =
        format!("{:>10}  {:>7}  {:>12}  {:>12}  {:>8}\n", "w [rad/s]", "minimum", "gamma", "nonlinear", "ratio");
    for r in rows {
        let ratio = match (r.nonlinear_effort, r.gamma) {
            (Some(e), Some(g)) => format!("{:.3}", e / g),
            _ => "-".into(),
        };
        let nl = match (&r.nonlinear_effort, &r.error) {
            (Some(e), _) => format!("{e:.4e}"),
            (None, Some(_)) => "failed".into(),
            (None, None) => "not reached".into(),
        };
        let g = r.gamma.map_or("-".into(), |g| format!("{g:.4e}"));
        s.push_str(&format!(
            "{:>10}  {:>7}  {g:>12}  {nl:>12}  {ratio:>8}\n",
            format_f64(r.omega),
            if r.bilinear_minimum { "yes" } else { "" }
        ));
    }
    let v = search_verdict(rows);
    s.push_str(&format!("bilinear optimum {}, nonlinear optimum {}\n", v["bilinear_optimum"], v["nonlinear_optimum"]));
    s
}
