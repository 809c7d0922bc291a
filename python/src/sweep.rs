//! `NativeSweep`: a sweep file and its model, for `wingc.sweep` (docs/sweeps.md). A cluster
//! task rebuilds it from four strings (`parts`), so workers need neither file.

use crate::errors::report_error;
use crate::interrupt;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;
use wing_report::sweep::{self, PointResult, Sweep};

/// A checked sweep (see `wingc.sweep`).
#[pyclass(frozen, module = "wingc._native")]
pub struct NativeSweep {
    sweep: Sweep,
}

/// Reads and checks the sweep file at `path` (its model relative to its folder).
#[pyfunction]
pub fn sweep_from_file(py: Python<'_>, path: PathBuf) -> PyResult<NativeSweep> {
    // compiling the model takes a while: off the GIL (a cluster worker keeps its heartbeat)
    let sweep = interrupt::run(py, None, move || Sweep::from_file(&path))?.map_err(|e| report_error(py, e))?;
    Ok(NativeSweep { sweep })
}

/// A sweep from `(file_name, text, model_name, model_text)`, as `NativeSweep.parts` gives.
#[pyfunction]
pub fn sweep_from_parts(
    py: Python<'_>,
    file_name: &str,
    text: &str,
    model_name: &str,
    model_text: &str,
) -> PyResult<NativeSweep> {
    let parts = (file_name.to_string(), text.to_string(), model_name.to_string(), model_text.to_string());
    let sweep = interrupt::run(py, None, move || Sweep::from_parts(&parts.0, &parts.1, &parts.2, &parts.3))?
        .map_err(|e| report_error(py, e))?;
    Ok(NativeSweep { sweep })
}

#[pymethods]
impl NativeSweep {
    /// `(file_name, text, model_name, model_text)`: everything a worker needs.
    #[getter]
    fn parts(&self) -> (String, String, String, String) {
        let s = &self.sweep;
        (s.file_name.clone(), s.text.clone(), s.model_name.clone(), s.model_text.clone())
    }

    /// The number of points.
    #[getter]
    fn n_points(&self) -> usize {
        self.sweep.spec.n_points()
    }

    /// The sweep's hash (changes with the file or the model).
    #[getter]
    fn hash(&self) -> String {
        self.sweep.hash()
    }

    /// The hash of point `index`.
    fn point_hash(&self, index: usize) -> PyResult<String> {
        self.check(index)?;
        Ok(sweep::point_hash(&self.sweep, index))
    }

    /// The varied parameters' values at point `index`.
    fn point(&self, index: usize) -> PyResult<Vec<(String, f64)>> {
        self.check(index)?;
        Ok(self.sweep.spec.point(index))
    }

    /// Computes point `index` off the GIL: its result file's JSON text.
    fn run_point(&self, py: Python<'_>, index: usize) -> PyResult<String> {
        self.check(index)?;
        let sweep = self.sweep.clone();
        let r = interrupt::run(py, None, move || sweep::run_point(&sweep, index))?;
        serde_json::to_string_pretty(&r).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The points with no current result under `out`, ascending.
    fn pending(&self, py: Python<'_>, out: PathBuf) -> PyResult<Vec<usize>> {
        // it reads and hashes every point file: off the GIL
        let sweep = self.sweep.clone();
        interrupt::run(py, None, move || sweep::pending(&sweep, &out))?.map_err(|e| report_error(py, e))
    }

    /// Writes a point's result (JSON text from `run_point`) atomically under `out`, after
    /// checking that it belongs to this sweep.
    fn write_point(&self, py: Python<'_>, out: PathBuf, result_json: &str) -> PyResult<()> {
        let r: PointResult = serde_json::from_str(result_json)
            .map_err(|e| PyValueError::new_err(format!("not a sweep point result: {e}")))?;
        self.check(r.index)?;
        if r.point_hash != sweep::point_hash(&self.sweep, r.index) {
            return Err(PyValueError::new_err(format!(
                "point {} was computed for another sweep file or model (hash {})",
                r.index, r.point_hash
            )));
        }
        sweep::write_point(&out, &r).map_err(|e| report_error(py, e))
    }

    /// Writes the table and figures from the point files under `out`: `(columns, values)`
    /// with the values row by row.
    fn finish<'py>(&self, py: Python<'py>, out: PathBuf) -> PyResult<(Vec<String>, Bound<'py, PyArray1<f64>>)> {
        let sweep = self.sweep.clone();
        let r = interrupt::run(py, None, move || sweep::finish(&sweep, &out))?;
        let t = r.map_err(|e| report_error(py, e))?;
        Ok((t.columns, t.values.into_pyarray(py)))
    }

    /// Runs every pending point on `jobs` threads (0: all cores), then `finish`:
    /// `(computed, reused, failed)`.
    fn run_local(&self, py: Python<'_>, out: PathBuf, jobs: usize) -> PyResult<(usize, usize, usize)> {
        let sweep = self.sweep.clone();
        // Ctrl-C sets the flag: no further point starts, the worker pool winds down
        let cancel = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let flag = cancel.clone();
        let r =
            interrupt::run(py, Some(cancel), move || sweep::run_local(&sweep, &out, jobs, &|_, _| {}, Some(&flag)))?;
        let (run, _) = r.map_err(|e| report_error(py, e))?;
        Ok((run.computed, run.reused, run.failed))
    }
}

impl NativeSweep {
    fn check(&self, index: usize) -> PyResult<()> {
        let n = self.sweep.spec.n_points();
        if index < n {
            Ok(())
        } else {
            Err(PyValueError::new_err(format!("point {index} out of range: the sweep has {n} points")))
        }
    }
}
