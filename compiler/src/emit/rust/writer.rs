//! Lays out the Rust module: prepares every line, the template arranges them.

use super::keywords;
use crate::emit::data_layout::{array_sections, constant_numbers, table_sections};
use crate::emit::{
    array_body, arrays, axis_names, float_literal, header_lines, lower, wrap_list, ArrayKind, Dialect, Options,
    ScatterText,
};
use crate::ir::SymbolicBilinear;
use crate::symbolic::Func;
use askama::Template;
use wing_model::data::{DataBuilder, Section};
use wing_model::geometry::JointKind;

struct RustDialect {
    fields: Vec<String>,
}

impl Dialect for RustDialect {
    fn param(&self, k: usize) -> String {
        format!("p.{}", self.fields[k])
    }
    fn num(&self, x: f64) -> String {
        match float_literal(x).as_str() {
            "NAN" => "f64::NAN".into(),
            "INFINITY" => "f64::INFINITY".into(),
            "-INFINITY" => "f64::NEG_INFINITY".into(),
            s => s.to_string(),
        }
    }
    fn powi(&self, x: &str, n: i32) -> String {
        format!("{x}.powi({n})")
    }
    fn func(&self, f: Func, x: &str) -> String {
        format!("{x}.{}()", f.rust_method())
    }
    fn powf(&self, a: &str, b: &str) -> String {
        format!("{a}.powf({b})")
    }
    fn invalid(&self, k: u32) -> String {
        format!("compile_error!(\"wingc internal error: symbol {k} is not a tunable\")")
    }
}

/// One emitted array.
struct RArray {
    upper: String,
    lower: String,
    doc: String,
    csc: Option<(usize, usize)>,
    len: usize,
    col_ptr: Vec<String>,
    row_idx: Vec<String>,
    base: Vec<String>,
    uses_params: bool,
    body: Vec<String>,
    /// `(operands, entry lines, slot lines, count)` of a scatter table.
    scatter: Option<ScatterText>,
    /// Where its constant arrays sit in the data file (data-file layout only).
    sections: Option<ArraySections>,
}

/// The data-file sections of one array, as `Section { .. }` expressions.
struct ArraySections {
    col_ptr: String,
    row_idx: String,
    base: String,
    scatter_entry: String,
    scatter_slot: String,
}

/// The data file's identity and the geometry tables' sections (data-file layout only).
struct DataFileText {
    file: String,
    len: usize,
    hash: String,
    mass_ints: String,
    mass_links: String,
    mass_reals: String,
    joint_ints: String,
    stencil_mass: String,
    stencil_coeff: String,
    actuators: String,
}

struct Field {
    name: String,
    quoted: String,
    default: String,
    doc: String,
}

#[derive(Template)]
#[template(path = "rust_module.rs.txt", escape = "none")]
struct RustModule {
    header: Vec<String>,
    name: String,
    consts: Vec<(String, String, String, String)>,
    fields: Vec<Field>,
    masses: Vec<String>,
    joints: Vec<String>,
    wings: Vec<String>,
    actuators: Vec<String>,
    body_size: String,
    arrays: Vec<RArray>,
    l1: Vec<String>,
    r_grad: Vec<String>,
    r_hess: Vec<String>,
    /// True when the coefficients are per mass and per joint (a wing's properties vary).
    per_point: bool,
    /// The data file, when the constant arrays live in one.
    data: Option<DataFileText>,
    /// Whether the model sets actuator torque limits (then `bilinear_model` carries them).
    limits: bool,
}

/// The module's text and, in the data-file layout, the data file's bytes.
pub(super) struct Written {
    pub(super) code: String,
    pub(super) data: Option<Vec<u8>>,
}

fn opt(x: Option<usize>) -> String {
    x.map_or_else(|| "None".to_string(), |i| format!("Some({i})"))
}

fn vec3(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", float_literal(v[0]), float_literal(v[1]), float_literal(v[2]))
}

fn rust_string(s: &str) -> String {
    format!("{s:?}")
}

/// Indent and width of wrapped number lists.
const INDENT: usize = 4;
/// See [`INDENT`].
const WIDTH: usize = 116;

/// The module for `s`; `data_file` is the name the data file gets beside the module (read
/// by `include_bytes!` relative to the module's own file) if the layout calls for one.
pub(super) fn write(s: &SymbolicBilinear, options: &Options, data_file: &str) -> Written {
    let fields: Vec<String> = s.tunables.iter().map(|t| keywords::escape(&t.name)).collect();
    let dialect = RustDialect { fields: fields.clone() };
    let header = header_lines(&s.model.name, options, "@");
    let all = arrays(s);
    let mut builder = options.data.uses_file(constant_numbers(s, &all)).then(DataBuilder::new);
    let (t, table_sections) = match builder.as_mut() {
        Some(b) => (
            Tables { masses: vec![], joints: vec![], wings: wing_lines(s), actuators: vec![] },
            Some(table_sections(s, b)),
        ),
        None => (tables(s), None),
    };
    let a = module_arrays(s, &dialect, all, builder.as_mut());
    let data = builder.map(|b| {
        let hash = crate::emit::hash::hex(b.hash());
        (b.finish(), hash)
    });
    let data_text = match (table_sections, &data) {
        (Some(ts), Some((bytes, hash))) => Some(DataFileText {
            file: data_file.to_string(),
            len: bytes.len(),
            hash: hash.clone(),
            mass_ints: section(ts.mass_ints),
            mass_links: section(ts.mass_links),
            mass_reals: section(ts.mass_reals),
            joint_ints: section(ts.joint_ints),
            stencil_mass: section(ts.stencil_mass),
            stencil_coeff: section(ts.stencil_coeff),
            actuators: section(ts.actuators),
        }),
        _ => None,
    };
    let module = RustModule {
        header,
        name: s.model.name.clone(),
        consts: consts(s),
        fields: params(s, &fields),
        masses: t.masses,
        joints: t.joints,
        wings: t.wings,
        actuators: t.actuators,
        body_size: vec3(s.model.body.size),
        arrays: a.arrays,
        l1: a.l1,
        r_grad: a.r_grad,
        r_hess: a.r_hess,
        per_point: s.points.is_some(),
        data: data_text,
        limits: s.torque_limits.is_some(),
    };
    let code = match module.render() {
        Ok(text) => text,
        // rendering into a String cannot fail; keep the failure visible in the output anyway
        Err(e) => format!("compile_error!(\"wingc: template error: {e}\");\n"),
    };
    Written { code, data: data.map(|(bytes, _)| bytes) }
}

fn section(s: Section) -> String {
    format!("Section {{ start: {}, len: {} }}", s.start, s.len)
}

/// The constants: name, sizes, which coordinates are free.
fn consts(s: &SymbolicBilinear) -> Vec<(String, String, String, String)> {
    let n_r = axis_names(s).len();
    vec![
        ("NAME", "&str", rust_string(&s.model.name), "The model's name."),
        (
            "FORMAT_VERSION",
            "u32",
            crate::emit::FORMAT_VERSION.to_string(),
            "Version of the layout of the generated code (changes when items change meaning).",
        ),
        (
            "MODEL_HASH",
            "u64",
            crate::emit::hash::hex(s.model_hash()),
            "FNV-1a 64 hash of the canonical model and its parameter defaults (the same in C).",
        ),
        ("N_MASSES", "usize", s.n_masses().to_string(), "Number of point masses `n`."),
        ("N_THETA", "usize", s.n_theta().to_string(), "Number of shape/orientation coordinates theta."),
        ("N_INPUTS", "usize", s.b.ncols.to_string(), "Number of actuators `l` (inputs u)."),
        ("N_JOINTS", "usize", s.lattice.joints.len().to_string(), "Number of joints (rows of `T_tau`)."),
        ("N_WINGS", "usize", s.model.wings.len().to_string(), "Number of wings."),
        ("N_FREE_AXES", "usize", n_r.to_string(), "Number of free translation axes `n_r`."),
        ("N_TUNABLES", "usize", s.tunables.len().to_string(), "Number of tunable parameters."),
        (
            "ROTATION_FREE",
            "bool",
            s.model.body.rotation_free.to_string(),
            "Whether (yaw, roll, pitch) are coordinates.",
        ),
        (
            "FREE_AXES",
            "[bool; 3]",
            format!("{:?}", s.model.body.free_axes),
            "Which translation axes (x, y, z) are free.",
        ),
    ]
    .into_iter()
    .map(|(a, b, c, d)| (a.to_string(), b.to_string(), c, d.to_string()))
    .collect()
}

/// The `Params` fields, one per tunable (escaped names in `fields`).
fn params(s: &SymbolicBilinear, fields: &[String]) -> Vec<Field> {
    s.tunables
        .iter()
        .zip(fields)
        .map(|(t, f)| Field {
            name: f.clone(),
            quoted: rust_string(&t.name),
            default: float_literal(t.default),
            doc: if t.unit.is_empty() {
                format!("Tunable `{}` (dimensionless).", t.name)
            } else {
                format!("Tunable `{}` [{}].", t.name, t.unit)
            },
        })
        .collect()
}

/// The geometry tables, one line per entry.
struct Tables {
    masses: Vec<String>,
    joints: Vec<String>,
    wings: Vec<String>,
    actuators: Vec<String>,
}

fn tables(s: &SymbolicBilinear) -> Tables {
    let masses = s
        .lattice
        .masses
        .iter()
        .map(|m| {
            format!(
                "Mass {{ wing: {}, row: {}, span_index: {}, position: {}, root_point: {}, span_in: {}, span_out: {}, chord_prev: {}, chord_next: {} }},",
                m.wing,
                m.row,
                m.span_index,
                vec3(m.position),
                vec3(m.root_point),
                opt(m.span_in),
                opt(m.span_out),
                opt(m.chord_prev),
                opt(m.chord_next)
            )
        })
        .collect();
    let joints = s
        .lattice
        .joints
        .iter()
        .map(|j| {
            let kind = match j.kind {
                JointKind::Root => "Root",
                JointKind::Span => "Span",
                JointKind::Chord => "Chord",
            };
            let st: Vec<String> = j.stencil.iter().map(|(m, c)| format!("({m}, {})", float_literal(*c))).collect();
            format!(
                "Joint {{ kind: JointKind::{kind}, wing: {}, mass: {}, stencil: &[{}], actuated: {} }},",
                j.wing,
                j.mass,
                st.join(", "),
                j.actuated
            )
        })
        .collect();
    let wings = wing_lines(s);
    let act: Vec<String> =
        s.lattice.joints.iter().enumerate().filter(|(_, j)| j.actuated).map(|(i, _)| i.to_string()).collect();
    let actuators = wrap_list(&act, INDENT, WIDTH);
    Tables { masses, joints, wings, actuators }
}

/// One `Wing { .. }` line per wing (small, so always in the code).
fn wing_lines(s: &SymbolicBilinear) -> Vec<String> {
    s.model
        .wings
        .iter()
        .enumerate()
        .map(|(w, wing)| {
            let pl: Vec<String> =
                wing.planform.iter().map(|p| format!("[{}, {}]", float_literal(p[0]), float_literal(p[1]))).collect();
            format!(
                "Wing {{ name: {}, side: {}, spacing: {}, first_mass: {}, n_masses: {}, planform: &[{}], mirror_of: {} }},",
                rust_string(&wing.name),
                float_literal(wing.side.sign()),
                float_literal(wing.spacing),
                s.lattice.wing_ranges[w].0,
                s.lattice.wing_ranges[w].1,
                pl.join(", "),
                wing.mirror_of.as_ref().map_or_else(|| "None".to_string(), |m| format!("Some({})", rust_string(m)))
            )
        })
        .collect()
}

/// Every array of the bilinear model, and the names of the per-axis families.
struct ModuleArrays {
    arrays: Vec<RArray>,
    l1: Vec<String>,
    r_grad: Vec<String>,
    r_hess: Vec<String>,
}

/// The arrays as code; with a data `file`, their constant parts go into it instead.
fn module_arrays(
    s: &SymbolicBilinear,
    dialect: &RustDialect,
    all: Vec<crate::emit::NamedArray>,
    mut file: Option<&mut DataBuilder>,
) -> ModuleArrays {
    let mut out_arrays = Vec::new();
    let (mut l1, mut r_grad, mut r_hess) = (Vec::new(), Vec::new(), Vec::new());
    for a in all {
        let block = lower(&s.arena, &a.values, s.tunables.len());
        let (body, table) = array_body(dialect, &block, "let", "v");
        let csc = match &a.kind {
            ArrayKind::Csc { nrows, ncols, .. } => Some((*nrows, *ncols)),
            ArrayKind::Dense => None,
        };
        let (col_ptr, row_idx, base, sections) = match file.as_deref_mut() {
            Some(b) => {
                let sec = array_sections(&a, &block, b);
                let sections = ArraySections {
                    col_ptr: section(sec.col_ptr),
                    row_idx: section(sec.row_idx),
                    base: section(sec.base),
                    scatter_entry: section(sec.scatter_entry),
                    scatter_slot: section(sec.scatter_slot),
                };
                (vec![], vec![], vec![], Some(sections))
            }
            None => {
                let (col_ptr, row_idx) = match &a.kind {
                    ArrayKind::Csc { col_ptr, row_idx, .. } => (
                        wrap_list(&col_ptr.iter().map(usize::to_string).collect::<Vec<_>>(), INDENT, WIDTH),
                        wrap_list(&row_idx.iter().map(usize::to_string).collect::<Vec<_>>(), INDENT, WIDTH),
                    ),
                    ArrayKind::Dense => (vec![], vec![]),
                };
                let base: Vec<String> = block.base.iter().map(|x| dialect.num(*x)).collect();
                (col_ptr, row_idx, wrap_list(&base, INDENT, WIDTH), None)
            }
        };
        if a.name.starts_with("l1_") {
            l1.push(a.name.clone());
        } else if a.name.starts_with("r_grad_") {
            r_grad.push(a.name.clone());
        } else if a.name.starts_with("r_hess_") {
            r_hess.push(a.name.clone());
        }
        out_arrays.push(RArray {
            upper: a.name.to_uppercase(),
            lower: a.name.clone(),
            doc: a.doc.clone(),
            csc,
            len: a.values.len(),
            col_ptr,
            row_idx,
            base,
            uses_params: block.uses_params(),
            body,
            scatter: table,
            sections,
        });
    }
    ModuleArrays { arrays: out_arrays, l1, r_grad, r_hess }
}
