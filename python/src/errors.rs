//! Rust errors as the package's Python exceptions (defined in `wingc/_errors.py`, so they
//! carry attributes): `ModelError` for a model that cannot be loaded (the rendered
//! diagnostics and their places), `SolveError` for a computation without an answer,
//! `ValueError` for bad arguments.

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use wing_report::load::LoadError;
use wing_report::ReportError;

/// An instance of `wingc._errors.NAME` built from `args`, or a RuntimeError if the Python
/// half of the package is missing.
fn package_error<'py, A>(py: Python<'py>, name: &str, args: A) -> PyErr
where
    A: pyo3::call::PyCallArgs<'py>,
{
    let made = py.import("wingc._errors").and_then(|m| m.getattr(name)).and_then(|cls| cls.call1(args));
    match made {
        Ok(obj) => PyErr::from_value(obj),
        Err(e) => PyRuntimeError::new_err(format!("wingc: cannot raise {name}: {e}")),
    }
}

/// `wingc.ModelError(message, rendered, diagnostics_json, spans)`.
pub fn load_error(py: Python<'_>, e: LoadError) -> PyErr {
    match e {
        LoadError::Model(d) => {
            let located = serde_json::to_string(&d.located()).unwrap_or_else(|_| "[]".into());
            let spans: Vec<(usize, usize)> =
                d.items.iter().flat_map(|i| i.labels.iter().map(|(s, _)| (s.start, s.end))).collect();
            let message = d.items.first().map(|i| i.message.clone()).unwrap_or_default();
            package_error(py, "ModelError", (message, d.render(false), located, spans, d.file_name.clone()))
        }
        LoadError::Source(m) => package_error(
            py,
            "ModelError",
            (m.clone(), m, "[]".to_string(), Vec::<(usize, usize)>::new(), String::new()),
        ),
        LoadError::Invalid(m) => PyValueError::new_err(keyword_names(&m)),
        LoadError::Failed(m) => package_error(py, "SolveError", (keyword_names(&m),)),
    }
}

/// `message` with the command line's flags named as this package's keyword arguments:
/// `--steps-per-period` becomes `steps_per_period`, `--record-every 3` becomes
/// `record_every=3`. The solvers' checks are shared with the command line, whose flags
/// have the same names as the keywords. A flag inside a quoted `wingc` command (up to the
/// next `)` or backtick) stays a flag.
fn keyword_names(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(at) = rest.find("--") {
        let after = &rest[at + 2..];
        let len = after.find(|c: char| !(c.is_ascii_lowercase() || c == '-')).unwrap_or(after.len());
        let flag = after[..len].trim_end_matches('-');
        // `--` not starting a flag (inside a word, or not before a letter) stays as it is
        let starts_flag = rest[..at].chars().next_back().is_none_or(|c| !c.is_alphanumeric());
        let done = &message[..message.len() - rest.len() + at];
        let in_command = done.rfind("wingc ").is_some_and(|w| !done[w..].contains([')', '`']));
        if flag.is_empty() || !starts_flag || in_command || !flag.starts_with(|c: char| c.is_ascii_lowercase()) {
            out.push_str(&rest[..at + 2]);
            rest = after;
            continue;
        }
        out.push_str(&rest[..at]);
        out.push_str(&flag.replace('-', "_"));
        rest = &after[flag.len()..];
        // a flag followed by its number is a keyword argument with its value
        if let Some(value) = rest.strip_prefix(' ') {
            if value.starts_with(|c: char| c.is_ascii_digit()) {
                out.push('=');
                rest = value;
            }
        }
    }
    out.push_str(rest);
    out
}

/// `ValueError` for a bad request, `wingc.SolveError` for a failed computation.
pub fn report_error(py: Python<'_>, e: ReportError) -> PyErr {
    match e {
        ReportError::Invalid(m) => PyValueError::new_err(keyword_names(&m)),
        ReportError::Failed(m) => package_error(py, "SolveError", (keyword_names(&m),)),
        ReportError::Output(o) => PyOSError::new_err(o.to_string()),
    }
}
