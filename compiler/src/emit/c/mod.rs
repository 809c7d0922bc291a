//! The C back end: one header-only C99 file per model (see docs/generated-code.md).

mod gait_table;
pub mod keywords;
mod plant;
mod schedule;
mod state_space;
mod writer;

pub(crate) use gait_table::{c_safe, element};
pub use gait_table::{gait_table, GaitTable};
pub use plant::{plant_file_name, plant_header, PLANT_MAX_ITERATIONS, PLANT_TOL_DOUBLE, PLANT_TOL_FLOAT};
pub use schedule::{schedule_file_name, schedule_header, ScheduleTable};
pub use state_space::{state_space_file_name, state_space_header, OutputGroup, StateSpaceTable};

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
