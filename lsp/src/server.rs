//! The main loop: documents, requests answered one at a time (each under
//! `catch_unwind`, so a bug answers with an error instead of ending the server), and
//! diagnostics published once no message has come for [`QUIET`], so a burst of edits is
//! analysed once.

use crate::analysis::Analysis;
use crate::{complete, diag, hover, navigate};
use lsp_server::{Connection, ErrorCode, Message, Notification, Request, Response};
use lsp_types::notification::{self as notif, Notification as _};
use lsp_types::request::{self as req, Request as _};
use lsp_types::*;
use serde_json::Value;
use std::collections::HashMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How long the server waits after an edit for another before it analyses and publishes:
/// the edits of a burst (typing, a paste replayed, an undo run) come closer. Requests in
/// between are answered and do not extend the wait. (lsp-server's channel has no
/// capacity, so "is a message waiting" cannot be asked.)
pub const QUIET: Duration = Duration::from_millis(50);

/// The longest diagnostics wait under a stream of edits that never pauses for [`QUIET`].
pub const MAX_DELAY: Duration = Duration::from_millis(500);

/// Why the server stopped without a clean shutdown.
#[derive(Debug)]
pub enum ServerError {
    /// The protocol was broken (initialization or shutdown out of order, a closed channel).
    Protocol(String),
    /// The client sent `exit` without `shutdown` first (the protocol's exit code 1).
    ExitWithoutShutdown,
}

impl std::fmt::Display for ServerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ServerError::Protocol(m) => write!(f, "language server protocol error: {m}"),
            ServerError::ExitWithoutShutdown => write!(f, "the client sent `exit` without `shutdown`"),
        }
    }
}

impl std::error::Error for ServerError {}

fn protocol(e: impl std::fmt::Display) -> ServerError {
    ServerError::Protocol(e.to_string())
}

/// What the server can do.
pub fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        text_document_sync: Some(TextDocumentSyncCapability::Kind(TextDocumentSyncKind::FULL)),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        definition_provider: Some(OneOf::Left(true)),
        references_provider: Some(OneOf::Left(true)),
        completion_provider: Some(CompletionOptions {
            trigger_characters: Some(vec!["[".into(), "=".into(), "*".into(), "/".into()]),
            ..CompletionOptions::default()
        }),
        document_symbol_provider: Some(OneOf::Left(true)),
        rename_provider: Some(OneOf::Left(true)),
        document_formatting_provider: Some(OneOf::Left(true)),
        ..ServerCapabilities::default()
    }
}

/// One open document.
struct Document {
    uri: Uri,
    version: i32,
    text: String,
    /// `None` after an edit, until it is analysed again.
    analysis: Option<Arc<Analysis>>,
    /// The diagnostics of this version are not published yet.
    unpublished: bool,
}

/// The open documents.
#[derive(Default)]
struct Server {
    docs: HashMap<String, Document>,
}

/// Runs the server on a connection until `shutdown` and `exit`.
pub fn serve(conn: &Connection) -> Result<(), ServerError> {
    let caps = serde_json::to_value(capabilities()).map_err(protocol)?;
    conn.initialize(caps).map_err(protocol)?;
    let mut server = Server::default();
    let mut next: Option<Message> = None;
    // the first and the last edit not yet published
    let mut edits: Option<(Instant, Instant)> = None;
    loop {
        let msg = match next.take() {
            Some(m) => m,
            None => match conn.receiver.recv() {
                Ok(m) => m,
                // stdin closed: the client is gone
                Err(_) => return Ok(()),
            },
        };
        match msg {
            Message::Request(r) => {
                if conn.handle_shutdown(&r).map_err(protocol)? {
                    return Ok(());
                }
                let resp = server.request(r);
                conn.sender.send(resp.into()).map_err(protocol)?;
            }
            Message::Notification(n) if n.method == notif::Exit::METHOD => {
                return Err(ServerError::ExitWithoutShutdown);
            }
            Message::Notification(n) => {
                let edit =
                    n.method == notif::DidOpenTextDocument::METHOD || n.method == notif::DidChangeTextDocument::METHOD;
                for out in server.notification(n) {
                    conn.sender.send(out.into()).map_err(protocol)?;
                }
                if edit {
                    let now = Instant::now();
                    edits = Some((edits.map_or(now, |(first, _)| first), now));
                }
            }
            Message::Response(_) => {}
        }
        if !server.docs.values().any(|d| d.unpublished) {
            edits = None;
            continue;
        }
        let (first, last) = edits.unwrap_or_else(|| (Instant::now(), Instant::now()));
        let due = (last + QUIET).min(first + MAX_DELAY);
        let wait = due.saturating_duration_since(Instant::now());
        // a message before the time is handled first: an edit replaces the text unanalysed,
        // a request is answered from the newest text
        let timed_out = if wait.is_zero() {
            true
        } else {
            match conn.receiver.recv_timeout(wait) {
                Ok(m) => {
                    next = Some(m);
                    false
                }
                Err(e) if e.is_timeout() => true,
                Err(_) => return Ok(()),
            }
        };
        if timed_out {
            for n in server.publish_stale() {
                conn.sender.send(n.into()).map_err(protocol)?;
            }
            edits = None;
        }
    }
}

/// Analyses a text; a panic (a bug) becomes one diagnostic instead of ending the server.
fn analyse(uri: &Uri, text: &str) -> Arc<Analysis> {
    let name = uri.path().as_str().rsplit('/').next().unwrap_or("model.wing").to_string();
    let owned = text.to_string();
    match catch_unwind(AssertUnwindSafe(|| Analysis::new(&name, owned))) {
        Ok(a) => Arc::new(a),
        Err(_) => Arc::new(Analysis::failed(&name, text.to_string())),
    }
}

impl Server {
    /// Handles a notification; returns what to send at once (the empty diagnostics of a
    /// closed document).
    fn notification(&mut self, n: Notification) -> Vec<Notification> {
        // A malformed notification has no one to answer; it is dropped.
        catch_unwind(AssertUnwindSafe(|| self.notification_inner(n))).unwrap_or_default()
    }

    fn notification_inner(&mut self, n: Notification) -> Vec<Notification> {
        match n.method.as_str() {
            notif::DidOpenTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidOpenTextDocumentParams>(n.params) {
                    let d = p.text_document;
                    self.docs.insert(
                        d.uri.as_str().to_string(),
                        Document { uri: d.uri, version: d.version, text: d.text, analysis: None, unpublished: true },
                    );
                }
            }
            notif::DidChangeTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidChangeTextDocumentParams>(n.params) {
                    if let Some(doc) = self.docs.get_mut(p.text_document.uri.as_str()) {
                        for change in p.content_changes {
                            apply_change(&mut doc.text, change);
                        }
                        doc.version = p.text_document.version;
                        doc.analysis = None;
                        doc.unpublished = true;
                    }
                }
            }
            notif::DidCloseTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidCloseTextDocumentParams>(n.params) {
                    self.docs.remove(p.text_document.uri.as_str());
                    // a closed file's problems leave the editor's problem list with it
                    let params =
                        PublishDiagnosticsParams { uri: p.text_document.uri, diagnostics: Vec::new(), version: None };
                    return vec![Notification::new(notif::PublishDiagnostics::METHOD.to_string(), params)];
                }
            }
            _ => {}
        }
        Vec::new()
    }

    /// The diagnostics notifications of the documents edited since the last time (analysing them if needed).
    fn publish_stale(&mut self) -> Vec<Notification> {
        let mut out = Vec::new();
        for doc in self.docs.values_mut().filter(|d| d.unpublished) {
            let a = doc.analysis.clone().unwrap_or_else(|| analyse(&doc.uri, &doc.text));
            let params = PublishDiagnosticsParams {
                uri: doc.uri.clone(),
                diagnostics: diag::diagnostics(&a, &doc.uri),
                version: Some(doc.version),
            };
            doc.analysis = Some(a);
            doc.unpublished = false;
            out.push(Notification::new(notif::PublishDiagnostics::METHOD.to_string(), params));
        }
        out
    }

    /// The current analysis of a document.
    fn analysis(&mut self, uri: &Uri) -> Option<Arc<Analysis>> {
        let doc = self.docs.get_mut(uri.as_str())?;
        if doc.analysis.is_none() {
            doc.analysis = Some(analyse(&doc.uri, &doc.text));
        }
        doc.analysis.clone()
    }

    /// Answers a request; never without a response.
    fn request(&mut self, r: Request) -> Response {
        let id = r.id.clone();
        match catch_unwind(AssertUnwindSafe(|| self.dispatch(r))) {
            Ok(Ok(v)) => Response::new_ok(id, v),
            Ok(Err((code, msg))) => Response::new_err(id, code as i32, msg),
            Err(_) => {
                Response::new_err(id, ErrorCode::InternalError as i32, "internal error (a bug in wingc lsp)".into())
            }
        }
    }

    fn dispatch(&mut self, r: Request) -> Result<Value, (ErrorCode, String)> {
        match r.method.as_str() {
            req::HoverRequest::METHOD => self.with::<HoverParams>(r, |p| &p.text_document_position_params, hover_at),
            req::GotoDefinition::METHOD => {
                self.with::<GotoDefinitionParams>(r, |p| &p.text_document_position_params, definition_at)
            }
            req::References::METHOD => self.with::<ReferenceParams>(r, |p| &p.text_document_position, references_at),
            req::Completion::METHOD => self.with::<CompletionParams>(r, |p| &p.text_document_position, completion_at),
            req::Rename::METHOD => self.with::<RenameParams>(r, |p| &p.text_document_position, rename_at),
            req::DocumentSymbolRequest::METHOD => {
                let (_, a) = self.params::<DocumentSymbolParams>(r, |p| &p.text_document.uri)?;
                json(DocumentSymbolResponse::Nested(navigate::symbols(&a)))
            }
            req::Formatting::METHOD => {
                let (_, a) = self.params::<DocumentFormattingParams>(r, |p| &p.text_document.uri)?;
                json(formatting(&a))
            }
            _ => Err((ErrorCode::MethodNotFound, format!("`{}` is not supported", r.method))),
        }
    }

    /// The typed parameters of a request and the analysis of its document.
    fn params<P: serde::de::DeserializeOwned>(
        &mut self,
        r: Request,
        uri: impl Fn(&P) -> &Uri,
    ) -> Result<(P, Arc<Analysis>), (ErrorCode, String)> {
        let p: P = serde_json::from_value(r.params).map_err(|e| (ErrorCode::InvalidParams, e.to_string()))?;
        let a = self.analysis(uri(&p)).ok_or((ErrorCode::InvalidParams, "the document is not open".to_string()))?;
        Ok((p, a))
    }

    /// Runs a request at a position: `f(analysis, byte offset, params)`.
    fn with<P: serde::de::DeserializeOwned>(
        &mut self,
        r: Request,
        at: impl Fn(&P) -> &TextDocumentPositionParams,
        f: impl Fn(&Analysis, usize, &P) -> Result<Value, (ErrorCode, String)>,
    ) -> Result<Value, (ErrorCode, String)> {
        let (p, a) = self.params::<P>(r, |p| &at(p).text_document.uri)?;
        let offset = a.index.offset(&a.text, at(&p).position);
        f(&a, offset, &p)
    }
}

fn json(v: impl serde::Serialize) -> Result<Value, (ErrorCode, String)> {
    serde_json::to_value(v).map_err(|e| (ErrorCode::InternalError, e.to_string()))
}

/// Applies one content change (whole text, or a range in it).
fn apply_change(text: &mut String, change: TextDocumentContentChangeEvent) {
    match change.range {
        None => *text = change.text,
        Some(range) => {
            let index = crate::lines::LineIndex::new(text);
            let start = index.offset(text, range.start);
            let end = index.offset(text, range.end).max(start);
            text.replace_range(start..end, &change.text);
        }
    }
}

fn hover_at(a: &Analysis, offset: usize, _: &HoverParams) -> Result<Value, (ErrorCode, String)> {
    json(hover::hover(a, offset).map(|(text, span)| Hover {
        contents: HoverContents::Markup(MarkupContent { kind: MarkupKind::Markdown, value: text }),
        range: Some(a.index.range(&a.text, span)),
    }))
}

fn definition_at(a: &Analysis, offset: usize, p: &GotoDefinitionParams) -> Result<Value, (ErrorCode, String)> {
    let uri = &p.text_document_position_params.text_document.uri;
    json(
        navigate::definition(a, offset)
            .map(|s| GotoDefinitionResponse::Scalar(Location { uri: uri.clone(), range: a.index.range(&a.text, s) })),
    )
}

fn references_at(a: &Analysis, offset: usize, p: &ReferenceParams) -> Result<Value, (ErrorCode, String)> {
    let uri = &p.text_document_position.text_document.uri;
    let spans = navigate::references(a, offset, p.context.include_declaration);
    json(spans.into_iter().map(|s| Location { uri: uri.clone(), range: a.index.range(&a.text, s) }).collect::<Vec<_>>())
}

fn completion_at(a: &Analysis, offset: usize, _: &CompletionParams) -> Result<Value, (ErrorCode, String)> {
    json(CompletionResponse::Array(complete::complete(a, offset)))
}

// lsp-types keys `WorkspaceEdit::changes` by `Uri`, whose lazily cached parts do not change its hash.
#[allow(clippy::mutable_key_type)]
fn rename_at(a: &Analysis, offset: usize, p: &RenameParams) -> Result<Value, (ErrorCode, String)> {
    let edits = navigate::rename(a, offset, &p.new_name).map_err(|e| (ErrorCode::RequestFailed, e.to_string()))?;
    let uri = p.text_document_position.text_document.uri.clone();
    let changes = HashMap::from([(uri, navigate::text_edits(a, edits))]);
    json(WorkspaceEdit { changes: Some(changes), ..WorkspaceEdit::default() })
}

/// One edit replacing the whole text with its canonical layout; none when it is
/// already formatted or does not parse (the diagnostics say why).
fn formatting(a: &Analysis) -> Vec<TextEdit> {
    match wing_dsl::format::format_source("document", &a.text) {
        Ok(text) if text != a.text => {
            let whole = wing_dsl::model::Span { start: 0, end: a.text.len() };
            vec![TextEdit { range: a.index.range(&a.text, whole), new_text: text }]
        }
        _ => Vec::new(),
    }
}
