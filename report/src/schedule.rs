//! A speed schedule's result directory and its screen summary (docs/controllers.md#speed-schedules):
//! `schedule.json` (the schedule with what it was made from) and `<model>_schedule.h`
//! (the compiler's C template, `wing_compiler::emit::c::schedule_header`).

use crate::error::ReportError;
use crate::output::{format_f64, OutputDir};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use wing_compiler::emit::c::{schedule_file_name, schedule_header, ScheduleTable};
use wing_compiler::emit::Real;
use wing_runtime::gait::result::model_hash_text;
use wing_runtime::schedule::{FrequencyMode, Schedule, ScheduleTables};

/// `schedule.json`: the schedule (its fields at the top level) and its provenance.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ScheduleFile {
    /// The model hash of the model the schedule was solved for, `0x` and 16 hex digits.
    pub model_hash: String,
    /// The tunable parameter values it was solved with, name -> value.
    pub tunables: BTreeMap<String, f64>,
    /// The precision of the C header: `float` or `double`.
    pub real: String,
    /// The C header's file name.
    pub header: String,
    /// Number of actuators of the model.
    pub n_inputs: usize,
    /// Wall time of the solve, s.
    pub wall_s: f64,
    /// The schedule.
    #[serde(flatten)]
    pub schedule: Schedule,
}

impl ScheduleFile {
    /// The file of `schedule`, solved for the model with hash `model_hash` at `params`.
    pub fn new(
        schedule: Schedule,
        model_hash: u64,
        params: &[(String, f64)],
        real: Real,
        n_inputs: usize,
        wall_s: f64,
    ) -> ScheduleFile {
        ScheduleFile {
            model_hash: model_hash_text(model_hash),
            tunables: params.iter().cloned().collect(),
            real: real.to_string(),
            header: schedule_file_name(&schedule.model),
            n_inputs,
            wall_s,
            schedule,
        }
    }
}

fn describe(f: &ScheduleFile) -> String {
    let s = &f.schedule;
    let speeds = s.speeds();
    let freq = match s.frequency {
        FrequencyMode::Fixed(w) => format!("at w = {} rad/s", format_f64(w)),
        FrequencyMode::Search { lo, hi, .. } => {
            format!("frequency searched over [{}, {}] rad/s", format_f64(lo), format_f64(hi))
        }
    };
    let red = s.reduction.as_ref().map(|r| format!(", on a reduced model of R = {}", r.modes)).unwrap_or_default();
    let params: Vec<String> = f.tunables.iter().map(|(n, v)| format!("{n}={}", format_f64(*v))).collect();
    format!(
        "speed schedule of {} optimal gaits (effort) over {}..{} m/s, {freq}{red}, parameters {}",
        speeds.len(),
        speeds.first().map_or_else(String::new, |v| format_f64(*v)),
        speeds.last().map_or_else(String::new, |v| format_f64(*v)),
        params.join(" ")
    )
}

/// The C header of `f` in the precision it records.
pub fn header_text(f: &ScheduleFile, model_hash: u64) -> Result<String, ReportError> {
    let real: Real = f.real.parse().map_err(ReportError::Invalid)?;
    let t = ScheduleTables::new(&f.schedule);
    Ok(schedule_header(&ScheduleTable {
        model: &f.schedule.model,
        description: describe(f),
        n_model_inputs: f.n_inputs,
        speeds: t.speeds,
        omegas: t.omegas,
        u_re: t.u_re,
        u_im: t.u_im,
        joint_re: t.joint_re,
        joint_im: t.joint_im,
        wingc_version: env!("CARGO_PKG_VERSION"),
        model_hash,
        real,
    }))
}

/// Writes DIR/schedule.json and DIR/`<model>_schedule.h`. Returns the files written.
pub fn write_schedule_dir(dir: &Path, f: &ScheduleFile, model_hash: u64) -> Result<Vec<PathBuf>, ReportError> {
    // everything is computed before the directory is touched
    let header = header_text(f, model_hash)?;
    let mut out = OutputDir::create(dir)?;
    // the manifest last, so a failed write leaves none beside a missing header
    out.write_text(&f.header, &header)?;
    out.write_json("schedule.json", f)?;
    Ok(out.files().to_vec())
}

fn pct(x: f64) -> String {
    format!("{:+.3} %", 100.0 * x)
}

/// The summary `wingc gait schedule` prints: the grid gaits, the midpoint errors, warnings.
pub fn summary_table(f: &ScheduleFile) -> String {
    let s = &f.schedule;
    let mut out = String::new();
    let _ = writeln!(out, "{}", describe(f));
    let _ = writeln!(out, "  interpolation: {} (z / sqrt(v) linear in v)", s.interpolation);
    let _ = writeln!(
        out,
        "  {:>8} {:>10} {:>13} {:>11} {:>9} {:>9} {:>6}",
        "v m/s", "w rad/s", "gamma", "speed (10)", "|z|/span", "joint rad", "inputs"
    );
    for p in &s.points {
        let v = p.validity.as_ref();
        let ratio = v.and_then(|v| v.deflection_ratio).map_or_else(|| "-".into(), |r| format!("{r:.3}"));
        let joint = v.map_or_else(|| "-".into(), |v| format!("{:.3}", v.max_joint_angle));
        let _ = writeln!(
            out,
            "  {:>8.4} {:>10.6} {:>13.6e} {:>11.6} {:>9} {:>9} {:>6}",
            p.speed,
            p.omega,
            p.gamma,
            p.speed_check,
            ratio,
            joint,
            p.branch.to_string()
        );
    }
    if s.points.iter().any(|p| p.limits.is_some()) {
        let _ = writeln!(out, "  torque limits (worst peak / limit, fastest speed within the limits s^2 v):");
        for p in &s.points {
            if let Some(l) = &p.limits {
                let fast = l.max_speed_within_limits.map_or_else(|| "-".into(), |v| format!("{v:.4e} m/s"));
                let _ = writeln!(
                    out,
                    "  {:>8.4} {:>10.4} {:>8} joint {:<6} {fast}",
                    p.speed,
                    l.worst_ratio,
                    if l.within_limits { "within" } else { "OVER" },
                    l.worst_joint
                );
            }
        }
    }
    let _ = writeln!(out, "  midpoint errors (interpolated gait against the gait solved there):");
    let _ = writeln!(
        out,
        "  {:>8} {:>10} {:>10} {:>11} {:>11}",
        "v m/s", "w interp", "w solved", "effort err", "speed err"
    );
    for m in &s.midpoints {
        let _ = writeln!(
            out,
            "  {:>8.4} {:>10.6} {:>10.6} {:>11} {:>11}",
            m.speed,
            m.omega_interpolated,
            m.omega_solved,
            pct(m.effort_error),
            pct(m.speed_error)
        );
    }
    let (e, v) = s.worst_errors();
    // magnitudes: no sign, which the rows above carry
    let magnitude = |x: f64| format!("{:.3} %", 100.0 * x);
    let _ = writeln!(
        out,
        "  worst |effort err| {}   worst |speed err| {}   ({:.2} s)",
        magnitude(e),
        magnitude(v),
        f.wall_s
    );
    if let (Some(a), Some(b)) = (s.points.first(), s.points.last()) {
        let (lo, hi) = (format_f64(a.speed), format_f64(b.speed));
        let _ = writeln!(out, "  outside [{lo}, {hi}] m/s the end gaits are used (clamped)");
    }
    for w in &s.warnings {
        let _ = writeln!(out, "  warning: {w}");
    }
    out
}
