//! The Rust back end: one module per model (see docs/generated-code.md).
//!
//! The module has no inner attributes, so it can be `include!`d inside a
//! `pub mod name { ... }` (as `wing-models` does) or used as a file module.

pub mod keywords;
mod writer;

use super::{DataLayout, Options};
use crate::ir::SymbolicBilinear;

/// A module and, for a large model, the data file its constant arrays live in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RustOutput {
    /// The module's source text.
    pub code: String,
    /// The data file's name (as the module's `include_bytes!` names it, relative to the
    /// module's own file) and bytes; `None` when everything is in the code.
    pub data: Option<(String, Vec<u8>)>,
}

/// The Rust module of a model, with default [`Options`], everything in the code.
pub fn emit(s: &SymbolicBilinear) -> String {
    emit_with(s, &Options::default())
}

/// The Rust module of a model, everything in the code whatever `options.data` says (use
/// [`emit_files`] to let a large model's constants go into a data file).
pub fn emit_with(s: &SymbolicBilinear, options: &Options) -> String {
    let inline = Options { data: DataLayout::Inline, ..options.clone() };
    writer::write(s, &inline, "").code
}

/// The Rust module of a model and, if `options.data` calls for one, its data file, to be
/// written beside the module as `data_file` (a file name, no folders).
pub fn emit_files(s: &SymbolicBilinear, options: &Options, data_file: &str) -> RustOutput {
    let w = writer::write(s, options, data_file);
    RustOutput { code: w.code, data: w.data.map(|bytes| (data_file.to_string(), bytes)) }
}

/// The data file name of the module written as `module_file` (`triangular.rs` ->
/// `triangular.rs.data`; a name of the module's own, so two modules in one folder never
/// share one).
pub fn data_file_name(module_file: &str) -> String {
    format!("{module_file}.data")
}
