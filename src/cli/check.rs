//! `wingc check MODEL`: validate and summarize.

use super::load::load;
use super::CliError;
use wing_runtime::geometry::JointKind;

/// Prints the summary of a valid model (or its diagnostics).
pub fn run(spec: &str, color: bool) -> Result<(), CliError> {
    let loaded = load(spec, color)?;
    print!("{}", summary(&loaded));
    Ok(())
}

/// The text summary of `wingc check`.
pub fn summary(loaded: &super::load::Loaded) -> String {
    use std::fmt::Write;
    let m = &loaded.model;
    let s = &loaded.symbolic;
    let geo = s.geometry(&s.default_params());
    let mut out = String::new();
    let _ = writeln!(out, "model {} ({}): ok", m.name, loaded.file_name);
    let _ = writeln!(out, "wings:");
    for (w, wing) in geo.wings.iter().enumerate() {
        let span = s.lattice.joints.iter().filter(|j| j.wing == w && j.kind != JointKind::Chord).count();
        let chord = s.lattice.joints.iter().filter(|j| j.wing == w && j.kind == JointKind::Chord).count();
        let act = s.lattice.joints.iter().filter(|j| j.wing == w && j.actuated).count();
        let side = if wing.side > 0.0 { "right" } else { "left" };
        let mirror = wing.mirror_of.as_ref().map(|o| format!(", mirror of {o}")).unwrap_or_default();
        let _ = writeln!(
            out,
            "  {:<10} {side:<5} {:>6} masses  {:>6} spanwise joints  {:>6} chordwise joints  {:>6} actuators{mirror}",
            wing.name, wing.n_masses, span, chord, act
        );
    }
    let n = geo.n_masses();
    let axes: Vec<&str> = geo.free_axis_list().iter().map(|&a| ["x", "y", "z"][a]).collect();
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
        let unit = if p.unit.is_empty() { String::new() } else { format!(" [{}]", p.unit) };
        let _ = writeln!(out, "  {kind:<7} {:<width$} = {}{unit}", p.name, fmt(p.value));
    }
    out
}

fn fmt(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e6) {
        format!("{x:.6e}")
    } else {
        let s = format!("{x:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}
