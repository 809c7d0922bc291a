//! The language server of `.wing` files (`wingc lsp`), over stdio on `lsp-server`.
//!
//! It reports the same diagnostics as `wingc check` (the same front end and lattice
//! check, the same spans and messages), and offers hover (a parameter's value and
//! unit, a wing's masses, joints and actuators, what a field means, from the language
//! reference), go to definition and references of parameters, completion (keywords,
//! fields, parameters, functions, words, units), document symbols, rename of a
//! parameter, and formatting (`wing_dsl::format`). See docs/editor.md.

pub mod analysis;
pub mod complete;
pub mod diag;
pub mod docs;
pub mod hover;
pub mod lines;
pub mod navigate;
pub mod server;

pub use server::{capabilities, serve, ServerError};

/// Runs the server on standard input and output until the client says `exit`.
pub fn run_stdio() -> Result<(), ServerError> {
    let (conn, io) = lsp_server::Connection::stdio();
    let served = serve(&conn);
    // the writer sends what is queued (an `exit` without `shutdown` still ends cleanly)
    drop(conn);
    let joined = io.join().map_err(|e| ServerError::Protocol(e.to_string()));
    served.and(joined)
}
