//! A discrete-time state-space model `(A, B, C)` of a reduced plant as a C99 header
//! (`<model>_ss.h`, docs/generated-code.md#the-state-space-header): plain constant arrays
//! and their sizes as macros.

use super::gait_table::{c_safe, element};
use super::keywords;
use super::plant::{lines, CArray};
use crate::emit::{hash, Real, FORMAT_VERSION};
use askama::Template;

/// A consecutive group of output rows of `C` (for example the joint angles).
#[derive(Clone, Debug, PartialEq)]
pub struct OutputGroup {
    /// Macro suffix (`FORWARD_VELOCITY` gives `<MODEL>_SS_Y_FORWARD_VELOCITY`, the first row).
    pub name: String,
    /// First row.
    pub first: usize,
    /// Number of rows.
    pub count: usize,
    /// What the rows measure, with the unit.
    pub doc: String,
}

/// A state-space model to write (plain data, filled in by the caller).
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpaceTable<'a> {
    /// The model's name.
    pub model: &'a str,
    /// One line saying what the plant is (basis, parameters).
    pub description: String,
    /// The model hash of the model reduced.
    pub model_hash: u64,
    /// Number of reduced coordinates `R`.
    pub r: usize,
    /// Number of inputs.
    pub nu: usize,
    /// Sample time, s.
    pub dt: f64,
    /// Speed linearized at, m/s.
    pub v0: f64,
    /// `A`, row-major, `(2R+1)^2`.
    pub a: Vec<f64>,
    /// `B`, row-major, `(2R+1) x nu`.
    pub b: Vec<f64>,
    /// `C`, row-major, `ny x (2R+1)`.
    pub c: Vec<f64>,
    /// The output groups, in row order, covering every row of `C`.
    pub groups: Vec<OutputGroup>,
    /// The version of wingc writing the header.
    pub wingc_version: &'a str,
    /// The floating-point type.
    pub real: Real,
}

struct Group {
    name: String,
    first: usize,
    end: usize,
    count: usize,
    doc: String,
}

#[derive(Template)]
#[template(path = "state_space.h.txt", escape = "none")]
struct SsHeader {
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
    nx: usize,
    ny: usize,
    dt: String,
    v0: String,
    groups: Vec<Group>,
    arrays: Vec<CArray>,
}

/// The header's file name for a model: `<model>_ss.h`.
pub fn state_space_file_name(model: &str) -> String {
    format!("{}_ss.h", keywords::escape(model))
}

/// The C99 header of a state-space model. Inconsistent sizes become an `#error` line.
pub fn state_space_header(t: &StateSpaceTable) -> String {
    let prefix = keywords::escape(t.model);
    let up = prefix.to_uppercase();
    let nx = 2 * t.r + 1;
    let ny = t.groups.iter().map(|g| g.count).sum::<usize>();
    let covered = t.groups.iter().scan(0, |next, g| {
        let ok = g.first == *next && g.count > 0;
        *next += g.count;
        Some(ok)
    });
    if t.a.len() != nx * nx || t.b.len() != nx * t.nu || t.c.len() != ny * nx || !covered.fold(true, |a, b| a && b) {
        return format!("#error \"wingc: state-space model of {}: inconsistent sizes\"\n", c_safe(t.model));
    }
    let arr = |name, doc: String, v: &[f64]| CArray { name, doc, len: v.len(), lines: lines(v, t.real) };
    let arrays = vec![
        arr("a", format!("A, {nx} x {nx}"), &t.a),
        arr("b", format!("B, {nx} x {}", t.nu), &t.b),
        arr("c", format!("C, {ny} x {nx}"), &t.c),
    ];
    let groups = t
        .groups
        .iter()
        .map(|g| Group {
            name: keywords::escape(&g.name).to_uppercase(),
            first: g.first,
            end: g.first + g.count - 1,
            count: g.count,
            doc: c_safe(&g.doc),
        })
        .collect();
    let header = SsHeader {
        model: c_safe(t.model),
        version: c_safe(t.wingc_version),
        description: c_safe(&t.description),
        guard: format!("WINGC_{up}_SS_H"),
        p: prefix,
        up,
        real: t.real.c_type(),
        format_version: FORMAT_VERSION,
        hash: hash::hex(t.model_hash),
        r: t.r,
        nu: t.nu,
        nx,
        ny,
        dt: element(t.dt, t.real),
        v0: element(t.v0, t.real),
        groups,
        arrays,
    };
    match header.render() {
        Ok(text) => text + "\n",
        Err(e) => format!("#error \"wingc: template error: {}\"\n", c_safe(&e.to_string())),
    }
}
