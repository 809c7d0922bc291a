//! Errors of the report crate: what a caller (the command line) needs to tell a bad request
//! from a failed computation.

use crate::output::OutputError;
use std::fmt;

/// Why a study, a gait output or a simulation run failed.
#[derive(Debug)]
pub enum ReportError {
    /// The request is inconsistent (a negative amplitude scale, zero periods, ...): the
    /// caller's input is at fault, not the computation.
    Invalid(String),
    /// A computation failed or has no answer (infeasible gait, diverged simulation, ...).
    Failed(String),
    /// Writing a result file or a figure failed.
    Output(OutputError),
}

impl fmt::Display for ReportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReportError::Invalid(m) | ReportError::Failed(m) => write!(f, "{m}"),
            ReportError::Output(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ReportError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ReportError::Output(e) => Some(e),
            _ => None,
        }
    }
}

impl From<OutputError> for ReportError {
    fn from(e: OutputError) -> Self {
        ReportError::Output(e)
    }
}

impl From<wing_runtime::gait::GaitError> for ReportError {
    fn from(e: wing_runtime::gait::GaitError) -> Self {
        ReportError::Failed(e.to_string())
    }
}

/// A closure that turns any displayable error into [`ReportError::Failed`] prefixed by `what`.
pub(crate) fn failed<E: fmt::Display>(what: &str) -> impl Fn(E) -> ReportError + '_ {
    move |e| ReportError::Failed(format!("{what}: {e}"))
}
