//! The C back end: one header-only C99 file per model (see docs/generated-code.md).

pub mod keywords;
mod writer;

use super::Options;
use crate::ir::SymbolicBilinear;

/// The C header of a model, with default [`Options`].
pub fn emit(s: &SymbolicBilinear) -> String {
    emit_with(s, &Options::default())
}

/// The C header of a model.
pub fn emit_with(s: &SymbolicBilinear, options: &Options) -> String {
    writer::write(s, options)
}
