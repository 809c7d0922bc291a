//! The reduced plant as a C99 header (`<model>_plant.h`): the projected matrices of a
//! reduced model (10) as constant arrays and a fixed-step implicit-midpoint integrator with
//! the forward speed a state (docs/generated-code.md#the-reduced-plant-header). The
//! arithmetic is that of `wing_runtime::reduce::Plant::step`, in the same order.

use super::gait_table::{c_safe, element};
use super::keywords;
use crate::emit::{hash, Real, FORMAT_VERSION};
use askama::Template;
use wing_model::ReducedPlant;

/// Numbers per line in the arrays.
const PER_LINE: usize = 4;
/// Most fixed-point iterations on the midpoint speed (the Rust stepper's `PLANT_MAX_ITERATIONS`).
pub const PLANT_MAX_ITERATIONS: usize = 12;
/// Tolerance of the midpoint speed in double (the Rust stepper's `PLANT_TOL_DOUBLE`).
pub const PLANT_TOL_DOUBLE: f64 = 1e-12;
/// Tolerance in float: a few hundred float epsilons, the rounding floor of the speed update.
pub const PLANT_TOL_FLOAT: f64 = 1e-5;

pub(super) struct CArray {
    pub(super) name: &'static str,
    pub(super) doc: String,
    pub(super) len: usize,
    pub(super) lines: Vec<String>,
}

/// Constant array lines of `values` in precision `real`.
pub(super) fn lines(values: &[f64], real: Real) -> Vec<String> {
    values.chunks(PER_LINE).map(|c| c.iter().map(|&x| element(x, real)).collect::<Vec<_>>().join(", ")).collect()
}

#[derive(Template)]
#[template(path = "plant.h.txt", escape = "none")]
struct PlantHeader {
    model: String,
    version: String,
    description: String,
    p: String,
    up: String,
    guard: String,
    real: &'static str,
    format_version: u32,
    hash: String,
    r: usize,
    nu: usize,
    state_len: usize,
    workspace_len: usize,
    is_float: u8,
    max_iterations: usize,
    tol: String,
    m_t: String,
    a_y: String,
    v_y: String,
    arrays: Vec<CArray>,
    fabs: String,
    zero: String,
    one: String,
    two: String,
    half: String,
    quarter: String,
}

/// The header's file name for a model: `<model>_plant.h`.
pub fn plant_file_name(model: &str) -> String {
    format!("{}_plant.h", keywords::escape(model))
}

/// One line describing the plant (basis, size, parameters).
fn description(p: &ReducedPlant) -> String {
    let params: Vec<String> = p.tunables.iter().map(|(k, v)| format!("{k}={v}")).collect();
    let at = if p.frequencies.is_empty() {
        String::new()
    } else {
        let w: Vec<String> = p.frequencies.iter().map(|w| format!("{w}")).collect();
        format!(" enriched at w = {} rad/s", w.join(", "))
    };
    let params = if params.is_empty() { "no tunables".to_string() } else { format!("parameters {}", params.join(" ")) };
    format!("R = {} {} basis{at} of {} coordinates, {params}", p.r, p.basis, p.n_theta_full)
}

/// The C99 header of a reduced plant. The plant must pass [`ReducedPlant::check`]; a plant
/// that does not becomes an `#error` line, so the header refuses to compile.
pub fn plant_header(p: &ReducedPlant, real: Real, wingc_version: &str) -> String {
    let prefix = keywords::escape(&p.model);
    let up = prefix.to_uppercase();
    if let Err(why) = p.check() {
        return format!("#error \"wingc: reduced plant of model {}: {}\"\n", c_safe(&p.model), c_safe(&why));
    }
    let (r, l) = (p.r, p.n_inputs);
    let arr = |name, doc: &str, v: &[f64]| CArray { name, doc: doc.to_string(), len: v.len(), lines: lines(v, real) };
    let arrays = vec![
        arr("j0", "V^T J0 V, R x R, row-major", &p.j0),
        arr("d", "V^T D V", &p.d),
        arr("k", "V^T K V", &p.k),
        arr("lambda", "V^T Lambda V", &p.lambda),
        arr("q_y", "V^T Q_y V", &p.q_y),
        arr("b", "V^T B, R x NU, row-major", &p.b),
    ];
    let tol = match real {
        Real::Double => PLANT_TOL_DOUBLE,
        Real::Float => PLANT_TOL_FLOAT,
    };
    let header = PlantHeader {
        model: c_safe(&p.model),
        version: c_safe(wingc_version),
        description: c_safe(&description(p)),
        guard: format!("WINGC_{up}_PLANT_H"),
        p: prefix,
        up,
        real: real.c_type(),
        format_version: FORMAT_VERSION,
        hash: hash::hex(p.hash().unwrap_or_default()),
        r,
        nu: l,
        state_len: 2 * r + 1,
        workspace_len: r * r + 3 * r,
        is_float: u8::from(real == Real::Float),
        max_iterations: PLANT_MAX_ITERATIONS,
        tol: real.literal(tol),
        m_t: element(p.m_t, real),
        a_y: element(p.a_y, real),
        v_y: element(p.v_y, real),
        arrays,
        fabs: real.math("fabs"),
        zero: real.literal(0.0),
        one: real.literal(1.0),
        two: real.literal(2.0),
        half: real.literal(0.5),
        quarter: real.literal(0.25),
    };
    match header.render() {
        Ok(text) => text + "\n",
        Err(e) => format!("#error \"wingc: template error: {}\"\n", c_safe(&e.to_string())),
    }
}
