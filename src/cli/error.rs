//! Errors of the command line and their exit codes.

/// Why a command failed.
#[derive(Debug)]
pub enum CliError {
    /// The model has errors: rendered diagnostics.
    Model(String),
    /// A computation or output step failed.
    Failed(String),
    /// The arguments are inconsistent (exit status 2, like clap's usage errors).
    Usage(String),
}

impl CliError {
    /// Prints the error to stderr.
    pub fn report(&self) {
        match self {
            CliError::Model(text) => eprint!("{text}"),
            CliError::Failed(msg) => eprintln!("error: {msg}"),
            CliError::Usage(msg) => eprintln!("error: {msg}\n\nFor more information, try '--help'."),
        }
    }

    /// The process exit status.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Model(_) | CliError::Failed(_) => 1,
            CliError::Usage(_) => 2,
        }
    }
}

impl From<wing_report::output::OutputError> for CliError {
    fn from(e: wing_report::output::OutputError) -> Self {
        CliError::Failed(e.to_string())
    }
}

impl From<wing_report::ReportError> for CliError {
    fn from(e: wing_report::ReportError) -> Self {
        match e {
            wing_report::ReportError::Invalid(m) => CliError::Usage(m),
            other => CliError::Failed(other.to_string()),
        }
    }
}
