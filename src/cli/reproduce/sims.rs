//! The time-simulation check of the study (issue 6).
//!
//! `wing_runtime::simulate` is not exported by this build of the runtime yet, so no
//! simulation is run: the report says so and judges claim 7.4b as "cannot be judged".

use super::figures::SimRow;
use super::{FigureRef, OptimalSummary};
use crate::cli::CliError;
use wing_runtime::gait::GaitResult;
use wing_runtime::output::OutputDir;
use wing_runtime::BilinearModel;

/// Simulation rows, figures and rerun commands (none while the simulator is unavailable).
#[allow(clippy::type_complexity)]
pub fn simulations(
    _dir: &mut OutputDir,
    _model: &BilinearModel,
    _optimal: &[(OptimalSummary, GaitResult)],
    _kset: &str,
) -> Result<(Vec<SimRow>, Vec<FigureRef>, Vec<(String, String)>), CliError> {
    Ok((Vec::new(), Vec::new(), Vec::new()))
}
