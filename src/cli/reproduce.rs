//! `wingc reproduce [--out DIR]`: the paper's study, computed and written by
//! [`wing_report::reproduce`] (docs/reproduce.md).

use super::CliError;
use std::io::IsTerminal;
use std::path::Path;

/// Runs the study into `out`, with a progress bar for its search on a terminal; `deep` adds
/// the mesh convergence study.
pub fn run(out: &Path, deep: bool) -> Result<(), CliError> {
    Ok(wing_report::reproduce::run(out, std::io::stdout().is_terminal(), deep)?)
}
