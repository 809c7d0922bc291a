//! Diagnostics with source spans, rendered with `codespan-reporting`.

use crate::model::Span;
use serde::Serialize;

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

    /// A diagnostic for a file that could not be taken: one that is not UTF-8 points at
    /// its first bad byte (in the text with the bad bytes replaced).
    pub fn read_error(file_name: &str, err: crate::source_file::ReadError) -> Self {
        use crate::source_file::ReadError;
        match err {
            ReadError::NotUtf8 { text, at } => {
                let end = text[at..].chars().next().map_or(at, |c| at + c.len_utf8());
                Diagnostics {
                    file_name: file_name.to_string(),
                    source: text,
                    items: vec![Diagnostic::new(
                        format!("`{file_name}` is not UTF-8 text"),
                        Span { start: at, end },
                        "this byte is not valid UTF-8",
                    )
                    .with_note("help: save the file as UTF-8")],
                }
            }
            other => Diagnostics {
                file_name: file_name.to_string(),
                source: String::new(),
                items: vec![Diagnostic {
                    message: format!("cannot read `{file_name}`: {other}"),
                    labels: vec![],
                    notes: vec![],
                }],
            },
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

/// A place in the source: 1-based line and column (the column counts characters, as the rendering does).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Location {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1, in characters.
    pub column: usize,
}

impl Location {
    /// The location of byte `offset` in `source` (clamped to the text, and to a character boundary).
    pub fn of(source: &str, offset: usize) -> Location {
        let mut offset = offset.min(source.len());
        while !source.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &source[..offset];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        Location { line: before.matches('\n').count() + 1, column: before[line_start..].chars().count() + 1 }
    }
}

/// One labelled place of a [`LocatedDiagnostic`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LocatedLabel {
    /// Where the place starts.
    pub start: Location,
    /// Where it ends (exclusive).
    pub end: Location,
    /// The label text.
    pub message: String,
    /// True for the main place (the first label), false for related places such as a declaration.
    pub primary: bool,
}

/// A diagnostic with line and column numbers, for machine-readable output (`wingc check --json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LocatedDiagnostic {
    /// The file name.
    pub file: String,
    /// Line of the primary label; `None` when the diagnostic has no place (an unreadable file).
    pub line: Option<usize>,
    /// Column of the primary label.
    pub column: Option<usize>,
    /// The headline.
    pub message: String,
    /// Every labelled place, the primary one first.
    pub labels: Vec<LocatedLabel>,
    /// The `help:` lines without their prefix, joined by newlines; `None` when there is none.
    pub hint: Option<String>,
    /// The other note lines.
    pub notes: Vec<String>,
}

impl Diagnostics {
    /// Every diagnostic with line and column numbers.
    pub fn located(&self) -> Vec<LocatedDiagnostic> {
        self.items
            .iter()
            .map(|d| {
                let labels: Vec<LocatedLabel> = d
                    .labels
                    .iter()
                    .enumerate()
                    .map(|(i, (span, message))| LocatedLabel {
                        start: Location::of(&self.source, span.start),
                        end: Location::of(&self.source, span.end.max(span.start)),
                        message: message.clone(),
                        primary: i == 0,
                    })
                    .collect();
                let hints: Vec<&str> = d.notes.iter().filter_map(|n| n.strip_prefix("help: ")).collect();
                LocatedDiagnostic {
                    file: self.file_name.clone(),
                    line: labels.first().map(|l| l.start.line),
                    column: labels.first().map(|l| l.start.column),
                    message: d.message.clone(),
                    labels,
                    hint: (!hints.is_empty()).then(|| hints.join("\n")),
                    notes: d.notes.iter().filter(|n| !n.starts_with("help: ")).cloned().collect(),
                }
            })
            .collect()
    }
}

impl std::fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(false))
    }
}

impl std::error::Error for Diagnostics {}
