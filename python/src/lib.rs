//! `wingc._native`, the compiled half of the `wingc` Python package (docs/python.md): a
//! model loaded from a path or a built-in name, its matrices as compressed columns, and the
//! gait, mode and simulation solvers off the GIL. The Python half (`wingc/`) turns the
//! results into numpy arrays, scipy sparse matrices and result objects.

mod errors;
mod interrupt;
mod model;
mod sweep;

use pyo3::prelude::*;

/// The names of the models compiled into wingc.
#[pyfunction]
fn builtin_names() -> Vec<&'static str> {
    wing_report::load::builtin_names()
}

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::NativeModel>()?;
    m.add_function(wrap_pyfunction!(model::load, m)?)?;
    m.add_function(wrap_pyfunction!(model::load_text, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_names, m)?)?;
    m.add_class::<sweep::NativeSweep>()?;
    m.add_function(wrap_pyfunction!(sweep::sweep_from_file, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_from_parts, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
