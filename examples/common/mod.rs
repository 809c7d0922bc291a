//! What the measurement examples of docs/scale.md share: the lattice spacings asked for on
//! the command line, a built-in model compiled at one of them, and the plain sparse
//! arithmetic the solver measurements time.

// each example compiles this module by itself and uses only part of it
#![allow(dead_code)]

use faer::sparse::SparseColMat;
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

/// The value of the flag `--name=VALUE`, if given.
pub fn flag(name: &str) -> Option<String> {
    let prefix = format!("--{name}=");
    std::env::args().skip(1).find_map(|a| a.strip_prefix(&prefix).map(str::to_string))
}

/// The paper's triangular model at lattice spacing `d` (m), or why it could not be built.
pub fn triangular_at(d: f64) -> Result<BilinearModel, String> {
    model_at("triangular", d)
}

/// The built-in model `name` at lattice spacing `d` (m), or why it could not be built.
pub fn model_at(name: &str, d: f64) -> Result<BilinearModel, String> {
    let (_, text) = read_source(name).map_err(|e| format!("the built-in model {name}: {e:?}"))?;
    let text = override_params(&text, &[("d".into(), d)]).map_err(|e| e.to_string())?;
    let loaded =
        compile_text(format!("{name}.wing"), &text).map_err(|_| format!("{name} does not compile at d = {d}"))?;
    Ok(prepare(loaded, &[]).map_err(|e| e.to_string())?.bilinear)
}

/// `y = A x` over the stored entries of `a` (both triangles stored).
pub fn product(a: &SparseColMat<usize, f64>, x: &[f64], y: &mut [f64]) {
    y.fill(0.0);
    let (cols, rows, vals) = (a.col_ptr(), a.row_idx(), a.val());
    for (j, xj) in x.iter().enumerate() {
        for k in cols[j]..cols[j + 1] {
            y[rows[k]] += vals[k] * xj;
        }
    }
}

/// The dot product of two vectors of one length.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A fixed pseudo-random vector of length `n` in `[-0.5, 0.5)` (a linear congruential
/// sequence): the same right-hand side on every run.
pub fn pseudo_random(n: usize) -> Vec<f64> {
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    (0..n)
        .map(|_| {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect()
}
