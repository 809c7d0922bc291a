//! Lays out the C header: prepares every line, the template arranges them.

use super::keywords;
use crate::emit::data_layout::{array_sections, constant_numbers, table_sections};
use crate::emit::{
    array_body, arrays, axis_names, hash, header_lines, lower, wrap_list, ArrayKind, Dialect, NamedArray, Options,
    Real, ScatterText, FORMAT_VERSION,
};
use crate::ir::SymbolicBilinear;
use crate::symbolic::Func;
use askama::Template;
use wing_model::data::DataBuilder;
use wing_model::geometry::JointKind;

struct CDialect {
    fields: Vec<String>,
    prefix: String,
    real: Real,
}

impl Dialect for CDialect {
    fn param(&self, k: usize) -> String {
        format!("p->{}", self.fields[k])
    }
    fn num(&self, x: f64) -> String {
        self.real.literal(x)
    }
    fn powi(&self, x: &str, n: i32) -> String {
        format!("{}_powi({x}, {n})", self.prefix)
    }
    fn func(&self, f: Func, x: &str) -> String {
        format!("{}({x})", self.real.math(f.c_name()))
    }
    fn powf(&self, a: &str, b: &str) -> String {
        format!("{}({a}, {b})", self.real.math("pow"))
    }
    fn invalid(&self, k: u32) -> String {
        format!("wingc_internal_error_symbol_{k}_is_not_a_tunable")
    }
}

struct CArray {
    name: String,
    upper: String,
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
    /// Where its constant parts start in the data file, in words (data-file layout only).
    sections: Option<CArraySections>,
}

/// First words of one array's constant parts in the data file.
struct CArraySections {
    col_ptr: usize,
    row_idx: usize,
    base: usize,
    scatter_entry: usize,
    scatter_slot: usize,
}

/// The data file's identity and the first words of the geometry tables (data-file layout).
struct CDataText {
    file: String,
    len: usize,
    hash: String,
    mass_ints: usize,
    mass_links: usize,
    mass_reals: usize,
    joint_ints: usize,
    stencil_mass: usize,
    stencil_coeff: usize,
    actuators: usize,
}

struct CField {
    name: String,
    quoted: String,
    default: String,
    doc: String,
}

#[derive(Template)]
#[template(path = "c_header.h.txt", escape = "none")]
struct CHeader {
    header: Vec<String>,
    name: String,
    p: String,
    up: String,
    guard: String,
    real: &'static str,
    one: String,
    /// The model hash literal, the input count and the layout version, which a plant or
    /// state-space header included first must share.
    hash: String,
    n_inputs: usize,
    format_version: u32,
    defines: Vec<(String, String, String)>,
    fields: Vec<CField>,
    masses: Vec<String>,
    stencil_mass: Vec<String>,
    stencil_coeff: Vec<String>,
    joints: Vec<String>,
    actuators: Vec<String>,
    n_act: usize,
    planform: Vec<String>,
    wings: Vec<String>,
    body_size: String,
    arrays: Vec<CArray>,
    /// The data file, when the constant arrays live in one.
    data: Option<CDataText>,
}

/// The header's text and, in the data-file layout, the data file's bytes.
pub(super) struct Written {
    pub(super) code: String,
    pub(super) data: Option<Vec<u8>>,
}

fn idx(x: Option<usize>) -> String {
    x.map_or_else(|| "-1".to_string(), |i| i.to_string())
}

fn vec3(r: Real, v: [f64; 3]) -> String {
    format!("{{{}, {}, {}}}", r.literal(v[0]), r.literal(v[1]), r.literal(v[2]))
}

/// A C string literal (names are identifiers, but escape anyway).
fn c_string(s: &str) -> String {
    let mut out = String::from("\"");
    for ch in s.chars() {
        match ch {
            '"' | '\\' => {
                out.push('\\');
                out.push(ch)
            }
            c if c.is_ascii_graphic() || c == ' ' => out.push(c),
            c => out.push_str(&format!("\\x{:02x}", c as u32 & 0xff)),
        }
    }
    out.push('"');
    out
}

/// Items of a C array initializer; C forbids empty arrays, so an empty one holds a single 0.
fn nonempty(items: Vec<String>) -> Vec<String> {
    if items.is_empty() {
        vec!["0".into()]
    } else {
        items
    }
}

/// The header for `s`; `data_file` is the name its data file gets (named in the header's
/// comments, read by the program) if the layout calls for one.
pub(super) fn write(s: &SymbolicBilinear, options: &Options, data_file: &str) -> Written {
    let p = keywords::escape(&s.model.name);
    let up = p.to_uppercase();
    let fields: Vec<String> = s.tunables.iter().map(|t| keywords::escape(&t.name)).collect();
    let real = options.real;
    let dialect = CDialect { fields: fields.clone(), prefix: p.clone(), real };
    let header = header_lines(&s.model.name, options, "");
    let all = arrays(s);
    let mut builder = options.data.uses_file(constant_numbers(s, &all)).then(DataBuilder::new);
    // the same order as the Rust writer's: the tables, then the arrays
    let table_sections = builder.as_mut().map(|b| table_sections(s, b));
    let mut defines = defines(s, all.len());
    defines.splice(
        0..0,
        [
            ("FORMAT_VERSION".into(), FORMAT_VERSION.to_string(), "version of the layout of this header".into()),
            (
                "MODEL_HASH".into(),
                format!("{}ULL", hash::hex(s.model_hash())),
                "FNV-1a 64 hash of the canonical model and its parameter defaults (the same in Rust)".into(),
            ),
            (
                "REAL_IS_FLOAT".into(),
                u8::from(real == Real::Float).to_string(),
                format!("1 when {p}_real is float, 0 when double"),
            ),
        ],
    );
    let mut t = tables(s, &up, real);
    if table_sections.is_some() {
        // the per-point tables are in the data file; the wings and planforms stay code
        t.masses.clear();
        t.stencil_mass.clear();
        t.stencil_coeff.clear();
        t.joints.clear();
        t.act.clear();
    }
    let (out_arrays, max_len) = header_arrays(s, all, &dialect, &up, builder.as_mut());
    let data = builder.map(|b| {
        let hash = crate::emit::hash::hex(b.hash());
        (b.finish(), hash)
    });
    let data_text = match (table_sections, &data) {
        (Some(ts), Some((bytes, hash))) => Some(CDataText {
            file: data_file.to_string(),
            len: bytes.len(),
            hash: hash.clone(),
            mass_ints: ts.mass_ints.start,
            mass_links: ts.mass_links.start,
            mass_reals: ts.mass_reals.start,
            joint_ints: ts.joint_ints.start,
            stencil_mass: ts.stencil_mass.start,
            stencil_coeff: ts.stencil_coeff.start,
            actuators: ts.actuators.start,
        }),
        _ => None,
    };
    defines.push((
        "MAX_ARRAY_LEN".into(),
        max_len.to_string(),
        "length of the longest array (a buffer for any of them)".into(),
    ));
    let guard = format!("WINGC_{up}_H");
    let doc = CHeader {
        header,
        name: s.model.name.clone(),
        p,
        up: up.clone(),
        guard,
        real: real.c_type(),
        one: real.literal(1.0),
        hash: format!("{}ULL", hash::hex(s.model_hash())),
        n_inputs: s.b.ncols,
        format_version: FORMAT_VERSION,
        defines: defines.into_iter().map(|(a, b, c)| (format!("{up}_{a}"), b, c)).collect(),
        fields: c_fields(s, &fields, real),
        masses: nonempty(t.masses),
        stencil_mass: wrap_list(&nonempty(t.stencil_mass), INDENT, WIDTH),
        stencil_coeff: wrap_list(&nonempty(t.stencil_coeff), INDENT, WIDTH),
        joints: nonempty(t.joints),
        n_act: t.act.len().max(1),
        actuators: wrap_list(&nonempty(t.act), INDENT, WIDTH),
        planform: wrap_list(&nonempty(t.planform), INDENT, WIDTH),
        wings: t.wings,
        body_size: vec3(real, s.model.body.size),
        arrays: out_arrays,
        data: data_text,
    };
    let code = match doc.render() {
        Ok(text) => text,
        Err(e) => format!("#error \"wingc: template error: {e}\"\n"),
    };
    Written { code, data: data.map(|(bytes, _)| bytes) }
}

/// Indent and width of wrapped number lists.
const INDENT: usize = 4;
/// See [`INDENT`].
const WIDTH: usize = 116;

/// The size macros `(name without prefix, value, comment)`, except `MAX_ARRAY_LEN`.
fn defines(s: &SymbolicBilinear, n_arrays: usize) -> Vec<(String, String, String)> {
    let n_r = axis_names(s).len();
    let mut defines: Vec<(String, String, String)> = vec![
        ("N_MASSES", s.n_masses().to_string(), "number of point masses n"),
        ("N_THETA", s.n_theta().to_string(), "number of shape/orientation coordinates theta"),
        ("N_INPUTS", s.b.ncols.to_string(), "number of actuators l (inputs u)"),
        ("N_JOINTS", s.lattice.joints.len().to_string(), "number of joints (rows of T_tau)"),
        ("N_WINGS", s.model.wings.len().to_string(), "number of wings"),
        ("N_FREE_AXES", n_r.to_string(), "number of free translation axes n_r"),
        ("N_TUNABLES", s.tunables.len().to_string(), "number of tunable parameters"),
        (
            "ROTATION_FREE",
            u8::from(s.model.body.rotation_free).to_string(),
            "1 when (yaw, roll, pitch) are coordinates",
        ),
        ("FREE_X", u8::from(s.model.body.free_axes[0]).to_string(), "1 when translation x is free"),
        ("FREE_Y", u8::from(s.model.body.free_axes[1]).to_string(), "1 when translation y is free"),
        ("FREE_Z", u8::from(s.model.body.free_axes[2]).to_string(), "1 when translation z is free"),
        ("N_ARRAYS", n_arrays.to_string(), "number of entries of the array table"),
    ]
    .into_iter()
    .map(|(a, b, c)| (a.to_string(), b, c.to_string()))
    .collect();
    let stencil_len: usize = s.lattice.joints.iter().map(|j| j.stencil.len()).sum();
    defines.push(("N_STENCIL".into(), stencil_len.to_string(), "length of the joint stencil arrays".into()));
    let planform_len: usize = s.model.wings.iter().map(|w| w.planform.len()).sum();
    defines.push(("N_PLANFORM".into(), planform_len.to_string(), "number of planform vertices, all wings".into()));
    defines
}

/// The fields of the parameter struct (escaped names in `fields`).
fn c_fields(s: &SymbolicBilinear, fields: &[String], real: Real) -> Vec<CField> {
    s.tunables
        .iter()
        .zip(fields)
        .map(|(t, f)| CField {
            name: f.clone(),
            quoted: c_string(&t.name),
            default: real.literal(t.default),
            doc: if t.unit.is_empty() { t.name.clone() } else { format!("{} [{}]", t.name, t.unit) },
        })
        .collect()
}

/// The geometry tables, one entry per item (wrapped by the caller).
struct Tables {
    masses: Vec<String>,
    stencil_mass: Vec<String>,
    stencil_coeff: Vec<String>,
    joints: Vec<String>,
    act: Vec<String>,
    planform: Vec<String>,
    wings: Vec<String>,
}

fn tables(s: &SymbolicBilinear, up: &str, real: Real) -> Tables {
    let masses = s
        .lattice
        .masses
        .iter()
        .enumerate()
        .map(|(i, m)| {
            format!(
                "{{{}, {}, {}, {}, {}, {}, {}, {}, {}}}, /* {i} */",
                m.wing,
                m.row,
                m.span_index,
                vec3(real, m.position),
                vec3(real, m.root_point),
                idx(m.span_in),
                idx(m.span_out),
                idx(m.chord_prev),
                idx(m.chord_next)
            )
        })
        .collect();
    let mut stencil_mass = Vec::new();
    let mut stencil_coeff = Vec::new();
    let mut joints = Vec::new();
    for (i, j) in s.lattice.joints.iter().enumerate() {
        let kind = match j.kind {
            JointKind::Root => "ROOT",
            JointKind::Span => "SPAN",
            JointKind::Chord => "CHORD",
        };
        joints.push(format!(
            "{{{up}_JOINT_{kind}, {}, {}, {}, {}, {}}}, /* {i} */",
            j.wing,
            j.mass,
            stencil_mass.len(),
            j.stencil.len(),
            u8::from(j.actuated)
        ));
        for (m, c) in &j.stencil {
            stencil_mass.push(m.to_string());
            stencil_coeff.push(real.literal(*c));
        }
    }
    let act: Vec<String> =
        s.lattice.joints.iter().enumerate().filter(|(_, j)| j.actuated).map(|(i, _)| i.to_string()).collect();
    let mut planform = Vec::new();
    let mut wings = Vec::new();
    for (w, wing) in s.model.wings.iter().enumerate() {
        wings.push(format!(
            "{{{}, {}, {}, {}, {}, {}, {}, {}}},",
            c_string(&wing.name),
            real.literal(wing.side.sign()),
            real.literal(wing.spacing),
            s.lattice.wing_ranges[w].0,
            s.lattice.wing_ranges[w].1,
            planform.len(),
            wing.planform.len(),
            wing.mirror_of.as_ref().map_or_else(|| "NULL".to_string(), |m| c_string(m))
        ));
        planform.extend(wing.planform.iter().map(|v| format!("{{{}, {}}}", real.literal(v[0]), real.literal(v[1]))));
    }
    Tables { masses, stencil_mass, stencil_coeff, joints, act, planform, wings }
}

/// Every array of the bilinear model, and the length of the longest.
/// With a data `file`, their constant parts go into it instead of the header.
fn header_arrays(
    s: &SymbolicBilinear,
    all: Vec<NamedArray>,
    dialect: &CDialect,
    up: &str,
    mut file: Option<&mut DataBuilder>,
) -> (Vec<CArray>, usize) {
    let mut out_arrays = Vec::new();
    let mut max_len = 1;
    for a in all {
        let block = lower(&s.arena, &a.values, s.tunables.len());
        let temp_decl = format!("const {}_real", dialect.prefix);
        let (body, table) = array_body(dialect, &block, &temp_decl, "out");
        let sections = file.as_deref_mut().map(|b| {
            let sec = array_sections(&a, &block, b);
            CArraySections {
                col_ptr: sec.col_ptr.start,
                row_idx: sec.row_idx.start,
                base: sec.base.start,
                scatter_entry: sec.scatter_entry.start,
                scatter_slot: sec.scatter_slot.start,
            }
        });
        let in_code = sections.is_none();
        let base: Vec<String> =
            if in_code { block.base.iter().map(|x| dialect.real.literal(*x)).collect() } else { vec![] };
        let (csc, col_ptr, row_idx) = match &a.kind {
            ArrayKind::Csc { nrows, ncols, .. } if !in_code => (Some((*nrows, *ncols)), vec![], vec![]),
            ArrayKind::Csc { nrows, ncols, col_ptr, row_idx } => (
                Some((*nrows, *ncols)),
                wrap_list(&nonempty(col_ptr.iter().map(usize::to_string).collect()), INDENT, WIDTH),
                wrap_list(&nonempty(row_idx.iter().map(usize::to_string).collect()), INDENT, WIDTH),
            ),
            ArrayKind::Dense => (None, vec![], vec![]),
        };
        max_len = max_len.max(a.values.len());
        out_arrays.push(CArray {
            upper: format!("{up}_{}", a.name.to_uppercase()),
            name: a.name.clone(),
            doc: a.doc.clone(),
            csc,
            len: a.values.len(),
            col_ptr,
            row_idx,
            base: wrap_list(&nonempty(base), INDENT, WIDTH),
            uses_params: block.uses_params(),
            body,
            scatter: table,
            sections,
        });
    }
    (out_arrays, max_len)
}
