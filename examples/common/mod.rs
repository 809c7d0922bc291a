//! What the measurement examples of docs/scale.md share: the lattice spacings asked for on
//! the command line, and the paper's triangular model compiled at one of them.

use wing_report::load::{compile_text, override_params, prepare, read_source};
use wing_runtime::BilinearModel;

/// The spacings of the first argument that is not a flag (`D,D,...`), else `default`.
pub fn spacings(default: &[f64]) -> Vec<f64> {
    std::env::args()
        .skip(1)
        .find(|a| !a.starts_with("--"))
        .map(|v| v.split(',').filter_map(|x| x.parse().ok()).collect())
        .unwrap_or_else(|| default.to_vec())
}

/// The triangular model at lattice spacing `d` (m), or why it could not be built.
pub fn triangular_at(d: f64) -> Result<BilinearModel, String> {
    let (_, text) = read_source("triangular").map_err(|e| format!("the built-in model: {e:?}"))?;
    let text = override_params(&text, &[("d".into(), d)]).map_err(|e| e.to_string())?;
    let loaded = compile_text("triangular.wing".into(), &text).map_err(|_| format!("does not compile at d = {d}"))?;
    Ok(prepare(loaded, &[]).map_err(|e| e.to_string())?.bilinear)
}
