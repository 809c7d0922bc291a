//! `wingc lsp`: the language server over stdio (docs/editor.md).

use super::CliError;

/// Serves the language server protocol on stdin/stdout until the client exits.
pub fn run() -> Result<(), CliError> {
    wing_lsp::run_stdio().map_err(|e| CliError::Failed(e.to_string()))
}
