//! `wingc calibrate MODEL --param k --omega W`: the stiffness calibration of MODEL.md 7.3.

use super::load::load;
use super::CliError;
use wing_runtime::modes::natural_modes;

/// Finds the value of the tunable `param` that puts the lowest elastic mode at `omega`.
///
/// Every joint stiffness is proportional to `param` and `J0` does not depend on it,
/// so `w^2` scales linearly: one solve gives the value, a second one verifies it.
pub fn run(spec: &str, param: &str, omega: f64, color: bool) -> Result<(), CliError> {
    if !(omega.is_finite() && omega > 0.0) {
        return Err(CliError::Usage(format!("--omega must be a positive frequency, got {omega}")));
    }
    let loaded = load(spec, color)?;
    let sym = &loaded.symbolic;
    let Some(index) = sym.tunables.iter().position(|t| t.name == param) else {
        let names: Vec<&str> = sym.tunables.iter().map(|t| t.name.as_str()).collect();
        return Err(CliError::Failed(format!(
            "`{param}` is not a tunable parameter of {} (tunables: {})",
            loaded.model.name,
            if names.is_empty() { "none".to_string() } else { names.join(", ") }
        )));
    };
    let mut params = sym.default_params();
    let first = |params: &[f64]| -> Result<(f64, Vec<f64>), CliError> {
        let bil = sym.evaluate(params).map_err(|e| CliError::Failed(e.to_string()))?;
        let modes = natural_modes(&bil).map_err(|e| CliError::Failed(e.to_string()))?;
        let list: Vec<f64> = modes.elastic().map(|m| m.omega).collect();
        match list.first() {
            Some(&w) if w > 0.0 => Ok((w, list)),
            _ => Err(CliError::Failed(format!("the model has no elastic mode at {param} = {}", params[index]))),
        }
    };
    let (w0, _) = first(&params)?;
    let k0 = params[index];
    let k = k0 * (omega / w0).powi(2);
    params[index] = k;
    let (w1, list) = first(&params)?;
    println!("{param} = {k:.9e}  (from {param} = {k0} giving w1 = {w0:.6} rad/s; w^2 scales with {param})");
    println!("check: lowest elastic mode at {param} = {k:.9e} is w1 = {w1:.9} rad/s (target {omega})");
    let next: Vec<String> = list.iter().skip(1).take(6).map(|w| format!("{w:.4}")).collect();
    println!("next elastic modes [rad/s]: {}", next.join(", "));
    if ((w1 - omega) / omega).abs() > 1e-6 {
        return Err(CliError::Failed(format!(
            "w1 does not scale with `{param}` (got {w1} instead of {omega}): the joint stiffness is not proportional to it"
        )));
    }
    Ok(())
}
