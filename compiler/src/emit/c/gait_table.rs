//! A gait as a C99 table (`gait_table.h`) for controllers: the frequency, the target
//! speed and, per actuator, `u_j(t) = <p>_gait_amplitude[j] cos(<P>_GAIT_OMEGA t + 2 pi
//! <p>_gait_phase[j])`, every name prefixed by the model's (`triangular_gait_amplitude`,
//! `TRIANGULAR_GAIT_OMEGA`), so tables of several models share a translation unit.

use super::keywords;
use crate::emit::{float_literal, hash, Real};
use askama::Template;

/// Numbers per line in the amplitude and phase arrays.
const PER_LINE: usize = 4;

/// A gait to write as a C table (plain data, filled in by the caller).
#[derive(Clone, Debug, PartialEq)]
pub struct GaitTable<'a> {
    /// The model's name (a C identifier).
    pub model: &'a str,
    /// One line saying what the gait is, e.g. `optimal gait, cost effort, inputs both,
    /// v_y = 0.4 m/s, parameters k=0.05` (the table ends it with a period).
    pub description: String,
    /// Frequency, rad/s.
    pub omega: f64,
    /// Target forward speed, m/s.
    pub v_y: f64,
    /// Number of actuators of the model.
    pub n_model_inputs: usize,
    /// Mean cost of the gait, when known.
    pub gamma: Option<f64>,
    /// Input amplitudes, N m, one per actuator in the order of the actuated joints.
    pub amplitudes: Vec<f64>,
    /// Input phases in units of 2 pi, in [0, 1), one per amplitude.
    pub phases: Vec<f64>,
    /// The version of wingc writing the table.
    pub wingc_version: &'a str,
    /// The model hash of the model the gait was solved for (its header's `<PREFIX>_MODEL_HASH`):
    /// the table refuses to compile against another model's header. `None` when unknown
    /// (then only the input count is checked).
    pub model_hash: Option<u64>,
    /// The floating-point type of the table's numbers.
    pub real: Real,
}

struct CArray {
    name: &'static str,
    unit: &'static str,
    lines: Vec<String>,
}

#[derive(Template)]
#[template(path = "gait_table.h.txt", escape = "none")]
struct GaitHeader {
    model: String,
    version: String,
    description: String,
    omega: String,
    v_y: String,
    n: usize,
    n_model_inputs: usize,
    gamma: Option<String>,
    arrays: Vec<CArray>,
    needs_math: bool,
    problems: Vec<String>,
    up: String,
    p: String,
    header: String,
    hash: Option<String>,
    real: &'static str,
    id: String,
}

/// Text that can sit inside a C comment or string literal: no comment end, quote or backslash.
pub(crate) fn c_safe(text: &str) -> String {
    text.replace("*/", "* /").replace(['"', '\\'], "_")
}

/// An array element: in double 17 significant digits in exponent form (reads back
/// exactly), in float 9 with an `f` suffix; `NAN` / `INFINITY` (from math.h) when not finite.
pub(crate) fn element(x: f64, real: Real) -> String {
    match real {
        _ if !x.is_finite() => float_literal(x),
        Real::Double => format!("{x:.17e}"),
        Real::Float if (x as f32).is_finite() => format!("{:.8e}f", x as f32),
        Real::Float => float_literal(f64::from(x as f32)),
    }
}

/// The C99 header `gait_table.h` of a gait. Never fails: inconsistent input (as many
/// phases as amplitudes is required) becomes an `#error` line, so the header refuses to
/// compile instead of carrying a wrong table.
pub fn gait_table(t: &GaitTable) -> String {
    let n = t.amplitudes.len();
    let mut problems = Vec::new();
    if t.phases.len() != n {
        problems.push(format!("gait table: {n} amplitudes but {} phases", t.phases.len()));
    }
    if n == 0 {
        problems.push("gait table: the gait has no inputs".to_string());
    }
    let values = [t.omega, t.v_y].into_iter().chain(t.gamma).chain(t.amplitudes.iter().copied());
    let finite = |x: f64| match t.real {
        Real::Double => x.is_finite(),
        Real::Float => (x as f32).is_finite(),
    };
    let needs_math = values.chain(t.phases.iter().copied()).any(|x| !finite(x));
    let lines = |v: &[f64]| -> Vec<String> {
        v.chunks(PER_LINE).map(|c| c.iter().map(|&x| element(x, t.real)).collect::<Vec<_>>().join(", ")).collect()
    };
    let prefix = keywords::escape(t.model);
    // what tells one table from another: every number and name it carries
    let id = {
        let numbers = [t.omega, t.v_y, t.gamma.unwrap_or(f64::NAN)].into_iter().chain(t.amplitudes.iter().copied());
        let mut bytes: Vec<u8> = numbers.chain(t.phases.iter().copied()).flat_map(f64::to_le_bytes).collect();
        bytes.extend(t.model.bytes().chain(t.model_hash.unwrap_or(0).to_le_bytes()));
        bytes.push(u8::from(t.real == Real::Float));
        hash::hex(wing_model::data::fnv1a(&bytes))
    };
    let arrays = if n == 0 {
        Vec::new()
    } else {
        vec![
            CArray { name: "amplitude", unit: "N m", lines: lines(&t.amplitudes) },
            CArray { name: "phase", unit: "units of 2 pi, in [0, 1)", lines: lines(&t.phases) },
        ]
    };
    let header = GaitHeader {
        model: c_safe(t.model),
        version: c_safe(t.wingc_version),
        description: c_safe(&t.description),
        omega: t.real.literal(t.omega),
        v_y: t.real.literal(t.v_y),
        n,
        n_model_inputs: t.n_model_inputs,
        gamma: t.gamma.map(|g| t.real.literal(g)),
        arrays,
        needs_math,
        problems,
        up: prefix.to_uppercase(),
        p: prefix.clone(),
        header: format!("{prefix}.h"),
        hash: t.model_hash.map(hash::hex),
        real: t.real.c_type(),
        id,
    };
    match header.render() {
        // the template engine drops the final newline
        Ok(text) => text + "\n",
        // rendering into a String cannot fail; keep the failure visible in the output anyway
        Err(e) => format!("#error \"wingc: template error: {}\"\n", c_safe(&e.to_string())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> GaitTable<'static> {
        GaitTable {
            model: "triangular",
            description: "optimal gait, cost effort, inputs both, v_y = 0.4 m/s, parameters k=0.05".into(),
            omega: 12.5,
            v_y: 0.4,
            n_model_inputs: 6,
            gamma: Some(0.001),
            amplitudes: vec![1.0, 0.5, 0.25, 0.125, 2e-7],
            phases: vec![0.0, 0.25, 0.5, 0.75, 0.1],
            wingc_version: "0.1.0",
            model_hash: Some(0x0123_4567_89ab_cdef),
            real: Real::Double,
        }
    }

    #[test]
    fn the_table_has_the_macros_and_arrays_of_the_gait() {
        let expected = "\
/* Gait table of model `triangular` written by wingc 0.1.0. Do not edit. */
/* optimal gait, cost effort, inputs both, v_y = 0.4 m/s, parameters k=0.05. */
/* u_j(t) = triangular_gait_amplitude[j] * cos(TRIANGULAR_GAIT_OMEGA * t + 2 pi triangular_gait_phase[j]), N m;
   j in the order of the model's actuated joints. Include the model header triangular.h
   first: the table checks at compile time that it was made for that model. */
#ifdef WINGC_TRIANGULAR_GAIT_H
/* One gait table of a model per translation unit (tables of other models may sit beside
   it): the same one included again is skipped, a different one is an error. */
#if TRIANGULAR_GAIT_ID != 0x82770b539cb6f7f6ULL
#error \"a second, different gait table of model triangular in one translation unit (each file may include one per model; for several gaits use a speed schedule, wingc gait schedule)\"
#endif
#else
#define WINGC_TRIANGULAR_GAIT_H
#define TRIANGULAR_GAIT_ID 0x82770b539cb6f7f6ULL /* FNV-1a 64 of the table's contents */

#ifndef TRIANGULAR_MODEL_HASH
#error \"gait table of model triangular: include the model header triangular.h before this table\"
#endif
/* A compile error here (negative array size) means the gait was made for another model, or
   for other parameter defaults, than the included triangular.h: solve the gait again. */
#define TRIANGULAR_GAIT_MODEL_HASH 0x0123456789abcdefULL /* TRIANGULAR_MODEL_HASH of the model solved for */
typedef char triangular_gait_is_for_this_model[(TRIANGULAR_MODEL_HASH == TRIANGULAR_GAIT_MODEL_HASH) ? 1 : -1];
typedef char triangular_gait_has_the_model_inputs[(TRIANGULAR_N_INPUTS == 6) ? 1 : -1];

/* The floating-point type of the table's numbers. */
typedef double triangular_gait_real;

#define TRIANGULAR_GAIT_MODEL \"triangular\"
#define TRIANGULAR_GAIT_OMEGA 12.5 /* rad/s */
#define TRIANGULAR_GAIT_N 5 /* actuators (model: 6) */
#define TRIANGULAR_GAIT_V_Y 0.4 /* target forward speed, m/s */
#define TRIANGULAR_GAIT_GAMMA 0.001 /* mean cost of the gait */

/* N m */
static const triangular_gait_real triangular_gait_amplitude[TRIANGULAR_GAIT_N] = {
    1.00000000000000000e0, 5.00000000000000000e-1, 2.50000000000000000e-1, 1.25000000000000000e-1,
    1.99999999999999991e-7,
};

/* units of 2 pi, in [0, 1) */
static const triangular_gait_real triangular_gait_phase[TRIANGULAR_GAIT_N] = {
    0.00000000000000000e0, 2.50000000000000000e-1, 5.00000000000000000e-1, 7.50000000000000000e-1,
    1.00000000000000006e-1,
};

#endif /* WINGC_TRIANGULAR_GAIT_H */
";
        assert_eq!(gait_table(&table()), expected);
        // the identity follows the contents, and only them
        let id = |t: &GaitTable| {
            gait_table(t).lines().find(|l| l.starts_with("#define TRIANGULAR_GAIT_ID")).map(String::from)
        };
        let mut other = table();
        other.phases[4] = 0.2;
        assert_ne!(id(&table()), id(&other));
        other = table();
        other.description = "described otherwise".into();
        assert_eq!(id(&table()), id(&other));
    }

    #[test]
    fn no_gamma_no_macro_and_bad_input_becomes_an_error_line() {
        let mut t = table();
        t.gamma = None;
        t.description = "a */ b \"c\"".into();
        let text = gait_table(&t);
        assert!(!text.contains("GAIT_GAMMA"));
        assert!(text.contains("/* a * / b _c_. */"), "{text}");
        // no problem line (the `#error` of a missing model header is always there)
        assert!(!text.contains("#error \"gait table:") && !text.contains("math.h"));
        t.phases.pop();
        t.omega = f64::NAN;
        let text = gait_table(&t);
        assert!(text.contains("#error \"gait table: 5 amplitudes but 4 phases\""), "{text}");
        assert!(text.contains("#include <math.h>") && text.contains("#define TRIANGULAR_GAIT_OMEGA NAN"), "{text}");
        t.amplitudes.clear();
        t.phases.clear();
        let text = gait_table(&t);
        assert!(
            text.contains("#error \"gait table: the gait has no inputs\"")
                && !text.contains("gait_phase[TRIANGULAR_GAIT_N]")
        );
    }

    #[test]
    fn float_tables_have_float_literals_and_no_hash_means_no_hash_check() {
        let mut t = table();
        t.real = Real::Float;
        t.model_hash = None;
        let text = gait_table(&t);
        assert!(
            text.contains("typedef float triangular_gait_real;")
                && text.contains("#define TRIANGULAR_GAIT_OMEGA 12.5f"),
            "{text}"
        );
        assert!(text.contains("    1.00000000e0f, 5.00000000e-1f,"), "{text}");
        assert!(!text.contains("GAIT_MODEL_HASH") && text.contains("TRIANGULAR_N_INPUTS == 6"), "{text}");
        assert!(text.contains("#ifndef TRIANGULAR_MODEL_HASH"), "the model header is still required");
    }
}
