//! The Rust back end: one module per model (see docs/generated-code.md).
//!
//! The module has no inner attributes, so it can be `include!`d inside a
//! `pub mod name { ... }` (as `wing-models` does) or used as a file module.

pub mod keywords;
mod writer;

use super::Options;
use crate::ir::SymbolicBilinear;

/// The Rust module of a model, with default [`Options`].
pub fn emit(s: &SymbolicBilinear) -> String {
    emit_with(s, &Options::default())
}

/// The Rust module of a model.
pub fn emit_with(s: &SymbolicBilinear, options: &Options) -> String {
    writer::write(s, options)
}
