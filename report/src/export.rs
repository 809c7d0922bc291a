//! `wingc export`'s interchange format (docs/export.md): `model.json` and the dense NPY
//! matrices, computed before anything is written. The Python package reads the same
//! tables (docs/python.md).

use crate::error::ReportError;
use crate::load::Loaded;
use crate::output::npy_f64_bytes;
use serde::Serialize;
use wing_runtime::geometry::JointKind;
use wing_runtime::BilinearModel;

/// One mass of `model.json`.
#[derive(Clone, Debug, Serialize)]
pub struct MassRecord {
    /// The `index` field (docs/export.md).
    pub index: usize,
    /// The `wing` field (docs/export.md).
    pub wing: String,
    /// The `row` field (docs/export.md).
    pub row: usize,
    /// The `span_index` field (docs/export.md).
    pub span_index: usize,
    /// The `position` field (docs/export.md).
    pub position: [f64; 3],
    /// The `mass` field (docs/export.md).
    pub mass: f64,
}

/// One joint of `model.json`.
#[derive(Clone, Debug, Serialize)]
pub struct JointRecord {
    /// The `index` field (docs/export.md).
    pub index: usize,
    /// The `kind` field (docs/export.md).
    pub kind: &'static str,
    /// The `wing` field (docs/export.md).
    pub wing: String,
    /// The `masses` field (docs/export.md).
    pub masses: Vec<usize>,
    /// The `coefficients` field (docs/export.md).
    pub coefficients: Vec<f64>,
    /// The `stiffness` field (docs/export.md).
    pub stiffness: f64,
    /// The `actuated` field (docs/export.md).
    pub actuated: bool,
    /// The `input` field (docs/export.md).
    pub input: Option<usize>,
}

/// One declared parameter of `model.json`.
#[derive(Clone, Debug, Serialize)]
pub struct ParamRecord {
    /// The `name` field (docs/export.md).
    pub name: String,
    /// The `value` field (docs/export.md).
    pub value: f64,
    /// The `unit` field (docs/export.md).
    pub unit: String,
    /// The `tunable` field (docs/export.md).
    pub tunable: bool,
}

/// `model.json` (docs/export.md).
#[derive(Clone, Debug, Serialize)]
pub struct ExportJson {
    /// The `format` field (docs/export.md).
    pub format: &'static str,
    /// The `model` field (docs/export.md).
    pub model: String,
    /// The `n_masses` field (docs/export.md).
    pub n_masses: usize,
    /// The `n_theta` field (docs/export.md).
    pub n_theta: usize,
    /// The `n_inputs` field (docs/export.md).
    pub n_inputs: usize,
    /// The `theta_order` field (docs/export.md).
    pub theta_order: Vec<String>,
    /// The `free_axes` field (docs/export.md).
    pub free_axes: Vec<&'static str>,
    /// The `rotation_free` field (docs/export.md).
    pub rotation_free: bool,
    /// The `a_y` field (docs/export.md).
    pub a_y: f64,
    /// The `m_t` field (docs/export.md).
    pub m_t: f64,
    /// The `v_y` field (docs/export.md).
    pub v_y: f64,
    /// The `l0_ey` field (docs/export.md).
    pub l0_ey: Vec<f64>,
    /// The `g` field (docs/export.md).
    pub g: Vec<f64>,
    /// The `masses` field (docs/export.md).
    pub masses: Vec<MassRecord>,
    /// The `joints` field (docs/export.md).
    pub joints: Vec<JointRecord>,
    /// The `params` field (docs/export.md).
    pub params: Vec<ParamRecord>,
    /// The `arrays` field (docs/export.md).
    pub arrays: Vec<&'static str>,
}

/// The names of the exported matrices, in `model.json`'s `arrays` order.
pub const ARRAYS: [&str; 6] = ["J0", "K", "D", "Lambda", "Q_y", "B"];

/// `model.json` of `bil`, compiled from `loaded` (its declared parameters).
pub fn export_json(loaded: &Loaded, bil: &BilinearModel) -> ExportJson {
    let n = bil.n_theta();
    let geo = &bil.parts.geometry;
    let mut input_of = vec![None; geo.joints.len()];
    for (k, j) in geo.actuated_joints().into_iter().enumerate() {
        input_of[j] = Some(k);
    }
    let mut theta_order: Vec<String> =
        geo.masses.iter().map(|m| format!("z[{}:{}:{}]", geo.wings[m.wing].name, m.row, m.span_index)).collect();
    if geo.rotation_free {
        theta_order.extend(["yaw", "roll", "pitch"].map(String::from));
    }
    ExportJson {
        format: "wingc-export-1",
        model: bil.parts.name.clone(),
        n_masses: geo.n_masses(),
        n_theta: n,
        n_inputs: bil.n_inputs(),
        theta_order,
        free_axes: geo.free_axis_list().iter().map(|&a| ["x", "y", "z"][a]).collect(),
        rotation_free: geo.rotation_free,
        a_y: bil.a_y,
        m_t: bil.parts.m_t,
        v_y: bil.parts.v_y,
        l0_ey: bil.l0_ey.clone(),
        g: bil.g.clone(),
        masses: geo
            .masses
            .iter()
            .enumerate()
            .map(|(i, m)| MassRecord {
                index: i,
                wing: geo.wings[m.wing].name.clone(),
                row: m.row,
                span_index: m.span_index,
                position: m.position,
                mass: m.mass,
            })
            .collect(),
        joints: geo
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| JointRecord {
                index: i,
                kind: match j.kind {
                    JointKind::Root => "root",
                    JointKind::Span => "span",
                    JointKind::Chord => "chord",
                },
                wing: geo.wings[j.wing].name.clone(),
                masses: j.stencil.iter().map(|s| s.0).collect(),
                coefficients: j.stencil.iter().map(|s| s.1).collect(),
                stiffness: j.stiffness,
                actuated: j.actuated,
                input: input_of[i],
            })
            .collect(),
        params: loaded
            .model
            .params
            .iter()
            .map(|p| ParamRecord { name: p.name.clone(), value: p.value, unit: p.unit.clone(), tunable: p.tunable })
            .collect(),
        arrays: ARRAYS.to_vec(),
    }
}

/// The NPY files `J0.npy` .. `B.npy`: dense float64, row-major. Refused, before anything
/// is allocated, for models of more than
/// [`MAX_DENSE_THETA`](wing_runtime::gait::system::MAX_DENSE_THETA) coordinates: each
/// array but `B` holds `n_theta^2` numbers (5 GB at 25,600 masses), and all six are made
/// at once.
pub fn export_arrays(bil: &BilinearModel) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
    let n = bil.n_theta();
    let limit = wing_runtime::gait::system::MAX_DENSE_THETA;
    if n > limit {
        let gigabytes = (n * n * 8) as f64 / 1e9;
        return Err(ReportError::Failed(format!(
            "the export writes the model matrices as dense arrays, which is done for models of at \
             most {limit} coordinates; this model has {n} ({gigabytes:.1} GB an array); use a \
             coarser lattice spacing"
        )));
    }
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    for (name, m) in
        [("J0", &bil.parts.j0), ("K", &bil.parts.k), ("D", &bil.parts.d), ("Lambda", &bil.lambda), ("Q_y", &bil.q_y)]
    {
        files.push((format!("{name}.npy"), npy_f64_bytes(&[n, n], &bil.dense(m))?));
    }
    files.push(("B.npy".into(), npy_f64_bytes(&[n, bil.n_inputs()], &bil.parts.b.to_dense())?));
    Ok(files)
}
