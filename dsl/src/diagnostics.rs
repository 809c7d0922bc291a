//! Diagnostics with source spans, rendered with `codespan-reporting`.

use crate::model::Span;

/// One error (or warning) with labelled places in the source and optional notes.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// The headline, e.g. "unknown parameter `rhoo`".
    pub message: String,
    /// Places in the source, the first one primary, each with a short label.
    pub labels: Vec<(Span, String)>,
    /// Extra lines: hints ("help: did you mean `rho`?") and notes.
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// A diagnostic with a primary label.
    pub fn new(message: impl Into<String>, span: Span, label: impl Into<String>) -> Self {
        Diagnostic { message: message.into(), labels: vec![(span, label.into())], notes: Vec::new() }
    }

    /// Adds a note or hint line.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }
}

/// All diagnostics of one run, with the source they point into.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostics {
    /// The file name shown in `file:line:column`.
    pub file_name: String,
    /// The source text the spans index.
    pub source: String,
    /// The diagnostics, in source order.
    pub items: Vec<Diagnostic>,
}

impl Diagnostics {
    /// A diagnostic for a file that could not be read.
    pub fn io_error(file_name: &str, err: &std::io::Error) -> Self {
        Diagnostics {
            file_name: file_name.to_string(),
            source: String::new(),
            items: vec![Diagnostic {
                message: format!("cannot read `{file_name}`: {err}"),
                labels: vec![],
                notes: vec![],
            }],
        }
    }

    /// Renders every diagnostic like rustc does; `color` adds ANSI colours.
    pub fn render(&self, color: bool) -> String {
        use codespan_reporting::diagnostic::{Diagnostic as CsDiag, Label};
        use codespan_reporting::files::SimpleFile;
        use codespan_reporting::term::{
            self,
            termcolor::{Ansi, NoColor},
        };
        let file = SimpleFile::new(self.file_name.as_str(), self.source.as_str());
        let config = term::Config::default();
        let mut out: Vec<u8> = Vec::new();
        for item in &self.items {
            let labels = item
                .labels
                .iter()
                .enumerate()
                .map(|(i, (span, text))| {
                    let end = span.end.min(self.source.len()).max(span.start.min(self.source.len()));
                    let start = span.start.min(end);
                    let label = if i == 0 { Label::primary((), start..end) } else { Label::secondary((), start..end) };
                    label.with_message(text.clone())
                })
                .collect();
            let diag =
                CsDiag::error().with_message(item.message.clone()).with_labels(labels).with_notes(item.notes.clone());
            let result = if color {
                term::emit(&mut Ansi::new(&mut out), &config, &file, &diag)
            } else {
                term::emit(&mut NoColor::new(&mut out), &config, &file, &diag)
            };
            if result.is_err() {
                out.extend_from_slice(format!("error: {}\n", item.message).as_bytes());
            }
        }
        String::from_utf8_lossy(&out).into_owned()
    }
}

impl std::fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(false))
    }
}

impl std::error::Error for Diagnostics {}
