//! A gait's result directory and its screen summary, shared by `wingc gait` and
//! `wingc reproduce`: the Theorem 1 solve with its branch choice ([`solve`]), the data files
//! ([`files`], docs/gait-json.md), the C table ([`c_table`]), the figures ([`figures`]) and
//! the text summary ([`summary`]).

pub mod c_table;
pub mod figures;
pub mod files;
pub mod solve;
pub mod summary;

pub use files::{annotated_json, with_limits, write_outputs, Annotations};
pub use solve::{
    scaled_basic, solve_basic, solve_optimal, solve_optimal_cancellable, SolveOptions, Target, DEFAULT_SEARCH_GRID,
    MAX_SEARCH_GRID, MIN_SEARCH_GRID,
};
pub use summary::summary_table;

use crate::error::ReportError;
use crate::output::OutputDir;
use std::path::{Path, PathBuf};
use wing_compiler::emit::Real;
use wing_runtime::gait::{GaitResult, GaitSystem};

/// `basic` or `optimal`: the one place that turns the gait's kind into text.
pub fn kind_label(r: &GaitResult) -> String {
    r.kind.to_string()
}

/// Writes DIR/gait.json, its arrays (gait_table.h in precision `real`) and the figures that
/// fit the gait (contours, snapshots, body angles, and the gamma curve of a search). Returns
/// the files written.
pub fn write_gait_dir(
    dir: &Path,
    r: &GaitResult,
    sys: &GaitSystem,
    params: &[(String, f64)],
    real: Real,
) -> Result<Vec<PathBuf>, ReportError> {
    write_gait_dir_annotated(dir, r, sys, params, real, &Annotations::new())
}

/// [`write_gait_dir`] with `extra` added at the top level of gait.json.
pub fn write_gait_dir_annotated(
    dir: &Path,
    r: &GaitResult,
    sys: &GaitSystem,
    params: &[(String, f64)],
    real: Real,
    extra: &Annotations,
) -> Result<Vec<PathBuf>, ReportError> {
    let mut out = OutputDir::create(dir)?;
    // the manifest last: a run that fails before it leaves no gait.json, and what it wrote
    // goes too, so the directory holds one whole result or none
    files::begin(&out)?;
    let written = (|| {
        files::write_arrays(&mut out, r, sys, params, real)?;
        figures::write_figures(&mut out, r, sys)?;
        files::finish(&mut out, r, sys, extra)
    })();
    if let Err(e) = written {
        out.remove_written();
        return Err(e);
    }
    Ok(out.files().to_vec())
}
