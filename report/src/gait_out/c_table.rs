//! `gait_table.h`: an optimal gait as a C99 table for examples/c-controller.

use super::kind_label;
use crate::output::format_f64;
use std::fmt::Write;
use wing_runtime::gait::{GaitResult, GaitSystem};

/// Actuator values per line of the C arrays.
const VALUES_PER_LINE: usize = 4;

/// `gait_table.h`: one entry per actuator in input order,
/// `u_j(t) = gait_amplitude[j] cos(GAIT_OMEGA t + 2 pi gait_phase[j])`.
pub fn gait_table_header(r: &GaitResult, sys: &GaitSystem, params: &[(String, f64)]) -> String {
    let mut s = String::new();
    let params: Vec<String> = params.iter().map(|(n, v)| format!("{n}={}", format_f64(*v))).collect();
    let _ = writeln!(
        s,
        "/* Gait table of model `{}` written by wingc {}. Do not edit. */",
        r.model,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        s,
        "/* {} gait, cost {}, inputs {}, v_y = {} m/s, parameters {}. */",
        kind_label(r),
        r.cost_criterion.as_deref().unwrap_or("-"),
        r.branch,
        format_f64(r.v_y),
        params.join(" ")
    );
    let _ = writeln!(s, "/* u_j(t) = gait_amplitude[j] * cos(GAIT_OMEGA * t + 2 pi gait_phase[j]), N m; j in the");
    let _ = writeln!(s, "   order of the model's actuated joints (docs/gait-json.md). */");
    let _ = writeln!(s, "#ifndef GAIT_TABLE_H\n#define GAIT_TABLE_H\n");
    // model names are identifiers, safe inside a C string literal
    let _ = writeln!(s, "#define GAIT_MODEL \"{}\"", r.model.replace(['"', '\\'], "_"));
    let _ = writeln!(s, "#define GAIT_OMEGA {:?} /* rad/s */", r.omega);
    let _ = writeln!(s, "#define GAIT_N {} /* actuators (model: {}) */", r.inputs.len(), sys.n_inputs);
    let _ = writeln!(s, "#define GAIT_V_Y {:?} /* target forward speed, m/s */", r.v_y);
    if let Some(gamma) = r.gamma {
        let _ = writeln!(s, "#define GAIT_GAMMA {gamma:?} /* mean cost of the gait */");
    }
    let _ = writeln!(s);
    for (name, vals, unit) in
        [("gait_amplitude", r.input_amplitudes(), "N m"), ("gait_phase", r.input_phases(), "units of 2 pi, in [0, 1)")]
    {
        let _ = writeln!(s, "/* {unit} */\nstatic const double {name}[GAIT_N] = {{");
        for chunk in vals.chunks(VALUES_PER_LINE) {
            let items: Vec<String> = chunk.iter().map(|v| format!("{v:.17e}")).collect();
            let _ = writeln!(s, "    {},", items.join(", "));
        }
        let _ = writeln!(s, "}};\n");
    }
    let _ = writeln!(s, "#endif /* GAIT_TABLE_H */");
    s
}
