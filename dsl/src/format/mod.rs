//! The canonical layout of `.wing` source (`wingc fmt`).
//!
//! [`format_source`] parses the text with the language's own grammar, rebuilds
//! the parse tree with every token and comment ([`tree`]), and prints it in one
//! layout ([`print`]): one statement per line, blocks indented by two spaces,
//! canonical spaces between tokens, lists on one line when they fit in
//! [`MAX_WIDTH`] columns and hold no comment (else one element per line with a
//! trailing comma), at most one blank line kept between statements, and the
//! trailing comments of consecutive lines aligned ([`align`]).
//!
//! Formatting never changes what a file means: before it returns, the result is
//! parsed again and must have the same rules, names, numbers and comments in the
//! same order, or the call fails and nothing is written.

mod align;
mod print;
#[cfg(test)]
mod tests;
mod tree;

use crate::diagnostics::{Diagnostic, Diagnostics};
pub use print::MAX_WIDTH;

/// Why a source could not be formatted.
#[derive(Clone, Debug)]
pub enum FormatError {
    /// The source does not parse; the front end's syntax errors.
    Syntax(Diagnostics),
    /// The layout would have changed the file's meaning (a formatter bug); nothing was changed.
    Unsafe(String),
}

impl std::fmt::Display for FormatError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FormatError::Syntax(d) => write!(f, "{d}"),
            FormatError::Unsafe(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for FormatError {}

/// The canonical layout of `source`; `file_name` is used only in diagnostics.
///
/// Never panics; a file with syntax errors gets them back as [`FormatError::Syntax`].
pub fn format_source(file_name: &str, source: &str) -> Result<String, FormatError> {
    let syntax = |d: Vec<Diagnostic>| FormatError::Syntax(Diagnostics::from_items(file_name, source, d));
    let tree = tree::build(source).map_err(|e| syntax(e.0))?;
    let text = align::trailing_comments(&print::Printer::file(&tree));
    let again = tree::build(&text).map_err(|_| {
        FormatError::Unsafe(format!("{file_name}: the formatted text would not parse; the file is left unchanged"))
    })?;
    if tree::meaning(&again) != tree::meaning(&tree) {
        return Err(FormatError::Unsafe(format!(
            "{file_name}: formatting would change the file's meaning; the file is left unchanged"
        )));
    }
    Ok(text)
}
