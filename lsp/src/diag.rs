//! The front end's diagnostics as LSP diagnostics: the same places and messages as
//! `wingc check` (its `--json` form is built from the same items).

use crate::analysis::Analysis;
use lsp_types::{Diagnostic, DiagnosticRelatedInformation, DiagnosticSeverity, Location, Range, Uri};

/// The source name shown in editors.
pub const SOURCE: &str = "wingc";

/// Every diagnostic of an analysis. The message is `wingc check`'s headline; the
/// primary label and the notes (hints) follow on their own lines, and the other
/// labelled places are related information.
pub fn diagnostics(a: &Analysis, uri: &Uri) -> Vec<Diagnostic> {
    a.diagnostics
        .items
        .iter()
        .map(|d| {
            let range = d.labels.first().map_or(Range::default(), |(s, _)| a.index.range(&a.text, *s));
            let mut message = d.message.clone();
            for note in &d.notes {
                message.push('\n');
                message.push_str(note);
            }
            let related: Vec<DiagnosticRelatedInformation> = d
                .labels
                .iter()
                .skip(1)
                .map(|(s, label)| DiagnosticRelatedInformation {
                    location: Location { uri: uri.clone(), range: a.index.range(&a.text, *s) },
                    message: label.clone(),
                })
                .collect();
            Diagnostic {
                range,
                severity: Some(DiagnosticSeverity::ERROR),
                source: Some(SOURCE.to_string()),
                message,
                related_information: (!related.is_empty()).then_some(related),
                data: d.labels.first().map(|(_, label)| serde_json::json!({ "label": label })),
                ..Diagnostic::default()
            }
        })
        .collect()
}
