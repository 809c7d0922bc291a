//! Loading a model from a path or from the models compiled into wingc
//! ([`wing_report::load`], shared with the Python package and sweeps).

use super::CliError;
use wing_report::load::LoadError;
pub use wing_report::load::{compile_text, read_source, Loaded, SourceError};
use wing_runtime::BilinearModel;

/// The numeric bilinear model of `loaded` at the default parameters.
pub fn bilinear_of(loaded: &Loaded) -> Result<BilinearModel, CliError> {
    loaded.symbolic.evaluate(&loaded.symbolic.default_params()).map_err(|e| CliError::Failed(e.to_string()))
}

/// A load failure as the command line reports it (diagnostics rendered in `color`).
pub fn cli_error(e: LoadError, color: bool) -> CliError {
    match e {
        LoadError::Model(d) => CliError::Model(d.render(color)),
        LoadError::Invalid(m) => CliError::Usage(m),
        LoadError::Source(m) | LoadError::Failed(m) => CliError::Failed(m),
    }
}

/// Reads `spec` (a path, or a compiled-in model name), then parses, checks and compiles it.
pub fn load(spec: &str, color: bool) -> Result<Loaded, CliError> {
    wing_report::load::load(spec, &[]).map_err(|e| cli_error(e, color))
}
