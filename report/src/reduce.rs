//! The outputs of `wingc reduce` (docs/reduction.md): the accuracy of a reduced-order model
//! against the full one as a table, JSON and CSV, and its result directory with the basis
//! and the projected matrices as NPY and `reduced.json` describing the reduction, and the
//! plant files of [`crate::plant`].

use crate::error::ReportError;
use crate::output::{format_f64, OutputDir, Table};
use crate::plant::PlantFiles;
use serde::Serialize;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use wing_runtime::reduce::{AccuracyPoint, ReducedModel, Reduction};

/// What `wingc reduce` prints with `--json` and writes as `accuracy.json`.
#[derive(Clone, Debug, Serialize)]
pub struct ReduceReport {
    /// Model name.
    pub model: String,
    /// Target speed `v_y` of the gaits compared, m/s.
    pub v_y: f64,
    /// The reduced model.
    pub reduction: Reduction,
    /// The comparison at each frequency (actuation effort, the better mirror branch).
    pub accuracy: Vec<AccuracyPoint>,
}

/// `reduced.json`: the reduction, the model it reduces and the array files beside it.
#[derive(Clone, Debug, Serialize)]
struct ReducedJson<'a> {
    model: &'a str,
    #[serde(flatten)]
    reduction: &'a Reduction,
    /// File names of the basis and the projected matrices.
    arrays: Vec<String>,
}

/// The accuracy as columns (NaN where a gait is infeasible): `omega, gamma_full,
/// gamma_reduced, rel_error, speed_full, speed_error`.
pub fn accuracy_table(points: &[AccuracyPoint]) -> Table {
    let col = |f: &dyn Fn(&AccuracyPoint) -> Option<f64>| -> Vec<f64> {
        points.iter().map(|p| f(p).unwrap_or(f64::NAN)).collect()
    };
    Table::new()
        .column("omega", col(&|p| Some(p.omega)))
        .column("gamma_full", col(&|p| p.gamma_full))
        .column("gamma_reduced", col(&|p| p.gamma_reduced))
        .column("rel_error", col(&|p| p.rel_error))
        .column("speed_full", col(&|p| p.speed_full))
        .column("speed_error", col(&|p| p.speed_error))
}

/// A relative error in percent, `-` when missing.
fn percent(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |e| format!("{:+.3}%", 100.0 * e))
}

fn gamma(v: Option<f64>) -> String {
    v.map_or_else(|| "infeasible".into(), |g| format!("{g:.6e}"))
}

/// One line naming the basis: `R = 24 gait basis (10 modes + 14 vectors at w = 4, 8 rad/s)`.
pub fn basis_line(r: &Reduction) -> String {
    let kind = r.basis.map_or_else(|| "given".to_string(), |b| b.to_string());
    let at = if r.frequencies.is_empty() {
        String::new()
    } else {
        let w: Vec<String> = r.frequencies.iter().map(|w| format_f64(*w)).collect();
        format!(" at w = {} rad/s", w.join(", "))
    };
    format!(
        "R = {} {kind} basis ({} modes + {} vectors{at}) of {} coordinates",
        r.modes, r.n_modes, r.extra, r.n_theta_full
    )
}

/// The table `wingc reduce` prints.
pub fn summary_table(rep: &ReduceReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "reduced model of {}: {}", rep.model, basis_line(&rep.reduction));
    let _ = writeln!(s, "  v_y = {} m/s, actuation effort, the better mirror branch", format_f64(rep.v_y));
    let _ = writeln!(
        s,
        "  {:>10}  {:>14}  {:>14}  {:>15}  {:>12}",
        "w [rad/s]", "gamma", "gamma_R", "gamma_R/gamma-1", "v_full/v_y-1"
    );
    for p in &rep.accuracy {
        let _ = writeln!(
            s,
            "  {:>10}  {:>14}  {:>14}  {:>15}  {:>12}",
            format!("{:.4}", p.omega),
            gamma(p.gamma_full),
            gamma(p.gamma_reduced),
            percent(p.rel_error),
            percent(p.speed_error)
        );
    }
    let _ = writeln!(s, "  (v_full: averaged speed (10) of the full model driven by the reduced gait's input)");
    s
}

/// The lines `wingc gait optimal --modes R` adds to the gait summary.
pub fn reduction_rows(r: &Reduction) -> String {
    let mut s = format!("  {:<22} {}\n", "reduced model", basis_line(r));
    if let (Some(v), Some(e)) = (r.speed_full, r.speed_error) {
        let _ = writeln!(
            s,
            "  {:<22} {} m/s ({}) of the full model under the input",
            "full-model speed",
            format_f64(v),
            percent(Some(e))
        );
    }
    s
}

/// Writes DIR/accuracy.json, accuracy.csv, reduced.json, basis.npy (`n_theta x R`) and the
/// projected matrices (`j0.npy`, `k.npy`, ..., see [`wing_runtime::reduce::ReducedMatrices::arrays`]).
/// With `plant`, also the plant files (`plant.json`, the C headers, the state-space model).
/// Returns the files written.
pub fn write_reduce_dir(
    dir: &Path,
    rep: &ReduceReport,
    red: &ReducedModel,
    plant: &PlantFiles,
) -> Result<Vec<PathBuf>, ReportError> {
    let mut arrays = vec![red.basis.array()];
    arrays.extend(red.matrices.arrays());
    let mut out = OutputDir::create(dir)?;
    // the JSON files describe the arrays: an earlier run's go first, this run's come after
    // the arrays
    for name in ["accuracy.json", "reduced.json"] {
        out.remove_earlier(name)?;
    }
    out.write_csv("accuracy.csv", &accuracy_table(&rep.accuracy))?;
    let names: Vec<String> = arrays.iter().map(|a| format!("{}.npy", a.name)).collect();
    for (a, name) in arrays.iter().zip(&names) {
        out.write_npy(name, &a.shape, &a.data)?;
    }
    out.write_json("accuracy.json", rep)?;
    out.write_json("reduced.json", &ReducedJson { model: &rep.model, reduction: &rep.reduction, arrays: names })?;
    plant.write(&mut out)?;
    Ok(out.files().to_vec())
}
