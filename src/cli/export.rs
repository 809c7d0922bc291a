//! `wingc export MODEL --out DIR`: the interchange format (docs/export.md).

use super::load::load;
use super::CliError;
use serde::Serialize;
use std::path::Path;
use wing_report::output::{npy_f64_bytes, OutputDir};
use wing_runtime::geometry::JointKind;

#[derive(Serialize)]
struct MassRecord {
    index: usize,
    wing: String,
    row: usize,
    span_index: usize,
    position: [f64; 3],
    mass: f64,
}

#[derive(Serialize)]
struct JointRecord {
    index: usize,
    kind: &'static str,
    wing: String,
    masses: Vec<usize>,
    coefficients: Vec<f64>,
    stiffness: f64,
    actuated: bool,
    input: Option<usize>,
}

#[derive(Serialize)]
struct ParamRecord {
    name: String,
    value: f64,
    unit: String,
    tunable: bool,
}

#[derive(Serialize)]
struct ExportJson {
    format: &'static str,
    model: String,
    n_masses: usize,
    n_theta: usize,
    n_inputs: usize,
    theta_order: Vec<String>,
    free_axes: Vec<&'static str>,
    rotation_free: bool,
    a_y: f64,
    m_t: f64,
    v_y: f64,
    l0_ey: Vec<f64>,
    g: Vec<f64>,
    masses: Vec<MassRecord>,
    joints: Vec<JointRecord>,
    params: Vec<ParamRecord>,
    arrays: Vec<&'static str>,
}

/// Writes DIR/{J0,K,D,Lambda,Q_y,B}.npy and DIR/model.json.
pub fn run(spec: &str, out: &Path, color: bool) -> Result<(), CliError> {
    let loaded = load(spec, color)?;
    let bil = loaded.bilinear()?;
    let n = bil.n_theta();
    // compute everything before touching the disk, so a failure writes nothing
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    for (name, m) in
        [("J0", &bil.parts.j0), ("K", &bil.parts.k), ("D", &bil.parts.d), ("Lambda", &bil.lambda), ("Q_y", &bil.q_y)]
    {
        files.push((format!("{name}.npy"), npy_f64_bytes(&[n, n], &bil.dense(m))?));
    }
    files.push(("B.npy".into(), npy_f64_bytes(&[n, bil.n_inputs()], &bil.parts.b.to_dense())?));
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
    let json = ExportJson {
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
        arrays: vec!["J0", "K", "D", "Lambda", "Q_y", "B"],
    };
    let json_text = wing_report::output::json_string(&json)?;
    let mut dir = OutputDir::create(out)?;
    for (name, bytes) in &files {
        dir.write_bytes(name, bytes)?;
    }
    dir.write_text("model.json", &json_text)?;
    println!("wrote {} files to {}", dir.files().len(), out.display());
    Ok(())
}
