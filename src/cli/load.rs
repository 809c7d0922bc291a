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

/// Why the text of a model could not be had.
pub enum SourceError {
    /// The path exists but cannot be read.
    Unreadable(std::io::Error),
    /// Neither a file nor a compiled-in model of that name.
    Unknown,
}

/// The display name and text of `spec`: a path, or the name of a compiled-in model.
pub fn read_source(spec: &str) -> Result<(String, String), SourceError> {
    let path = std::path::Path::new(spec);
    if path.exists() {
        std::fs::read_to_string(path).map(|t| (spec.to_string(), t)).map_err(SourceError::Unreadable)
    } else if let Some(src) = builtin_source(spec) {
        Ok((format!("<builtin>/{spec}.wing"), src.to_string()))
    } else {
        Err(SourceError::Unknown)
    }
}

/// Parses, checks and compiles a model's text; every failure as diagnostics.
pub fn compile_text(file_name: String, text: &str) -> Result<Loaded, Diagnostics> {
    let model = wing_dsl::compile_source(&file_name, text)?;
    match wing_compiler::compile(&model) {
        Ok(symbolic) => Ok(Loaded { file_name, model, symbolic }),
        Err(CompileError::Lattice(items)) => Err(Diagnostics::from_items(&file_name, text, items)),
        Err(e) => Err(Diagnostics::from_items(
            &file_name,
            text,
            vec![wing_dsl::Diagnostic { message: e.to_string(), labels: vec![], notes: vec![] }],
        )),
    }
}

/// Reads `spec` (a path, or a compiled-in model name), then parses, checks and compiles it.
pub fn load(spec: &str, color: bool) -> Result<Loaded, CliError> {
    let (file_name, text) = read_source(spec).map_err(|e| match e {
        SourceError::Unreadable(e) => CliError::Failed(format!("cannot read `{spec}`: {e}")),
        SourceError::Unknown => {
            let hint = if spec.ends_with(".wing") {
                String::new()
            } else {
                format!("\n  hint: built-in models are: {}", builtin_names().join(", "))
            };
            CliError::Failed(format!("no such file or built-in model: `{spec}`{hint}"))
        }
    })?;
    compile_text(file_name, &text).map_err(|d| CliError::Model(d.render(color)))
}

/// The names of the models compiled into wingc.
pub fn builtin_names() -> Vec<&'static str> {
    wing_models::names().to_vec()
}

fn builtin_source(name: &str) -> Option<&'static str> {
    wing_models::source(name)
}
