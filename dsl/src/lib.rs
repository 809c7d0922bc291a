//! The `.wing` model-description language.
//!
//! Text flows one way: [`parse`] (pest grammar) -> [`ast`] with source spans ->
//! [`resolve`] (names, parameter cycles, units) -> [`eval`] -> the checked
//! [`model::Model`] that the compiler consumes. Every stage reports into
//! [`diagnostics::Diagnostics`], which renders like rustc (file:line:column, the
//! source line, a caret, a hint).
//!
//! ```
//! let src = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../models/triangular.wing")).unwrap();
//! let model = wing_dsl::compile_source("triangular.wing", &src).unwrap();
//! assert_eq!(model.wings.len(), 2);
//! ```

pub mod diagnostics;
pub mod model;

pub use diagnostics::{Diagnostic, Diagnostics};
pub use model::Model;

/// Parses, resolves, unit-checks and evaluates a `.wing` source text.
///
/// `file_name` is used only in diagnostics. Never panics, on any input.
pub fn compile_source(file_name: &str, source: &str) -> Result<Model, Diagnostics> {
    let _ = (file_name, source);
    todo!("front end")
}

/// Reads and compiles a `.wing` file; an unreadable file is a diagnostic too.
pub fn compile_file(path: &std::path::Path) -> Result<Model, Diagnostics> {
    let name = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(text) => compile_source(&name, &text),
        Err(err) => Err(Diagnostics::io_error(&name, &err)),
    }
}
