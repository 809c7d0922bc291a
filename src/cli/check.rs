//! `wingc check MODEL`: validate and summarize, as text or (`--json`) as JSON.

use super::load::{compile_text, load, read_source, Loaded, SourceError};
use super::CliError;
use serde_json::{json, Value};
use wing_dsl::Diagnostics;
use wing_runtime::geometry::{Geometry, JointKind};

/// The translation axes, in body-frame order.
const AXES: [&str; 3] = ["x", "y", "z"];

/// Prints the summary of a valid model (or its diagnostics); `json` prints JSON on stdout instead.
pub fn run(spec: &str, json: bool, color: bool) -> Result<(), CliError> {
    if json {
        return run_json(spec);
    }
    let loaded = load(spec, color)?;
    print!("{}", summary(&loaded));
    Ok(())
}

/// Joint counts of one wing (or of all wings).
struct JointCounts {
    spanwise: usize,
    chordwise: usize,
    actuated: usize,
}

fn joint_counts(loaded: &Loaded, wing: Option<usize>) -> JointCounts {
    let joints = || loaded.symbolic.lattice.joints.iter().filter(move |j| wing.unwrap_or(j.wing) == j.wing);
    JointCounts {
        spanwise: joints().filter(|j| j.kind != JointKind::Chord).count(),
        chordwise: joints().filter(|j| j.kind == JointKind::Chord).count(),
        actuated: joints().filter(|j| j.actuated).count(),
    }
}

/// The total mass of one wing's point masses, kg.
fn wing_mass(geo: &Geometry, w: usize) -> f64 {
    let wing = &geo.wings[w];
    geo.masses[wing.first_mass..wing.first_mass + wing.n_masses].iter().map(|m| m.mass).sum()
}

/// The text summary of `wingc check`.
pub fn summary(loaded: &Loaded) -> String {
    use std::fmt::Write;
    let m = &loaded.model;
    let s = &loaded.symbolic;
    let geo = s.geometry(&s.default_params());
    let mut out = String::new();
    let _ = writeln!(out, "model {} ({}): ok", m.name, loaded.file_name);
    let _ = writeln!(out, "wings:");
    for (w, wing) in geo.wings.iter().enumerate() {
        let j = joint_counts(loaded, Some(w));
        let side = if wing.side > 0.0 { "right" } else { "left" };
        let mirror = wing.mirror_of.as_ref().map(|o| format!(", mirror of {o}")).unwrap_or_default();
        let _ = writeln!(
            out,
            "  {:<10} {side:<5} {:>6} masses  {:>6} spanwise joints  {:>6} chordwise joints  {:>6} actuators{mirror}",
            wing.name, wing.n_masses, j.spanwise, j.chordwise, j.actuated
        );
    }
    let n = geo.n_masses();
    let axes: Vec<&str> = geo.free_axis_list().iter().map(|&a| AXES[a]).collect();
    let _ = writeln!(out, "masses:      {n} in all");
    let _ = writeln!(
        out,
        "joints:      {} spanwise, {} chordwise, {} actuated (l = {})",
        s.lattice.n_spanwise_joints(),
        s.lattice.n_chordwise_joints(),
        s.lattice.n_actuators(),
        s.lattice.n_actuators()
    );
    let _ = writeln!(
        out,
        "coordinates: {} = {} shape{} + {} free translation ({})",
        geo.n_theta() + axes.len(),
        n,
        if geo.rotation_free { " + 3 orientation (yaw, roll, pitch)" } else { "" },
        axes.len(),
        if axes.is_empty() { "none".to_string() } else { axes.join(", ") }
    );
    let _ = writeln!(out, "rotation:    {}", if geo.rotation_free { "free" } else { "fixed" });
    let _ = writeln!(out, "total mass:  {} kg (body {} kg)", fmt(geo.total_mass()), fmt(geo.body.mass));
    if let Ok(bil) = s.evaluate(&s.default_params()) {
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let _ = writeln!(
            out,
            "bilinear:    a_y = {} N s/m, v_y = {} m/s, |L(0) e_y| = {}, |g| = {} (both vanish for mirror-symmetric models)",
            fmt(bil.a_y),
            fmt(bil.parts.v_y),
            fmt(norm(&bil.l0_ey)),
            fmt(norm(&bil.g))
        );
    }
    let _ = writeln!(out, "parameters:");
    let width = m.params.iter().map(|p| p.name.len()).max().unwrap_or(0);
    for p in &m.params {
        let kind = if p.tunable { "tunable" } else { "param" };
        // The value in the unit it was written in; the SI value too when the two differ.
        let unit = if p.unit.is_empty() { String::new() } else { format!(" [{}]", p.unit) };
        let si =
            if p.value_in_unit != p.value { format!(" = {} [{}]", fmt(p.value), p.si_unit) } else { String::new() };
        // padded by hand: a `{:<width$}` width past u16::MAX panics in std's formatter
        let pad = " ".repeat(width - p.name.len());
        let _ = writeln!(out, "  {kind:<7} {}{pad} = {}{unit}{si}", p.name, fmt(p.value_in_unit));
    }
    out
}

/// `check --json`: the summary or the diagnostics as one JSON document on stdout.
fn run_json(spec: &str) -> Result<(), CliError> {
    let (doc, ok) = match load_structured(spec) {
        Ok(loaded) => (summary_json(&loaded), true),
        Err(diags) => (json!({ "status": "error", "file": diags.file_name, "diagnostics": diags.located() }), false),
    };
    println!("{}", serde_json::to_string_pretty(&doc).map_err(|e| CliError::Failed(e.to_string()))?);
    // Exit status 1 on errors; everything is already on stdout.
    if ok {
        Ok(())
    } else {
        Err(CliError::Model(String::new()))
    }
}

/// Like [`load`], but keeps the diagnostics structured (an unreadable or unknown
/// model is one diagnostic without a place).
fn load_structured(spec: &str) -> Result<Loaded, Diagnostics> {
    let (file_name, text) = read_source(spec).map_err(|e| match e {
        SourceError::Unreadable(e) => Diagnostics::read_error(spec, e),
        SourceError::Unknown => Diagnostics::io_error(
            spec,
            &std::io::Error::new(std::io::ErrorKind::NotFound, "no such file or built-in model"),
        ),
    })?;
    compile_text(file_name, &text)
}

/// The model summary as JSON: sizes, wings, joints, actuators, masses, parameters.
fn summary_json(loaded: &Loaded) -> Value {
    let s = &loaded.symbolic;
    let geo = s.geometry(&s.default_params());
    let wings: Vec<Value> = geo
        .wings
        .iter()
        .enumerate()
        .map(|(w, wing)| {
            let j = joint_counts(loaded, Some(w));
            json!({
                "name": wing.name,
                "side": if wing.side > 0.0 { "right" } else { "left" },
                "mirror_of": wing.mirror_of,
                "masses": wing.n_masses,
                "mass_kg": wing_mass(&geo, w),
                "spanwise_joints": j.spanwise,
                "chordwise_joints": j.chordwise,
                "actuators": j.actuated,
            })
        })
        .collect();
    let all = joint_counts(loaded, None);
    let axes: Vec<&str> = geo.free_axis_list().iter().map(|&a| AXES[a]).collect();
    let params: Vec<Value> = loaded
        .model
        .params
        .iter()
        .map(|p| {
            json!({
                "name": p.name,
                "kind": if p.tunable { "tunable" } else { "param" },
                "value": p.value_in_unit,
                "unit": p.unit,
                "si_value": p.value,
                "si_unit": p.si_unit,
            })
        })
        .collect();
    json!({
        "status": "ok",
        "file": loaded.file_name,
        "model": loaded.model.name,
        "masses": geo.n_masses(),
        "coordinates": {
            "total": geo.n_theta() + axes.len(),
            "shape": geo.n_masses(),
            "orientation": if geo.rotation_free { 3 } else { 0 },
            "translation": axes,
        },
        "rotation_free": geo.rotation_free,
        "joints": { "spanwise": all.spanwise, "chordwise": all.chordwise, "actuated": all.actuated },
        "actuators": all.actuated,
        "total_mass_kg": geo.total_mass(),
        "body_mass_kg": geo.body.mass,
        "wings": wings,
        "parameters": params,
    })
}

/// A number as the tools show it (the calibrated `k = 5.692090731e-3` shows as 0.005692091).
fn fmt(x: f64) -> String {
    wing_dsl::units::display_number(x)
}

#[cfg(test)]
mod tests {
    use super::fmt;

    #[test]
    fn numbers_keep_seven_significant_digits() {
        assert_eq!(fmt(5.692090731e-3), "0.005692091");
        assert_eq!(fmt(0.0125 / 1e-3), "12.5", "rounding noise of a unit conversion is hidden");
        assert_eq!(fmt(1000.0), "1000");
        assert_eq!(fmt(0.0), "0");
        assert_eq!(fmt(-0.4), "-0.4");
        assert_eq!(fmt(6.095249e-18), "6.095249e-18");
        assert_eq!(fmt(2.5e6), "2.500000e6");
    }
}
