//! Design sweeps (docs/sweeps.md): a TOML file names a model, parameters to vary and a
//! computation; every point is computed independently and its result written atomically
//! to `points/NNNNNN.json` with a hash of everything it depends on, so an interrupted run
//! resumes by skipping the finished points and a changed file never reuses a stale one.
//! At the end the points become a table (CSV and NPY) and, over two parameters, heat maps.
//!
//! - [`spec`]: the file's format, the points;
//! - [`point`]: one point's computation, result and hash;
//! - [`dir`]: the result directory: pending points, point files, the table and figures;
//! - [`run_local`]: all points on this machine's threads.
//!
//! The Python package runs the same points as tasks of a Dask cluster (docs/python.md).

pub mod dir;
pub mod point;
pub mod spec;

pub use dir::{finish, pending, write_point, SweepTable};
pub use point::{point_hash, run_point, PointResult};
pub use spec::{Axis, Compute, SweepSpec};

use crate::error::ReportError;
use crate::load::{compile_text, read_source, source_message};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A sweep ready to run: the parsed file, the model's text and which parameters are tunable.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The sweep file's name, for messages and `sweep.json`.
    pub file_name: String,
    /// The sweep file's text.
    pub text: String,
    /// The parsed file.
    pub spec: SweepSpec,
    /// The model's display name (its path, or `<builtin>/NAME.wing`).
    pub model_name: String,
    /// The model's text before any parameter is replaced.
    pub model_text: String,
    /// The model's tunable parameters (set on the compiled model; the others are replaced
    /// in the text).
    pub tunables: Vec<String>,
}

impl Sweep {
    /// Reads and checks the sweep file at `path`; its `model` is a path relative to the
    /// file's folder, or a built-in model's name.
    pub fn from_file(path: &Path) -> Result<Sweep, ReportError> {
        let text = wing_dsl::source_file::read_text(path, wing_dsl::parse::MAX_SOURCE_BYTES)
            .map_err(|e| ReportError::Invalid(format!("cannot read the sweep file `{}`: {e}", path.display())))?;
        let file_name = path.display().to_string();
        let spec = SweepSpec::parse(&file_name, &text)?;
        // a path is taken relative to the sweep file's folder only, never to the current
        // one (the same file must run the same model wherever it is started from); a bare
        // name that is no file there is a built-in model
        let relative = path.parent().unwrap_or(Path::new(".")).join(&spec.model);
        let builtin = wing_models::source(&spec.model).is_some() && !relative.exists();
        let model_spec = if Path::new(&spec.model).is_absolute() || builtin {
            spec.model.clone()
        } else {
            relative.display().to_string()
        };
        let (model_name, model_text) = read_source(&model_spec)
            .map_err(|e| ReportError::Invalid(format!("{file_name}: model: {}", source_message(&model_spec, &e))))?;
        Sweep::from_parts(&file_name, &text, &model_name, &model_text)
    }

    /// A sweep from the texts of its file and of its model (what a cluster worker gets:
    /// it needs neither file).
    pub fn from_parts(file_name: &str, text: &str, model_name: &str, model_text: &str) -> Result<Sweep, ReportError> {
        let spec = SweepSpec::parse(file_name, text)?;
        // the model at its defaults: it must compile, and every name must be its parameter
        let loaded = compile_text(model_name.to_string(), model_text)
            .map_err(|d| ReportError::Invalid(format!("{file_name}: the model has errors:\n{}", d.render(false))))?;
        let declared: Vec<&str> = loaded.model.params.iter().map(|p| p.name.as_str()).collect();
        let names = spec.set.iter().map(|(k, _)| k).chain(spec.axes.iter().map(|a| &a.name));
        for name in names {
            if !declared.contains(&name.as_str()) {
                return Err(ReportError::Invalid(format!(
                    "{file_name}: `{name}` is not a parameter of {} (parameters: {})",
                    loaded.model.name,
                    declared.join(", ")
                )));
            }
        }
        Ok(Sweep {
            file_name: file_name.to_string(),
            text: text.to_string(),
            spec,
            model_name: model_name.to_string(),
            model_text: model_text.to_string(),
            tunables: loaded.symbolic.tunables.iter().map(|t| t.name.clone()).collect(),
        })
    }

    /// The sweep's hash: that of its first point (the version, the model's text, the fixed
    /// parameters, the computation and the records) with every value of every axis, so that
    /// any change of the file but its comments and layout changes it.
    pub fn hash(&self) -> String {
        let mut s = point_hash(self, 0);
        for a in &self.spec.axes {
            s.push_str(&format!("\0{}:", a.name));
            for v in &a.values {
                s.push_str(&format!("{:016x};", v.to_bits()));
            }
        }
        point::fnv1a(s.as_bytes())
    }
}

/// What a local run did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LocalRun {
    /// Points in the sweep.
    pub n_points: usize,
    /// Points computed by this run.
    pub computed: usize,
    /// Finished points found in the directory and kept.
    pub reused: usize,
    /// Points whose computation failed (recorded as failed).
    pub failed: usize,
}

/// Runs every pending point of `sweep` on `jobs` threads (0: all cores), writing each
/// point's result as it finishes, then the table and figures. `progress(done, total)` is
/// called as points finish. Once `cancel` is set (from another thread: the Python
/// package's Ctrl-C) no further point starts, the finished ones stay, and the run ends
/// with an error instead of the table.
pub fn run_local(
    sweep: &Sweep,
    out: &Path,
    jobs: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: Option<&std::sync::atomic::AtomicBool>,
) -> Result<(LocalRun, SweepTable), ReportError> {
    let cancelled = || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let todo = pending(sweep, out)?;
    let workers = match jobs {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
    .min(todo.len().max(1));
    // Plain threads, not a rayon pool: each point runs in a one-thread pool of its own
    // (`run_point`), and a rayon worker that waits on another pool takes further points
    // from its own meanwhile, so points would nest without bound (231 threads at
    // `--jobs 2`) and all start before a Ctrl-C could stop any.
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let failure: std::sync::Mutex<Option<ReportError>> = std::sync::Mutex::new(None);
    let failed_already = || failure.lock().map_or(true, |f| f.is_some());
    let work = || loop {
        if cancelled() || failed_already() {
            return;
        }
        let Some(&i) = todo.get(next.fetch_add(1, Ordering::Relaxed)) else { return };
        let r = run_point(sweep, i);
        match write_point(out, &r) {
            Ok(()) => progress(done.fetch_add(1, Ordering::Relaxed) + 1, todo.len()),
            Err(e) => {
                if let Ok(mut f) = failure.lock() {
                    f.get_or_insert(e);
                }
                return;
            }
        }
    };
    let started = std::thread::scope(|scope| {
        (0..workers)
            .filter(|k| std::thread::Builder::new().name(format!("sweep-{k}")).spawn_scoped(scope, work).is_ok())
            .count()
    });
    if started == 0 && !todo.is_empty() {
        return Err(ReportError::Failed(format!("cannot start {workers} worker threads")));
    }
    if let Some(e) = failure.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    if cancelled() {
        return Err(ReportError::Failed("the sweep was interrupted; run it again to resume".into()));
    }
    let table = finish(sweep, out)?;
    let n_points = sweep.spec.n_points();
    let failed = table.points.iter().filter(|p| p.status != "ok").count();
    Ok((LocalRun { n_points, computed: todo.len(), reused: n_points - todo.len(), failed }, table))
}
