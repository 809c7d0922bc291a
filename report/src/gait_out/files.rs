//! The data files of a gait's result directory (docs/gait-json.md): gait.json, theta.csv/.npy,
//! angles.csv, inputs.csv/.npy and gait_table.h (optimal gaits), curve.csv/.npy (searches),
//! snapshots.npy.

use super::c_table::gait_table_header_in;
use crate::error::ReportError;
use crate::output::{format_f64, OutputDir, Table};
use std::path::PathBuf;
use wing_compiler::emit::Real;
use wing_runtime::gait::result::{InputEntry, MassEntry};
use wing_runtime::gait::{limit_report, Curve, GaitKind, GaitResult, GaitSystem};

/// The table's values row by row, for an NPY array of shape `[rows, columns]`.
fn row_major(table: &Table) -> Vec<f64> {
    let cols = table.columns();
    (0..table.n_rows()).flat_map(|i| cols.iter().map(move |c| c.1[i])).collect()
}

/// Writes a table as `NAME.csv` and `NAME.npy` (one row per entry, the CSV's columns).
fn write_table(out: &mut OutputDir, name: &str, table: &Table) -> Result<(), ReportError> {
    out.write_csv(&format!("{name}.csv"), table)?;
    out.write_npy(&format!("{name}.npy"), &[table.n_rows(), table.columns().len()], &row_major(table))?;
    Ok(())
}

fn theta_table(r: &GaitResult) -> Table {
    let m = &r.theta.masses;
    let col = |f: &dyn Fn(&MassEntry) -> f64| -> Vec<f64> { m.iter().map(f).collect() };
    Table::new()
        .column("index", col(&|m| m.index as f64))
        .column("wing", col(&|m| m.wing as f64))
        .column("row", col(&|m| m.row as f64))
        .column("span_index", col(&|m| m.span_index as f64))
        .column("x", col(&|m| m.position[0]))
        .column("y", col(&|m| m.position[1]))
        .column("z", col(&|m| m.position[2]))
        .column("amplitude", col(&|m| m.value.amplitude))
        .column("phase", col(&|m| m.value.phase))
        .column("re", col(&|m| m.value.re))
        .column("im", col(&|m| m.value.im))
}

fn inputs_table(inputs: &[InputEntry]) -> Table {
    let c = |f: &dyn Fn(&InputEntry) -> f64| -> Vec<f64> { inputs.iter().map(f).collect() };
    Table::new()
        .column("index", c(&|e| e.index as f64))
        .column("joint", c(&|e| e.joint as f64))
        .column("mass", c(&|e| e.mass as f64))
        .column("wing", c(&|e| e.wing as f64))
        .column("amplitude", c(&|e| e.value.amplitude))
        .column("phase", c(&|e| e.value.phase))
        .column("re", c(&|e| e.value.re))
        .column("im", c(&|e| e.value.im))
}

fn angles_csv(r: &GaitResult) -> String {
    let mut s = String::from("name,amplitude,phase,re,im\n");
    for a in &r.theta.angles {
        let v = &a.value;
        let values = [v.amplitude, v.phase, v.re, v.im].map(format_f64);
        s.push_str(&format!("{},{}\n", a.name, values.join(",")));
    }
    s
}

/// The cost curve: `gamma` is the optimum at each frequency over what was computed (the
/// better of the two branches when both were solved), beside each branch's own cost;
/// NaN where infeasible.
pub fn curve_table(curve: &Curve) -> Table {
    let nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let p = &curve.points;
    Table::new()
        .column("omega", p.iter().map(|p| p.omega).collect::<Vec<_>>())
        .column("gamma", p.iter().map(|p| nan(p.best())).collect::<Vec<_>>())
        .column("gamma_sym", p.iter().map(|p| nan(p.gamma_sym)).collect::<Vec<_>>())
        .column("gamma_anti", p.iter().map(|p| nan(p.gamma_anti)).collect::<Vec<_>>())
}

/// Top-level objects gait.json carries beside the result's own fields (`reduction` for a
/// gait solved on a reduced model).
pub type Annotations = serde_json::Map<String, serde_json::Value>;

/// `r` as a JSON object with `extra`'s entries added at the top level.
pub fn annotated_json(r: &GaitResult, extra: &Annotations) -> Result<serde_json::Value, ReportError> {
    let mut v = serde_json::to_value(r).map_err(|e| ReportError::Failed(format!("gait.json: {e}")))?;
    if let Some(obj) = v.as_object_mut() {
        obj.extend(extra.iter().map(|(k, x)| (k.clone(), x.clone())));
    }
    Ok(v)
}

/// `extra` with gait.json's `limits` added (docs/gait-json.md#limits) when the model sets a
/// torque limit and the gait has inputs; `extra` unchanged otherwise.
pub fn with_limits(r: &GaitResult, sys: &GaitSystem, extra: &Annotations) -> Result<Annotations, ReportError> {
    let mut all = extra.clone();
    if let Some(rep) = limit_report(r, sys) {
        let v = serde_json::to_value(rep).map_err(|e| ReportError::Failed(format!("gait.json limits: {e}")))?;
        all.insert("limits".to_string(), v);
    }
    Ok(all)
}

/// Writes the data files of `r` into `out` (see the module docs), gait_table.h in double.
pub fn write_data(
    out: &mut OutputDir,
    r: &GaitResult,
    sys: &GaitSystem,
    params: &[(String, f64)],
) -> Result<(), ReportError> {
    write_data_annotated(out, r, sys, params, Real::Double, &Annotations::new())
}

/// [`write_data`] with gait_table.h in precision `real` and `extra` added to gait.json
/// (see [`annotated_json`]) and the torque limits (see [`with_limits`]). The manifest,
/// gait.json, goes last, and the files an earlier result left that this one does not
/// write are removed (see [`begin`], [`finish`]).
pub fn write_data_annotated(
    out: &mut OutputDir,
    r: &GaitResult,
    sys: &GaitSystem,
    params: &[(String, f64)],
    real: Real,
    extra: &Annotations,
) -> Result<(), ReportError> {
    begin(out)?;
    write_arrays(out, r, sys, params, real)?;
    finish(out, r, sys, extra)
}

/// The manifest of a gait directory.
const MANIFEST: &str = "gait.json";

/// Every other file a gait directory may hold: the data files and the figures (each
/// written as `.svg` and `.png`).
const OWNED_FILES: [&str; 21] = [
    "theta.csv",
    "theta.npy",
    "theta_amplitude.npy",
    "theta_phase.npy",
    "angles.csv",
    "snapshots.npy",
    "inputs.csv",
    "inputs.npy",
    "z_amplitude.npy",
    "z_phase.npy",
    "gait_table.h",
    "curve.csv",
    "curve.npy",
    "contours.svg",
    "contours.png",
    "snapshots.svg",
    "snapshots.png",
    "body_angles.svg",
    "body_angles.png",
    "gamma_curve.svg",
    "gamma_curve.png",
];

/// Starts a gait directory: removes an earlier gait.json first, then every other file an
/// earlier result left, so that a run that fails half-way (a full disk) leaves neither a
/// manifest describing files of two different results nor a mix of the two (a C build
/// reads gait_table.h without gait.json).
pub fn begin(out: &OutputDir) -> Result<(), ReportError> {
    out.remove_earlier(MANIFEST)?;
    for name in OWNED_FILES {
        out.remove_earlier(name)?;
    }
    Ok(())
}

/// Ends a gait directory: writes gait.json (an earlier result's files went in [`begin`], so
/// a basic gait written over a search leaves no curve behind).
pub fn finish(out: &mut OutputDir, r: &GaitResult, sys: &GaitSystem, extra: &Annotations) -> Result<(), ReportError> {
    let extra = &with_limits(r, sys, extra)?;
    if extra.is_empty() {
        out.write_json(MANIFEST, r)?;
    } else {
        out.write_json(MANIFEST, &annotated_json(r, extra)?)?;
    }
    Ok(())
}

/// The data files of `r` other than gait.json (see the module docs).
pub fn write_arrays(
    out: &mut OutputDir,
    r: &GaitResult,
    sys: &GaitSystem,
    params: &[(String, f64)],
    real: Real,
) -> Result<(), ReportError> {
    write_table(out, "theta", &theta_table(r))?;
    out.write_npy("theta_amplitude.npy", &[r.theta_amplitudes().len()], &r.theta_amplitudes())?;
    out.write_npy("theta_phase.npy", &[r.theta_phases().len()], &r.theta_phases())?;
    if !r.theta.angles.is_empty() {
        out.write_text("angles.csv", &angles_csv(r))?;
    }
    let snaps = &r.theta.snapshots;
    if let Some(first) = snaps.first() {
        let flat: Vec<f64> = snaps.iter().flat_map(|s| s.theta.iter().copied()).collect();
        out.write_npy("snapshots.npy", &[snaps.len(), first.theta.len()], &flat)?;
    }
    if !r.inputs.is_empty() {
        write_table(out, "inputs", &inputs_table(&r.inputs))?;
        out.write_npy("z_amplitude.npy", &[r.inputs.len()], &r.input_amplitudes())?;
        out.write_npy("z_phase.npy", &[r.inputs.len()], &r.input_phases())?;
        // the C table holds one harmonic: a multi-harmonic (refined) gait gets none
        // and a basic gait, which has no optimal cost, none either
        if r.kind != GaitKind::Basic && r.harmonics.as_ref().is_none_or(|h| h.len() <= 1) {
            out.write_text("gait_table.h", &gait_table_header_in(r, sys, params, real)?)?;
        }
    }
    if let Some(curve) = &r.curve {
        write_table(out, "curve", &curve_table(curve))?;
    }
    Ok(())
}

/// Writes DIR/gait.json and its arrays (see the module docs), without figures. Returns the
/// files written.
pub fn write_outputs(
    dir: &std::path::Path,
    r: &GaitResult,
    sys: &GaitSystem,
    params: &[(String, f64)],
) -> Result<Vec<PathBuf>, ReportError> {
    let mut out = OutputDir::create(dir)?;
    write_data(&mut out, r, sys, params)?;
    Ok(out.files().to_vec())
}

#[cfg(test)]
mod tests {
    use crate::gait_out::{solve_optimal, write_gait_dir, SolveOptions, Target, MIN_SEARCH_GRID};
    use wing_compiler::emit::Real;
    use wing_runtime::gait::GaitSystem;

    /// A result written over another's directory leaves none of the other's files, and a
    /// run that fails leaves no gait.json.
    #[test]
    fn a_gait_directory_holds_one_result_and_its_manifest_comes_last() {
        let name = "high_aspect_single";
        let values = wing_models::default_params(name).expect("compiled-in model");
        let model = wing_models::bilinear_at(name, &values).expect("parameters").expect("model");
        let names = wing_models::tunable_names(name).expect("compiled-in model");
        let params: Vec<(String, f64)> = names.iter().map(|n| n.to_string()).zip(values).collect();
        let sys = GaitSystem::new(&model).expect("gait system");
        let solve = |target| {
            let opts = SolveOptions { grid: MIN_SEARCH_GRID, ..SolveOptions::effort() };
            solve_optimal(&sys, target, &opts).expect("solved").with_provenance(model.model_hash, &params)
        };
        let tmp = tempfile::tempdir().expect("temporary directory");
        let dir = tmp.path().join("gait");
        let search = solve(Target::Search((3.0, 6.0)));
        write_gait_dir(&dir, &search, &sys, &params, Real::Double).expect("search written");
        for file in ["gait.json", "curve.csv", "curve.npy", "gamma_curve.svg", "gamma_curve.png", "gait_table.h"] {
            assert!(dir.join(file).exists(), "{file}");
        }
        let at = solve(Target::At(4.0));
        let written = write_gait_dir(&dir, &at, &sys, &params, Real::Double).expect("gait written");
        assert_eq!(written.last(), Some(&dir.join("gait.json")), "the manifest is written last");
        for file in ["curve.csv", "curve.npy", "gamma_curve.svg", "gamma_curve.png"] {
            assert!(!dir.join(file).exists(), "{file} of the search is left");
        }
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("gait.json")).expect("read")).expect("JSON");
        assert_eq!(json["omega"].as_f64(), Some(4.0));
        assert!(json.get("curve").is_none_or(|c| c.is_null()), "{:?}", json.get("curve"));
        // other tunable values than the gait's: gait_table.h is refused, and no manifest is left
        let other: Vec<(String, f64)> = params.iter().map(|(n, v)| (n.clone(), 2.0 * v)).collect();
        let failed = write_gait_dir(&dir, &at, &sys, &other, Real::Double);
        assert!(failed.is_err(), "mismatched tunables were written");
        assert!(!dir.join("gait.json").exists(), "a failed run left a gait.json");
        // ... nor any other file, of this run or of the one before
        let left: Vec<_> = std::fs::read_dir(&dir).expect("dir").map(|e| e.expect("entry").file_name()).collect();
        assert!(left.is_empty(), "a failed run left {left:?}");
    }
}
