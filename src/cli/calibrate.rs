//! `wingc calibrate MODEL --param k --omega W`: the stiffness calibration
//! (docs/model.md#paper-targets-and-calibration), by the rule of [`wing_report::modes::calibrate`].

use super::load::load;
use super::model_args::not_a_tunable;
use super::CliError;
use wing_report::modes::calibrate;

/// Elastic modes above the first listed after the calibration.
const NEXT_MODES: usize = 6;

/// Finds the value of the tunable `param` that puts the lowest elastic mode at `omega`.
pub fn run(spec: &str, param: &str, omega: f64, color: bool) -> Result<(), CliError> {
    if !(omega.is_finite() && omega > 0.0) {
        return Err(CliError::Usage(format!("--omega must be a positive frequency, got {omega}")));
    }
    let loaded = load(spec, color)?;
    let sym = &loaded.symbolic;
    let index = sym.tunables.iter().position(|t| t.name == param).ok_or_else(|| not_a_tunable(param, &loaded))?;
    let params = sym.default_params();
    let k0 = params[index];
    let model_at = |k: f64| {
        let mut p = params.clone();
        p[index] = k;
        sym.evaluate(&p).map_err(|e| wing_report::ReportError::Failed(e.to_string()))
    };
    let c = calibrate(param, k0, omega, model_at)?;
    let (k, w0, w1) = (c.value, c.default_first_omega, c.first_omega);
    println!("{param} = {k:.9e}  (from {param} = {k0} giving w1 = {w0:.6} rad/s; w^2 scales with {param})");
    println!("check: lowest elastic mode at {param} = {k:.9e} is w1 = {w1:.9} rad/s (target {omega})");
    let next: Vec<String> = c.modes.elastic().skip(1).take(NEXT_MODES).map(|m| format!("{:.4}", m.omega)).collect();
    println!("next elastic modes [rad/s]: {}", next.join(", "));
    Ok(())
}
