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

use super::{DataLayout, Options};
use crate::ir::SymbolicBilinear;

/// A header and, for a large model, the data file its constant arrays live in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct COutput {
    /// The header's text.
    pub code: String,
    /// The data file's name (as the header's comments name it) and bytes; `None` when
    /// everything is in the header.
    pub data: Option<(String, Vec<u8>)>,
}

/// The C header of a model, with default [`Options`], everything in the header.
pub fn emit(s: &SymbolicBilinear) -> String {
    emit_with(s, &Options::default())
}

/// The C header of a model, everything in the header whatever `options.data` says (use
/// [`emit_files`] to let a large model's constants go into a data file).
pub fn emit_with(s: &SymbolicBilinear, options: &Options) -> String {
    let inline = Options { data: DataLayout::Inline, ..options.clone() };
    writer::write(s, &inline, "").code
}

/// The C header of a model and, if `options.data` calls for one, its data file, to be
/// written beside the header as `data_file` (docs/generated-code.md#data-files).
pub fn emit_files(s: &SymbolicBilinear, options: &Options, data_file: &str) -> COutput {
    let w = writer::write(s, options, data_file);
    COutput { code: w.code, data: w.data.map(|bytes| (data_file.to_string(), bytes)) }
}

/// The data file name of the header written as `header_file` (`triangular.h` ->
/// `triangular.h.data`).
pub fn data_file_name(header_file: &str) -> String {
    format!("{header_file}.data")
}
