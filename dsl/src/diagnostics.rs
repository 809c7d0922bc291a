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

    /// Most diagnostics kept from one run; the rest are summarized in one line.
    pub const MAX_ITEMS: usize = 50;

    /// Collects diagnostics for a source: sorted by position (stable), at most [`Self::MAX_ITEMS`].
    pub fn from_items(file_name: &str, source: &str, mut items: Vec<Diagnostic>) -> Self {
        items.sort_by_key(|d| d.labels.first().map_or(0, |(s, _)| s.start));
        if items.len() > Self::MAX_ITEMS {
            let dropped = items.len() - Self::MAX_ITEMS;
            items.truncate(Self::MAX_ITEMS);
            items.push(Diagnostic {
                message: format!("{dropped} more errors not shown"),
                labels: vec![],
                notes: vec![],
            });
        }
        Diagnostics { file_name: file_name.to_string(), source: source.to_string(), items }
    }

    /// Renders every diagnostic like rustc does; `color` adds ANSI colours.
    pub fn render(&self, color: bool) -> String {
        use codespan_reporting::diagnostic::{Diagnostic as CsDiag, Label};
        use codespan_reporting::files::SimpleFile;
        use codespan_reporting::term::{self, termcolor::Ansi};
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
                term::emit_to_write_style(&mut Ansi::new(&mut out), &config, &file, &diag)
            } else {
                term::emit_to_io_write(&mut out, &config, &file, &diag)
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
