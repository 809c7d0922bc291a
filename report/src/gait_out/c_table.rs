//! `gait_table.h`: an optimal gait as a C99 table for examples/c-controller, written by
//! the compiler's C template (`wing_compiler::emit::c::gait_table`).

use super::kind_label;
use crate::output::format_f64;
use wing_compiler::emit::c::{gait_table, GaitTable};
use wing_runtime::gait::{GaitResult, GaitSystem};

/// `gait_table.h`: one entry per actuator in input order,
/// `u_j(t) = gait_amplitude[j] cos(GAIT_OMEGA t + 2 pi gait_phase[j])`.
pub fn gait_table_header(r: &GaitResult, sys: &GaitSystem, params: &[(String, f64)]) -> String {
    let params: Vec<String> = params.iter().map(|(n, v)| format!("{n}={}", format_f64(*v))).collect();
    let cost = r.cost_criterion.map_or_else(|| "-".to_string(), |c| c.to_string());
    gait_table(&GaitTable {
        model: &r.model,
        description: format!(
            "{} gait, cost {cost}, inputs {}, v_y = {} m/s, parameters {}",
            kind_label(r),
            r.branch,
            format_f64(r.v_y),
            params.join(" ")
        ),
        omega: r.omega,
        v_y: r.v_y,
        n_model_inputs: sys.n_inputs,
        gamma: r.gamma,
        amplitudes: r.input_amplitudes(),
        phases: r.input_phases(),
        wingc_version: env!("CARGO_PKG_VERSION"),
    })
}
