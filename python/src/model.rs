//! `NativeModel`: one compiled model at one set of parameter values, and the computations
//! on it. Results cross into Python as JSON text (the same objects the command line writes)
//! and flat arrays; `wingc/__init__.py` wraps them in numpy and scipy types.

use crate::errors::{load_error, report_error};
use crate::interrupt;
use numpy::{IntoPyArray, PyArray1, ToPyArray};
use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, OnceLock};
use wing_report::gait_out::{self, Annotations, SolveOptions, Target};
use wing_report::load::Prepared;
use wing_report::simulation::{self, Settings};
use wing_runtime::gait::{BranchChoice, Cost, GaitResult, GaitSystem};
use wing_runtime::simulate::ModelKind;
use wing_runtime::sparse::Csc;

/// What a model holds once loaded: shared with worker threads.
struct Inner {
    prep: Prepared,
    /// The gait solvers' system, built on first use.
    sys: OnceLock<Result<Arc<GaitSystem>, String>>,
}

impl Inner {
    fn system(&self) -> Result<Arc<GaitSystem>, String> {
        self.sys.get_or_init(|| GaitSystem::new(&self.prep.bilinear).map(Arc::new).map_err(|e| e.to_string())).clone()
    }
}

/// A compiled model evaluated at its parameter values (see `wingc.load`).
#[pyclass(frozen, module = "wingc._native")]
pub struct NativeModel {
    inner: Arc<Inner>,
}

/// A sparse matrix as `(nrows, ncols, col_ptr, row_idx, values)`: compressed columns.
type CscParts<'py> = (usize, usize, Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<f64>>);

/// A simulation for Python: summary.json's text, the series' column names and columns.
type SimulationParts<'py> = (String, Vec<String>, Vec<Bound<'py, PyArray1<f64>>>);

/// The compressed columns of `c` as numpy arrays (indices int64, as scipy takes them).
fn csc_parts<'py>(py: Python<'py>, c: &Csc) -> CscParts<'py> {
    let index = |v: &[usize]| v.iter().map(|&i| i as i64).collect::<Vec<i64>>().into_pyarray(py);
    (c.nrows, c.ncols, index(&c.col_ptr), index(&c.row_idx), c.values.to_pyarray(py))
}

fn json_text<T: serde::Serialize>(value: &T) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| PyValueError::new_err(format!("JSON: {e}")))
}

/// The JSON `wingc gait ... --json` prints: the result with its provenance and limits.
fn gait_json(result: GaitResult, sys: &GaitSystem, prep: &Prepared) -> Result<String, wing_report::ReportError> {
    let result = result.with_provenance(prep.bilinear.model_hash, &prep.params);
    let json = gait_out::annotated_json(&result, &gait_out::with_limits(&result, sys, &Annotations::new())?)?;
    serde_json::to_string(&json).map_err(|e| wing_report::ReportError::Failed(e.to_string()))
}

/// Loads `spec` (a path or a built-in model name) with the declared parameters of
/// `params` replaced and the tunables of `tunables` set; compiles off the GIL.
#[pyfunction]
#[pyo3(signature = (spec, params, tunables))]
pub fn load(
    py: Python<'_>,
    spec: String,
    params: Vec<(String, f64)>,
    tunables: Vec<(String, f64)>,
) -> PyResult<NativeModel> {
    let prep = interrupt::run(py, None, move || {
        let loaded = wing_report::load::load(&spec, &params)?;
        wing_report::load::prepare(loaded, &tunables)
    })?
    .map_err(|e| load_error(py, e))?;
    Ok(NativeModel { inner: Arc::new(Inner { prep, sys: OnceLock::new() }) })
}

/// Compiles the model text `source` (read from `file_name`) with `tunables` set: what a
/// pickled `Model` is rebuilt from, so that it needs no file.
#[pyfunction]
pub fn load_text(
    py: Python<'_>,
    file_name: String,
    source: String,
    tunables: Vec<(String, f64)>,
) -> PyResult<NativeModel> {
    let prep = interrupt::run(py, None, move || {
        let loaded = wing_report::load::compile_text(file_name, &source)
            .map_err(|d| wing_report::load::LoadError::Model(Box::new(d)))?;
        wing_report::load::prepare(loaded, &tunables)
    })?
    .map_err(|e| load_error(py, e))?;
    Ok(NativeModel { inner: Arc::new(Inner { prep, sys: OnceLock::new() }) })
}

#[pymethods]
impl NativeModel {
    /// The model's name (its `model` declaration).
    #[getter]
    fn name(&self) -> String {
        self.inner.prep.bilinear.parts.name.clone()
    }

    /// Where the model came from: the path, or `<builtin>/NAME.wing`.
    #[getter]
    fn file_name(&self) -> String {
        self.inner.prep.loaded.file_name.clone()
    }

    /// The text that was compiled (after parameter replacements).
    #[getter]
    fn source(&self) -> String {
        self.inner.prep.loaded.text.clone()
    }

    /// The model hash as gait.json records it (`0x` and 16 hex digits).
    #[getter]
    fn model_hash(&self) -> String {
        format!("0x{:016x}", self.inner.prep.bilinear.model_hash)
    }

    /// Every tunable with the value used, in declaration order.
    #[getter]
    fn tunables(&self) -> Vec<(String, f64)> {
        self.inner.prep.params.clone()
    }

    /// `model.json` of `wingc export` as JSON text.
    fn export_json(&self) -> PyResult<String> {
        json_text(&wing_report::export::export_json(&self.inner.prep.loaded, &self.inner.prep.bilinear))
    }

    /// `mu = m / m_t` on the masses, 0 on the angles: the centre-of-mass row.
    fn mu<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.prep.bilinear.parts.mu.to_pyarray(py)
    }

    /// A matrix by its export name: `(structured, parts)`, where `parts` are compressed
    /// columns of the `(n+1) x (n+1)` core `C` of `E^T C E` when `structured`, of the matrix
    /// itself otherwise (`B`).
    fn matrix<'py>(&self, py: Python<'py>, name: &str) -> PyResult<(bool, CscParts<'py>)> {
        let bil = &self.inner.prep.bilinear;
        let core = match name {
            "J0" => &bil.parts.j0,
            "K" => &bil.parts.k,
            "D" => &bil.parts.d,
            "Lambda" => &bil.lambda,
            "Q_y" => &bil.q_y,
            "B" => return Ok((false, csc_parts(py, &bil.parts.b))),
            other => {
                return Err(PyKeyError::new_err(format!(
                    "no matrix `{other}` (matrices: {})",
                    wing_report::export::ARRAYS.join(", ")
                )))
            }
        };
        Ok((true, csc_parts(py, &core.core)))
    }

    /// The natural modes as the JSON of `wingc modes --json`.
    fn modes(&self, py: Python<'_>) -> PyResult<String> {
        let inner = self.inner.clone();
        let r = interrupt::run(py, None, move || wing_runtime::modes::natural_modes(&inner.prep.bilinear))?;
        let modes = r.map_err(|e| report_error(py, e.into()))?;
        json_text(&modes)
    }

    /// The basic gait (8) as the JSON of `wingc gait basic --json`, scaled at `omega`
    /// (default: the model's gait block; the unit shape without one).
    #[pyo3(signature = (omega=None))]
    fn gait_basic(&self, py: Python<'_>, omega: Option<f64>) -> PyResult<String> {
        if let Some(w) = omega {
            check_omega(w)?;
        }
        let inner = self.inner.clone();
        let r = interrupt::run(py, None, move || {
            let sys = inner.system().map_err(wing_report::ReportError::Failed)?;
            let omega = omega.or(inner.prep.loaded.model.gait.omega);
            gait_json(gait_out::solve_basic(&sys, omega)?, &sys, &inner.prep)
        })?;
        r.map_err(|e| report_error(py, e))
    }

    /// The optimal gait of Theorem 1 as the JSON of `wingc gait optimal --json`, at
    /// `omega`, or the global optimum over `search = (lo, hi)` on `grid` points; `cost`
    /// = `(effort, curvature, power)` weights (default: the model's gait block, else effort);
    /// `branch` one of `both`, `sym`, `anti`, `full`; `surrogate=True` searches with the
    /// surrogate (`wingc gait optimal --surrogate`). A search stops on Ctrl-C.
    #[pyo3(signature = (omega=None, search=None, grid=gait_out::DEFAULT_SEARCH_GRID, cost=None, branch="both", surrogate=false))]
    #[allow(clippy::too_many_arguments)] // the keyword arguments of a Python method
    fn gait_optimal(
        &self,
        py: Python<'_>,
        omega: Option<f64>,
        search: Option<(f64, f64)>,
        grid: usize,
        cost: Option<(f64, f64, f64)>,
        branch: &str,
        surrogate: bool,
    ) -> PyResult<String> {
        let model = &self.inner.prep.loaded.model;
        let target = match (omega, search, model.gait.omega, model.gait.search) {
            (Some(_), Some(_), _, _) => return Err(PyValueError::new_err("give omega or search, not both")),
            (Some(w), None, _, _) => Target::At(check_omega(w)?),
            (None, Some(r), _, _) => Target::Search(check_range(r)?),
            (None, None, Some(w), _) => Target::At(check_omega(w)?),
            (None, None, None, Some(r)) => Target::Search(check_range(r)?),
            (None, None, None, None) => {
                return Err(PyValueError::new_err(format!(
                    "give omega=W or search=(LO, HI): {} has no frequency in a gait block",
                    model.name
                )))
            }
        };
        let cost = match (cost, &model.gait.cost) {
            (Some((effort, curvature, power)), _) => Cost { effort, curvature, power },
            (None, Some(c)) => Cost { effort: c.effort, curvature: c.curvature, power: c.power },
            (None, None) => Cost::effort(),
        };
        cost.validate().map_err(PyValueError::new_err)?;
        let choice = match branch {
            "both" => BranchChoice::Both,
            "sym" | "symmetric" => BranchChoice::Sym,
            "anti" | "antisymmetric" => BranchChoice::Anti,
            "full" => BranchChoice::Full,
            other => return Err(PyValueError::new_err(format!("branch `{other}`: expected both, sym, anti or full"))),
        };
        if surrogate && matches!(target, Target::At(_)) {
            return Err(PyValueError::new_err("surrogate=True applies to a search: give search=(LO, HI)"));
        }
        let surrogate = surrogate.then(wing_runtime::gait::SurrogateOptions::default);
        let opts = SolveOptions { cost, choice, grid, surrogate, show_bar: false };
        let inner = self.inner.clone();
        let cancel = Arc::new(AtomicBool::new(false));
        let flag = cancel.clone();
        let r = interrupt::run(py, Some(cancel), move || {
            let sys = inner.system().map_err(wing_report::ReportError::Failed)?;
            let result = gait_out::solve_optimal_cancellable(&sys, target, &opts, Some(flag))?;
            gait_json(result, &sys, &inner.prep)
        })?;
        r.map_err(|e| report_error(py, e))
    }

    /// Simulates the gait of `gait_json` (a gait.json text) with the `equations` (`reduced`,
    /// `bilinear` or `nonlinear`): `(summary_json, columns, values)` with `summary.json`'s
    /// object and the time series column by column (timeseries.csv's columns). `scheme` is
    /// the time step, `midpoint` or `sdirk2` (docs/simulate.md#time-stepping).
    #[pyo3(signature = (gait_json, equations, periods, steps_per_period, average_periods, amplitude_scale, initial_velocity, allow_foreign_gait, scheme, record_every))]
    #[allow(clippy::too_many_arguments)] // one keyword per option of `wingc simulate`
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        gait_json: String,
        equations: &str,
        periods: usize,
        steps_per_period: usize,
        average_periods: usize,
        amplitude_scale: f64,
        initial_velocity: Option<f64>,
        allow_foreign_gait: bool,
        scheme: &str,
        record_every: usize,
    ) -> PyResult<SimulationParts<'py>> {
        let scheme: wing_runtime::simulate::Scheme = scheme.parse().map_err(PyValueError::new_err)?;
        let kind = match equations {
            "reduced" => ModelKind::Reduced,
            "bilinear" => ModelKind::Bilinear,
            "nonlinear" | "full" => ModelKind::Nonlinear,
            other => {
                return Err(PyValueError::new_err(format!("model `{other}`: expected reduced, bilinear or nonlinear")))
            }
        };
        let settings = Settings {
            periods,
            steps_per_period,
            average_periods,
            amplitude_scale,
            initial_velocity,
            record_every,
            scheme,
        };
        settings.validate().map_err(|e| report_error(py, e))?;
        let inner = self.inner.clone();
        let r = interrupt::run(py, None, move || {
            let bil = &inner.prep.bilinear;
            let gait = simulation::parse_gait(&gait_json, "the gait", bil)?;
            if !allow_foreign_gait {
                simulation::check_gait_provenance(
                    &gait,
                    bil,
                    &inner.prep.params,
                    "pass allow_foreign_gait=True to simulate it anyway",
                )?;
            }
            let run = simulation::run_one(kind, bil, &gait, &settings)?;
            let recorded = simulation::recorded_masses(&bil.parts.geometry, &run.series.mass_ids);
            let table = simulation::series_table(&run, &recorded);
            let summary = simulation::summarize(&run, &gait, "the gait", &settings, recorded, Vec::new());
            let text = serde_json::to_string(&summary).map_err(|e| wing_report::ReportError::Failed(e.to_string()))?;
            let (names, columns): (Vec<String>, Vec<Vec<f64>>) =
                table.columns().iter().map(|(n, c)| (n.clone(), c.clone())).unzip();
            Ok::<_, wing_report::ReportError>((text, names, columns))
        })?;
        let (text, names, columns) = r.map_err(|e| report_error(py, e))?;
        // each column moves into a numpy array: no element becomes a Python float
        Ok((text, names, columns.into_iter().map(|c| c.into_pyarray(py)).collect()))
    }
}

fn check_omega(w: f64) -> PyResult<f64> {
    if w.is_finite() && w > 0.0 {
        Ok(w)
    } else {
        Err(PyValueError::new_err(format!("omega must be a positive frequency in rad/s, got {w}")))
    }
}

fn check_range((lo, hi): (f64, f64)) -> PyResult<(f64, f64)> {
    if lo > 0.0 && hi > lo && hi.is_finite() {
        Ok((lo, hi))
    } else {
        Err(PyValueError::new_err(format!("search needs 0 < lo < hi, got ({lo}, {hi})")))
    }
}
