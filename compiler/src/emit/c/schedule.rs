//! A speed schedule as a C99 header (`<model>_schedule.h`) for controllers: the grid speeds,
//! frequencies and scaled phasors as const arrays, and a reentrant function that gives the
//! inputs and the joint references from the commanded speed and a caller-owned phase
//! (docs/controllers.md#speed-schedules).

use super::gait_table::{c_safe, element};
use super::keywords;
use crate::emit::{hash, Real};
use askama::Template;
use std::f64::consts::TAU;

/// Numbers per line in the arrays.
const PER_LINE: usize = 4;

/// A schedule to write as a C header (plain data, filled in by the caller).
#[derive(Clone, Debug, PartialEq)]
pub struct ScheduleTable<'a> {
    /// The model's name (a C identifier).
    pub model: &'a str,
    /// One line saying what the schedule is (the header ends it with a period).
    pub description: String,
    /// Number of actuators of the model.
    pub n_model_inputs: usize,
    /// Grid speeds, ascending, m/s.
    pub speeds: Vec<f64>,
    /// Frequency at each grid speed, rad/s.
    pub omegas: Vec<f64>,
    /// `Re(z_k / sqrt(v_k))` of the inputs, one row per grid speed.
    pub u_re: Vec<Vec<f64>>,
    /// `Im(z_k / sqrt(v_k))` of the inputs.
    pub u_im: Vec<Vec<f64>>,
    /// `Re` of the scaled joint-angle phasors of the actuated joints.
    pub joint_re: Vec<Vec<f64>>,
    /// `Im` of the scaled joint-angle phasors.
    pub joint_im: Vec<Vec<f64>>,
    /// The version of wingc writing the header.
    pub wingc_version: &'a str,
    /// The model hash of the model the schedule was solved for: the header refuses to
    /// compile against another model's header.
    pub model_hash: u64,
    /// The floating-point type of the numbers and the arithmetic.
    pub real: Real,
}

struct Vector {
    name: &'static str,
    comment: &'static str,
    lines: Vec<String>,
}

struct Table {
    name: &'static str,
    comment: &'static str,
    width: &'static str,
    rows: Vec<Vec<String>>,
}

#[derive(Template)]
#[template(path = "schedule.h.txt", escape = "none")]
struct ScheduleHeader {
    model: String,
    version: String,
    description: String,
    p: String,
    up: String,
    header: String,
    hash: String,
    real: &'static str,
    n: usize,
    nu: usize,
    nj: usize,
    n_model_inputs: usize,
    v_min: String,
    v_max: String,
    vectors: Vec<Vector>,
    tables: Vec<Table>,
    problems: Vec<String>,
    /// FNV-1a 64 of the schedule's numbers and model: tells it from another of the model.
    id: String,
    two_pi: String,
    zero: String,
    fmod: String,
    cos: String,
    sin: String,
    sqrt: String,
}

fn lines(v: &[f64], real: Real) -> Vec<String> {
    v.chunks(PER_LINE).map(|c| c.iter().map(|&x| element(x, real)).collect::<Vec<_>>().join(", ")).collect()
}

/// Why the table cannot make a header (sizes that do not match, too few speeds, speeds not
/// increasing).
fn problems(t: &ScheduleTable) -> Vec<String> {
    let n = t.speeds.len();
    let mut out = Vec::new();
    if n < 2 {
        out.push(format!("speed schedule: {n} grid speeds (at least 2 are needed)"));
    }
    if t.speeds.windows(2).any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater)) {
        out.push("speed schedule: the grid speeds do not increase".to_string());
    }
    let nu = t.u_re.first().map_or(0, Vec::len);
    let nj = t.joint_re.first().map_or(0, Vec::len);
    if nu == 0 || nj == 0 {
        out.push("speed schedule: no inputs or no joint references".to_string());
    } else if nu != t.n_model_inputs {
        // the evaluator writes a row into the caller's array of the model's inputs
        out.push(format!("speed schedule: {nu} inputs a row, but the model has {}", t.n_model_inputs));
    }
    let rows_ok = |m: &[Vec<f64>], w: usize| m.len() == n && m.iter().all(|r| r.len() == w);
    if t.omegas.len() != n
        || !rows_ok(&t.u_re, nu)
        || !rows_ok(&t.u_im, nu)
        || !rows_ok(&t.joint_re, nj)
        || !rows_ok(&t.joint_im, nj)
    {
        out.push(format!("speed schedule: the tables do not all have {n} rows of {nu} inputs and {nj} joints"));
    }
    out
}

/// The C99 header of a schedule. Never fails: inconsistent input becomes an `#error` line,
/// so the header refuses to compile instead of carrying a wrong table.
pub fn schedule_header(t: &ScheduleTable) -> String {
    let prefix = keywords::escape(t.model);
    let table = |name, comment, width, m: &[Vec<f64>]| Table {
        name,
        comment,
        width,
        rows: m.iter().map(|r| lines(r, t.real)).collect(),
    };
    let real = t.real;
    let id = {
        let rows = [&t.u_re, &t.u_im, &t.joint_re, &t.joint_im].into_iter().flat_map(|m| m.iter().flatten());
        let numbers = t.speeds.iter().chain(&t.omegas).chain(rows);
        let mut bytes: Vec<u8> = numbers.flat_map(|x| x.to_le_bytes()).collect();
        bytes.extend(t.model.bytes().chain(t.model_hash.to_le_bytes()));
        bytes.push(u8::from(real == Real::Float));
        hash::hex(wing_model::data::fnv1a(&bytes))
    };
    let header = ScheduleHeader {
        model: c_safe(t.model),
        version: c_safe(t.wingc_version),
        description: c_safe(&t.description),
        p: prefix.clone(),
        up: prefix.to_uppercase(),
        header: format!("{prefix}.h"),
        hash: hash::hex(t.model_hash),
        real: real.c_type(),
        n: t.speeds.len(),
        nu: t.u_re.first().map_or(0, Vec::len),
        nj: t.joint_re.first().map_or(0, Vec::len),
        n_model_inputs: t.n_model_inputs,
        v_min: t.speeds.first().map_or_else(|| "0".into(), |&v| real.literal(v)),
        v_max: t.speeds.last().map_or_else(|| "0".into(), |&v| real.literal(v)),
        vectors: vec![
            Vector { name: "speed", comment: "grid speeds v_k, m/s", lines: lines(&t.speeds, real) },
            Vector { name: "omega", comment: "frequency at v_k, rad/s", lines: lines(&t.omegas, real) },
        ],
        tables: vec![
            table("u_re", "Re(z_k / sqrt(v_k)), inputs, N m / sqrt(m/s)", "NU", &t.u_re),
            table("u_im", "Im(z_k / sqrt(v_k))", "NU", &t.u_im),
            table("joint_re", "Re of the scaled joint-angle phasors, rad / sqrt(m/s)", "NJ", &t.joint_re),
            table("joint_im", "Im of the scaled joint-angle phasors", "NJ", &t.joint_im),
        ],
        problems: problems(t),
        id,
        two_pi: real.literal(TAU),
        zero: real.literal(0.0),
        fmod: real.math("fmod"),
        cos: real.math("cos"),
        sin: real.math("sin"),
        sqrt: real.math("sqrt"),
    };
    match header.render() {
        // the template engine drops the final newline
        Ok(text) => text + "\n",
        Err(e) => format!("#error \"wingc: template error: {}\"\n", c_safe(&e.to_string())),
    }
}

/// The file name of a model's schedule header: `<model>_schedule.h`.
pub fn schedule_file_name(model: &str) -> String {
    format!("{}_schedule.h", keywords::escape(model))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(real: Real) -> ScheduleTable<'static> {
        ScheduleTable {
            model: "triangular",
            description: "speed schedule".into(),
            n_model_inputs: 2,
            speeds: vec![0.1, 0.2, 0.3],
            omegas: vec![4.0, 4.0, 4.0],
            u_re: vec![vec![1.0, 2.0]; 3],
            u_im: vec![vec![0.5, 0.25]; 3],
            joint_re: vec![vec![0.1, 0.2]; 3],
            joint_im: vec![vec![0.0, 0.3]; 3],
            wingc_version: "0.1.0",
            model_hash: 0x0123_4567_89ab_cdef,
            real,
        }
    }

    #[test]
    fn the_header_has_the_macros_tables_and_function() {
        let text = schedule_header(&table(Real::Double));
        for needle in [
            "#define TRIANGULAR_SCHEDULE_N 3 ",
            "#define TRIANGULAR_SCHEDULE_NU 2 ",
            "#define TRIANGULAR_SCHEDULE_NJ 2 ",
            "#define TRIANGULAR_SCHEDULE_MODEL_HASH 0x0123456789abcdefULL",
            "[(TRIANGULAR_MODEL_HASH == TRIANGULAR_SCHEDULE_MODEL_HASH) ? 1 : -1]",
            "static const triangular_schedule_real triangular_schedule_u_re[TRIANGULAR_SCHEDULE_N][TRIANGULAR_SCHEDULE_NU]",
            "static inline int triangular_schedule_eval(",
            "p = fmod(*phase + w * dt, two_pi);",
        ] {
            assert!(text.contains(needle), "missing `{needle}` in\n{text}");
        }
        assert!(!text.contains("#error \"speed schedule:"), "{text}");
        let float = schedule_header(&table(Real::Float));
        assert!(
            float.contains("typedef float triangular_schedule_real;")
                && float.contains("fmodf(")
                && float.contains("sinf(p)")
        );
        assert!(float.contains("two_pi = 6.2831855f;"), "{float}");
        assert_eq!(schedule_file_name("triangular"), "triangular_schedule.h");
    }

    #[test]
    fn inconsistent_tables_become_error_lines() {
        let mut t = table(Real::Double);
        t.speeds = vec![0.2, 0.1, 0.3];
        t.u_im.pop();
        let text = schedule_header(&t);
        assert!(text.contains("#error \"speed schedule: the grid speeds do not increase\""), "{text}");
        assert!(text.contains("do not all have 3 rows"), "{text}");
        t.speeds = vec![0.1];
        assert!(schedule_header(&t).contains("1 grid speeds (at least 2 are needed)"));
        // rows as wide as another model's inputs, with this model's input count recorded
        let mut wide = table(Real::Double);
        wide.u_re.iter_mut().chain(&mut wide.u_im).for_each(|r| r.push(0.0));
        let text = schedule_header(&wide);
        assert!(text.contains("#error \"speed schedule: 3 inputs a row, but the model has 2\""), "{text}");
    }
}
