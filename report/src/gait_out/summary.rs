//! The human-readable summary of a gait that `wingc gait` prints by default.

use crate::output::format_f64;
use std::fmt::Write;
use wing_runtime::gait::limits::{limit_report, PeakMethod};
use wing_runtime::gait::{GaitResult, GaitSystem};

/// Local minima of a search listed in the summary.
const SHOWN_MINIMA: usize = 6;

/// One `key value` line of the summary.
fn row(s: &mut String, key: &str, value: String) {
    let _ = writeln!(s, "  {key:<22} {value}");
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.6e}")).unwrap_or_else(|| "infeasible".into())
}

/// Relative error of `a` against `b` (absolute when `b` is 0).
fn rel(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        a.abs()
    } else {
        ((a - b) / b).abs()
    }
}

fn heading(s: &mut String, r: &GaitResult, params: &[(String, f64)]) {
    let params: Vec<String> = params.iter().map(|(n, v)| format!("{n} = {}", format_f64(*v))).collect();
    if r.basic.is_some() {
        let _ = writeln!(s, "basic gait (8) of {} ({})", r.model, params.join(", "));
    } else {
        let _ = writeln!(
            s,
            "optimal gait (Theorem 1) of {}, cost {}, inputs {} ({})",
            r.model,
            r.cost_criterion.map_or_else(|| "-".to_string(), |c| c.to_string()),
            r.branch,
            params.join(", ")
        );
    }
    if r.omega > 0.0 {
        row(s, "w", format!("{} rad/s (period {:.6} s)", format_f64(r.omega), r.period));
    } else {
        row(s, "w", "- (unit shape, no frequency given)".into());
    }
    row(s, "v_y", format!("{} m/s", format_f64(r.v_y)));
    if let Some(gamma) = r.gamma {
        row(s, "gamma", format!("{gamma:.6e}  (mean cost to swim at v_y)"));
    }
}

fn basic_rows(s: &mut String, r: &GaitResult) {
    let Some(b) = &r.basic else { return };
    row(s, "lambda_o", format!("{:.6e}  (thrust/curvature ratio = w lambda_o)", b.lambda_o));
    row(s, "min frequency", format!("{:.6} rad/s  (no amplitude reaches v_y at or below)", b.min_omega));
    match b.scale {
        Some(sc) => row(s, "scale s", format!("{sc:.6e} m  (largest |z_i|)")),
        None => row(s, "scale s", "- (unit shape)".into()),
    }
    if let Some(v) = b.speed {
        row(s, "speed check", format!("{} m/s from the averaged equation (10)", format_f64(v)));
    }
    row(s, "eigen-residual", format!("{:.3e}", b.eigen_residual));
}

fn shape_rows(s: &mut String, r: &GaitResult, sys: &GaitSystem) {
    if let Some(bv) = &r.branches {
        let optimal = bv.optimal.map(|b| b.to_string()).unwrap_or_else(|| "-".into());
        let (sym, anti, full) = (fmt_opt(bv.gamma_sym), fmt_opt(bv.gamma_anti), fmt_opt(bv.gamma_full));
        row(s, "branches at w", format!("sym {sym}   anti {anti}   full {full}   (optimal: {optimal})"));
    }
    let t = &r.theta;
    if let (Some(a), Some(b)) = (t.symmetric_fraction, t.antisymmetric_fraction) {
        row(s, "sym / anti fraction", format!("{a:.6} / {b:.6}  (of sum |z_i|^2)"));
    }
    if t.roll.is_some() || t.pitch.is_some() {
        let [roll, pitch, yaw] = [t.roll, t.pitch, t.yaw].map(|v| v.unwrap_or(0.0));
        row(s, "body amplitudes", format!("roll {roll:.6e} rad   pitch {pitch:.6e} rad   yaw {yaw:.6e} rad"));
    }
    let zmax = t.masses.iter().map(|m| m.value.amplitude).fold(0.0, f64::max);
    row(s, "largest |z_i|", format!("{zmax:.6e} m"));
    let wings = &sys.geometry.wings;
    let waves: Vec<String> = t
        .wave_counts
        .iter()
        .map(|w| {
            let name = wings.get(w.wing).map(|x| x.name.as_str()).unwrap_or("?");
            format!("{name} {} {:+.3}", w.station, w.waves)
        })
        .collect();
    if !waves.is_empty() {
        row(s, "chordwise waves", format!("{}  (+: head to tail)", waves.join(", ")));
    }
}

fn check_rows(s: &mut String, r: &GaitResult) {
    let Some(c) = &r.checks else { return };
    row(s, "check z^H Y z", format!("{:.12}  (1)", c.z_y_z));
    if let Some(gamma) = r.gamma {
        let err = rel(c.cost, gamma);
        row(s, "check cost", format!("z^H X z = {:.6e} (rel. err {err:.1e}); mean u^T u = {:.6e}", c.cost, c.mean_u_u));
    }
    row(s, "check eigen-residual", format!("{:.3e}", c.eigen_residual));
    row(s, "check speed", format!("{} m/s (rel. err {:.1e})", format_f64(c.speed), rel(c.speed, r.v_y)));
}

fn search_rows(s: &mut String, r: &GaitResult) {
    let Some(curve) = &r.curve else { return };
    let feasible = curve.points.iter().filter(|p| p.best().is_some()).count();
    let sampling = match &curve.surrogate {
        None => "grid points".to_string(),
        Some(sg) => format!(
            "surrogate samples ({} coarse, {} rounds{})",
            sg.options.coarse,
            sg.rounds,
            if sg.capped { ", sample budget reached" } else { "" }
        ),
    };
    row(
        s,
        "search",
        format!(
            "[{}, {}] rad/s, {} {sampling} ({feasible} feasible), {} evaluations",
            format_f64(curve.lo),
            format_f64(curve.hi),
            curve.points.len(),
            curve.evaluations
        ),
    );
    for m in curve.local_minima.iter().take(SHOWN_MINIMA) {
        let end = if m.at_boundary { " (range end)" } else { "" };
        let estimate = if m.refined { "" } else { " (best sample, not refined: far above the optimum)" };
        row(
            s,
            "  local minimum",
            format!("{} w = {:.6} rad/s gamma = {:.6e}{end}{estimate}", m.branch, m.omega, m.gamma),
        );
    }
    if !curve.crossings.is_empty() {
        let c: Vec<String> = curve.crossings.iter().map(|w| format!("{w:.6}")).collect();
        row(s, "  branch crossings", format!("w = {} rad/s", c.join(", ")));
    } else if curve.surrogate.is_some() {
        row(s, "  branch crossings", "not located by the surrogate search (search without --surrogate)".into());
    }
}

/// The small-amplitude check and its warnings (docs/gait-json.md#validity).
fn validity_rows(s: &mut String, r: &GaitResult) {
    let Some(v) = &r.validity else { return };
    if let Some(ratio) = v.deflection_ratio {
        row(
            s,
            "deflection / span",
            format!(
                "{ratio:.3}  ({:.6e} m on a span of {} m; limit {})",
                v.max_deflection,
                format_f64(v.span),
                v.limits[0]
            ),
        );
    }
    let joint = v.max_joint.map(|j| format!(" at joint {j}")).unwrap_or_default();
    row(s, "largest joint angle", format!("{:.6} rad{joint}  (limit {} rad)", v.max_joint_angle, v.limits[1]));
    if let Some(end) = v.optimum_at_range_end {
        row(s, "optimum at range end", if end { "yes".into() } else { "no".to_string() });
    }
    for w in &v.warnings {
        let _ = writeln!(s, "  warning: {w}");
    }
}

/// Each actuator's peak torque against its limit (docs/gait-json.md#limits), with a warning
/// when the gait exceeds a limit.
fn limit_rows(s: &mut String, r: &GaitResult, sys: &GaitSystem) {
    let Some(l) = limit_report(r, sys) else { return };
    let worst = &l.per_actuator.iter().find(|a| a.index == l.worst_actuator);
    let (peak, limit) = worst.map_or((f64::NAN, f64::NAN), |a| (a.peak, a.limit));
    let bound = match l.peak_method {
        PeakMethod::Amplitude => "",
        PeakMethod::Sampled => ", peaks sampled over a period",
    };
    row(
        s,
        "torque / limit",
        format!(
            "{:.4} at input {} (joint {}: {peak:.6e} of {limit:.6e} N*m), {} actuators limited{bound}",
            l.worst_ratio, l.worst_actuator, l.worst_joint, l.actuators_limited
        ),
    );
    if let Some(v) = l.max_speed_within_limits {
        row(s, "speed within limits", format!("{v:.6e} m/s  (bilinear: v_y / ratio^2, the same shape scaled)"));
    }
    if let Some(v) = l.max_speed_averaged {
        row(s, "  with drag (10)", format!("{v:.6e} m/s  (averaged equation, th^H Q_y th kept)"));
    }
    if !l.within_limits {
        let _ = writeln!(
            s,
            "  warning: the gait exceeds the torque limit of {} actuator(s), by {:.3}x at input {}",
            l.per_actuator.iter().filter(|a| a.ratio > 1.0).count(),
            l.worst_ratio,
            l.worst_actuator
        );
    }
}

/// The summary of `r` (solved on `sys` with the tunables `params`) as printed by `wingc gait`.
pub fn summary_table(r: &GaitResult, sys: &GaitSystem, params: &[(String, f64)]) -> String {
    let mut s = String::new();
    heading(&mut s, r, params);
    basic_rows(&mut s, r);
    shape_rows(&mut s, r, sys);
    check_rows(&mut s, r);
    search_rows(&mut s, r);
    validity_rows(&mut s, r);
    limit_rows(&mut s, r, sys);
    s
}
