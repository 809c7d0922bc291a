//! A sweep's result directory: `sweep.json` (what was swept), `points/NNNNNN.json` (one
//! file per point, written atomically), `table.csv`/`table.npy` and, for two varied
//! parameters, `heatmap-RECORD.svg/.png` per numeric record.

use super::point::{point_hash, PointResult};
use super::Sweep;
use crate::error::ReportError;
use crate::output::{write_atomic, OutputError};
use crate::plot::{heat_map, HeatMap};
use serde::Serialize;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The file of point `index` under `out`.
pub fn point_path(out: &Path, index: usize) -> PathBuf {
    out.join("points").join(format!("{index:06}.json"))
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> ReportError + '_ {
    move |e| ReportError::Output(OutputError::Io { path: path.to_path_buf(), source: e })
}

/// The finished point at `index` if its file exists, parses and carries the current hash.
fn finished(sweep: &Sweep, out: &Path, index: usize) -> Option<PointResult> {
    let text = std::fs::read_to_string(point_path(out, index)).ok()?;
    let r: PointResult = serde_json::from_str(&text).ok()?;
    // the hash names the point; the lengths are checked too, since the table indexes them
    // (a hand-edited file with the right hash is then computed again, not trusted)
    let shaped = r.params.len() == sweep.spec.axes.len() && r.record.len() == sweep.spec.record.len();
    (r.index == index && r.point_hash == point_hash(sweep, index) && shaped).then_some(r)
}

/// The points of `sweep` with no current result under `out` (missing, unreadable, or
/// computed for another sweep file or model: their hash differs), ascending. Creates `out`
/// and `out/points`.
pub fn pending(sweep: &Sweep, out: &Path) -> Result<Vec<usize>, ReportError> {
    let points = out.join("points");
    std::fs::create_dir_all(&points).map_err(io(&points))?;
    Ok((0..sweep.spec.n_points()).filter(|&i| finished(sweep, out, i).is_none()).collect())
}

/// Writes one point's result file atomically (a temporary name renamed into place).
pub fn write_point(out: &Path, r: &PointResult) -> Result<(), ReportError> {
    let text = serde_json::to_string_pretty(r).map_err(|e| ReportError::Failed(e.to_string()))?;
    Ok(write_atomic(&point_path(out, r.index), format!("{text}\n").as_bytes())?)
}

/// The table of a finished sweep: one row per point.
#[derive(Clone, Debug, Serialize)]
pub struct SweepTable {
    /// Column names: `index`, the varied parameters, `ok` (1 or 0), the records.
    pub columns: Vec<String>,
    /// The points' results, by index.
    pub points: Vec<PointResult>,
    /// Rows of numbers, `points.len() x columns.len()` (NaN for a missing or non-numeric
    /// value; a string record is in the CSV and the point files).
    pub values: Vec<f64>,
}

/// `sweep.json`: what the directory holds.
#[derive(Serialize)]
struct Manifest<'a> {
    format: &'static str,
    sweep: &'a str,
    sweep_hash: String,
    model: &'a str,
    n_points: usize,
    axes: Vec<(&'a str, &'a [f64])>,
    set: &'a [(String, f64)],
    compute: String,
    record: &'a [String],
    columns: &'a [String],
    failed: Vec<usize>,
}

fn number(v: &Value) -> f64 {
    match v {
        Value::Number(n) => n.as_f64().unwrap_or(f64::NAN),
        Value::Bool(b) => f64::from(u8::from(*b)),
        _ => f64::NAN,
    }
}

fn csv_cell(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::Number(n) if n.is_i64() || n.is_u64() => n.to_string(),
        Value::Number(n) => n.as_f64().map(|x| format!("{x:?}")).unwrap_or_default(),
        Value::String(s) if s.contains([',', '"', '\n']) => format!("\"{}\"", s.replace('"', "\"\"")),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Reads every point's current result (all must be finished) and writes `table.csv`,
/// `table.npy`, `sweep.json` and, over two varied parameters, one heat map per numeric
/// record. Returns the table.
pub fn finish(sweep: &Sweep, out: &Path) -> Result<SweepTable, ReportError> {
    let spec = &sweep.spec;
    let n = spec.n_points();
    let mut points = Vec::with_capacity(n);
    let mut missing = Vec::new();
    for i in 0..n {
        match finished(sweep, out, i) {
            Some(p) => points.push(p),
            None => missing.push(i),
        }
    }
    if !missing.is_empty() {
        return Err(ReportError::Failed(format!(
            "{} of {n} points have no current result in {} (first: {}); run the sweep again to compute them",
            missing.len(),
            out.display(),
            missing[0]
        )));
    }
    // sweep.json is the manifest: an earlier one goes before the table is rewritten, and
    // with it what an earlier sweep of other records or more points left (heat maps of
    // other records, point files past this sweep's last), so that the directory holds one
    // sweep's results
    remove_if_present(&out.join("sweep.json"))?;
    remove_other_sweeps_files(out, n)?;
    let mut columns = vec!["index".to_string()];
    columns.extend(spec.axes.iter().map(|a| a.name.clone()));
    columns.push("ok".into());
    columns.extend(spec.record.iter().cloned());
    let mut values = Vec::with_capacity(n * columns.len());
    let mut csv = columns.join(",") + "\n";
    for p in &points {
        let mut row = vec![p.index as f64];
        row.extend(p.params.iter().map(|(_, v)| *v));
        row.push(if p.status == "ok" { 1.0 } else { 0.0 });
        row.extend(p.record.iter().map(|(_, v)| number(v)));
        let mut cells: Vec<String> = row[..spec.axes.len() + 2].iter().map(|x| format!("{x:?}")).collect();
        cells[0] = p.index.to_string();
        let ok = cells.len() - 1;
        cells[ok] = if p.status == "ok" { "1" } else { "0" }.to_string();
        cells.extend(p.record.iter().map(|(_, v)| csv_cell(v)));
        csv.push_str(&cells.join(","));
        csv.push('\n');
        values.extend(row);
    }
    write_atomic(&out.join("table.csv"), csv.as_bytes())?;
    crate::output::write_npy_f64(&out.join("table.npy"), &[n, columns.len()], &values)?;
    if spec.axes.len() == 2 {
        heat_maps(sweep, out, &points)?;
    }
    let manifest = Manifest {
        format: "wingc-sweep-1",
        sweep: &sweep.file_name,
        sweep_hash: sweep.hash(),
        model: &sweep.model_name,
        n_points: n,
        axes: spec.axes.iter().map(|a| (a.name.as_str(), a.values.as_slice())).collect(),
        set: &spec.set,
        compute: format!("{:?}", spec.compute),
        record: &spec.record,
        columns: &columns,
        failed: points.iter().filter(|p| p.status != "ok").map(|p| p.index).collect(),
    };
    crate::output::write_json(&out.join("sweep.json"), &manifest)?;
    Ok(SweepTable { columns, points, values })
}

/// `heatmap-RECORD.svg/.png` for each record with at least one number: the second varied
/// parameter across, the first up.
fn heat_maps(sweep: &Sweep, out: &Path, points: &[PointResult]) -> Result<(), ReportError> {
    let spec = &sweep.spec;
    let (ya, xa) = (&spec.axes[0], &spec.axes[1]);
    for (k, name) in spec.record.iter().enumerate() {
        let values: Vec<f64> = points.iter().map(|p| number(&p.record[k].1)).collect();
        if !values.iter().any(|v| v.is_finite()) {
            continue;
        }
        let model = Path::new(&sweep.model_name).file_stem().map(|s| s.to_string_lossy().into_owned());
        let title = format!("{name} over {} and {} ({})", xa.name, ya.name, model.unwrap_or_default());
        let h = HeatMap {
            title: &title,
            x_label: &xa.name,
            x: &xa.values,
            y_label: &ya.name,
            y: &ya.values,
            values: &values,
            value_label: name,
        };
        heat_map(&out.join(format!("heatmap-{name}")), &h)?;
    }
    Ok(())
}

/// Removes every heat map under `out` (this run writes its own afterwards) and every point
/// file whose index is `n` or more.
fn remove_other_sweeps_files(out: &Path, n: usize) -> Result<(), ReportError> {
    let names = |dir: &Path| -> Result<Vec<String>, ReportError> {
        let entries = std::fs::read_dir(dir).map_err(io(dir))?;
        Ok(entries.filter_map(|e| e.ok()).filter_map(|e| e.file_name().into_string().ok()).collect())
    };
    for name in names(out)? {
        if name.starts_with("heatmap-") && (name.ends_with(".svg") || name.ends_with(".png")) {
            remove_if_present(&out.join(&name))?;
        }
    }
    let points = out.join("points");
    for name in names(&points)? {
        let index = name.strip_suffix(".json").filter(|s| s.len() == 6).and_then(|s| s.parse::<usize>().ok());
        if index.is_some_and(|i| i >= n) {
            remove_if_present(&points.join(&name))?;
        }
    }
    Ok(())
}

/// Removes `path` if an earlier run left it.
fn remove_if_present(path: &Path) -> Result<(), ReportError> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io(path)(e)),
        _ => Ok(()),
    }
}
