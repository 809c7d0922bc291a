//! Loading a model from a path or from the models compiled into wingc.

use super::CliError;
use wing_compiler::{CompileError, SymbolicBilinear};
use wing_dsl::{Diagnostics, Model};
use wing_runtime::BilinearModel;

/// A loaded and compiled model with its source.
pub struct Loaded {
    /// Display name of the source (path or `<builtin>/name.wing`).
    pub file_name: String,
    /// The checked model.
    pub model: Model,
    /// The symbolic bilinear model.
    pub symbolic: SymbolicBilinear,
}

impl Loaded {
    /// The numeric bilinear model at the default parameters.
    pub fn bilinear(&self) -> Result<BilinearModel, CliError> {
        self.symbolic.evaluate(&self.symbolic.default_params()).map_err(|e| CliError::Failed(e.to_string()))
    }
}

/// Reads `spec` (a path, or a compiled-in model name), then parses, checks and compiles it.
pub fn load(spec: &str, color: bool) -> Result<Loaded, CliError> {
    let path = std::path::Path::new(spec);
    let (file_name, text) = if path.exists() {
        match std::fs::read_to_string(path) {
            Ok(t) => (spec.to_string(), t),
            Err(e) => return Err(CliError::Failed(format!("cannot read `{spec}`: {e}"))),
        }
    } else if let Some(src) = builtin_source(spec) {
        (format!("<builtin>/{spec}.wing"), src.to_string())
    } else {
        let hint = if spec.ends_with(".wing") {
            String::new()
        } else {
            format!("\n  hint: built-in models are: {}", builtin_names().join(", "))
        };
        return Err(CliError::Failed(format!("no such file or built-in model: `{spec}`{hint}")));
    };
    let model = wing_dsl::compile_source(&file_name, &text).map_err(|d| CliError::Model(d.render(color)))?;
    let symbolic = match wing_compiler::compile(&model) {
        Ok(s) => s,
        Err(CompileError::Lattice(items)) => {
            return Err(CliError::Model(Diagnostics::from_items(&file_name, &text, items).render(color)))
        }
        Err(e) => return Err(CliError::Failed(e.to_string())),
    };
    Ok(Loaded { file_name, model, symbolic })
}

/// The names of the models compiled into wingc.
pub fn builtin_names() -> Vec<&'static str> {
    wing_models::names().to_vec()
}

fn builtin_source(name: &str) -> Option<&'static str> {
    wing_models::source(name)
}
