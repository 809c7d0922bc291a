//! `gait_table.h`: an optimal gait as a C99 table for examples/c-controller, written by
//! the compiler's C template (`wing_compiler::emit::c::gait_table`).

use super::kind_label;
use crate::error::ReportError;
use crate::output::format_f64;
use wing_compiler::emit::c::{gait_table, GaitTable};
use wing_compiler::emit::Real;
use wing_runtime::gait::{GaitResult, GaitSystem};

/// The model hash a gait records (`0x` and 16 hex digits), when it records one.
pub fn recorded_hash(r: &GaitResult) -> Result<Option<u64>, ReportError> {
    let Some(text) = &r.model_hash else { return Ok(None) };
    let digits = text.strip_prefix("0x").unwrap_or(text);
    u64::from_str_radix(digits, 16)
        .map(Some)
        .map_err(|_| ReportError::Failed(format!("the gait's model hash `{text}` is not 0x and 16 hex digits")))
}

/// `gait_table.h` in double precision (see [`gait_table_header_in`]).
pub fn gait_table_header(r: &GaitResult, sys: &GaitSystem, params: &[(String, f64)]) -> Result<String, ReportError> {
    gait_table_header_in(r, sys, params, Real::Double)
}

/// `gait_table.h`: one entry per actuator in input order,
/// `u_j(t) = <p>_gait_amplitude[j] cos(<P>_GAIT_OMEGA t + 2 pi <p>_gait_phase[j])`, in precision `real`;
/// it checks the model header's hash at compile time when the gait records one. Fails when
/// the gait records other tunable values than `params` (the table would carry the wrong
/// description and be used at the wrong parameters).
pub fn gait_table_header_in(
    r: &GaitResult,
    sys: &GaitSystem,
    params: &[(String, f64)],
    real: Real,
) -> Result<String, ReportError> {
    let model_hash = recorded_hash(r)?;
    if let Some(problem) = model_hash.and_then(|h| r.provenance_mismatch(h, params)) {
        return Err(ReportError::Failed(format!("refusing to write gait_table.h: {problem}")));
    }
    let params: Vec<String> = params.iter().map(|(n, v)| format!("{n}={}", format_f64(*v))).collect();
    let cost = r.cost_criterion.map_or_else(|| "-".to_string(), |c| c.to_string());
    Ok(gait_table(&GaitTable {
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
        model_hash,
        real,
    }))
}
