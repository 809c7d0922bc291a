//! The C back end: one header-only C99 file per model (see docs/generated-code.md).

mod gait_table;
pub mod keywords;
mod writer;

pub use gait_table::{gait_table, GaitTable};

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
