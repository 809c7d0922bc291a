//! The C back end: one header-only C99 file per model (see docs/generated-code.md).

mod gait_table;
pub mod keywords;
mod schedule;
mod writer;

pub use gait_table::{gait_table, GaitTable};
pub use schedule::{schedule_file_name, schedule_header, ScheduleTable};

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
