//! A minimal in-memory client of the server (`lsp_server::Connection::memory`).
#![allow(dead_code)] // each test file uses its own subset

use lsp_server::{Connection, Message, Notification, Request, RequestId, Response};
use serde_json::{json, Value};
use std::time::Duration;

/// Longest wait for one answer; a server that takes longer is hung.
pub const ANSWER_BOUND: Duration = Duration::from_secs(20);

/// The client end of a running server.
pub struct Client {
    conn: Connection,
    thread: Option<std::thread::JoinHandle<Result<(), wing_lsp::ServerError>>>,
    next_id: i32,
    /// Notifications received while waiting for responses.
    pub notifications: Vec<Notification>,
    /// The version last sent of each document.
    versions: std::collections::HashMap<String, i32>,
}

/// A file URI for a name.
pub fn uri(name: &str) -> String {
    format!("file:///tmp/{name}")
}

impl Client {
    /// Starts a server and initializes it.
    pub fn start() -> Client {
        let (server, conn) = Connection::memory();
        let thread = std::thread::spawn(move || wing_lsp::serve(&server));
        let mut c =
            Client { conn, thread: Some(thread), next_id: 0, notifications: Vec::new(), versions: Default::default() };
        let init = c.request("initialize", json!({ "capabilities": {}, "processId": null, "rootUri": null }));
        assert!(init.get("capabilities").is_some(), "{init}");
        c.notify("initialized", json!({}));
        c
    }

    /// Sends a notification.
    pub fn notify(&mut self, method: &str, params: Value) {
        let n = Notification { method: method.into(), params };
        self.conn.sender.send(Message::Notification(n)).expect("server alive");
    }

    /// Sends a request and waits for its response (within [`ANSWER_BOUND`]).
    pub fn response(&mut self, method: &str, params: Value) -> Response {
        self.next_id += 1;
        let id = RequestId::from(self.next_id);
        let r = Request { id: id.clone(), method: method.into(), params };
        self.conn.sender.send(Message::Request(r)).expect("server alive");
        loop {
            match self.conn.receiver.recv_timeout(ANSWER_BOUND) {
                Ok(Message::Response(resp)) if resp.id == id => return resp,
                Ok(Message::Notification(n)) => self.notifications.push(n),
                Ok(_) => {}
                Err(e) => panic!("no answer to `{method}` within {ANSWER_BOUND:?}: {e}"),
            }
        }
    }

    /// Sends a request; its result, after checking it is not an error.
    pub fn request(&mut self, method: &str, params: Value) -> Value {
        let resp = self.response(method, params);
        assert!(resp.error.is_none(), "`{method}` failed: {:?}", resp.error);
        resp.result.unwrap_or(Value::Null)
    }

    /// Opens a document.
    pub fn open(&mut self, name: &str, text: &str) {
        self.versions.insert(name.to_string(), 1);
        self.notify(
            "textDocument/didOpen",
            json!({ "textDocument": { "uri": uri(name), "languageId": "wing", "version": 1, "text": text } }),
        );
    }

    /// Replaces a document's whole text (a new version).
    pub fn change(&mut self, name: &str, text: &str) {
        let version = self.versions.entry(name.to_string()).or_insert(1);
        *version += 1;
        let params =
            json!({ "textDocument": { "uri": uri(name), "version": *version }, "contentChanges": [{ "text": text }] });
        self.notify("textDocument/didChange", params);
    }

    /// The diagnostics published for the last version of a document (waiting for them).
    pub fn diagnostics(&mut self, name: &str) -> Vec<Value> {
        let version = self.versions.get(name).copied().unwrap_or(1);
        self.diagnostics_of(name, version)
    }

    /// The diagnostics published for `version` of a document (waiting for them).
    pub fn diagnostics_of(&mut self, name: &str, version: i32) -> Vec<Value> {
        let version = json!(version);
        let deadline = std::time::Instant::now() + ANSWER_BOUND;
        loop {
            let found = self.notifications.iter().rev().find(|n| {
                n.method == "textDocument/publishDiagnostics"
                    && n.params["uri"] == Value::String(uri(name))
                    && n.params["version"] == version
            });
            if let Some(n) = found {
                return n.params["diagnostics"].as_array().cloned().unwrap_or_default();
            }
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            match self.conn.receiver.recv_timeout(left) {
                Ok(Message::Notification(n)) => self.notifications.push(n),
                Ok(_) => {}
                Err(e) => panic!("no diagnostics for {name}: {e}"),
            }
        }
    }

    /// A request at a position of a document.
    pub fn at(&mut self, method: &str, name: &str, line: u32, character: u32, extra: Value) -> Value {
        let mut params =
            json!({ "textDocument": { "uri": uri(name) }, "position": { "line": line, "character": character } });
        if let (Some(p), Some(e)) = (params.as_object_mut(), extra.as_object()) {
            p.extend(e.clone());
        }
        self.request(method, params)
    }

    /// Sends `exit` without `shutdown`; what the server ended with.
    pub fn exit_without_shutdown(mut self) -> Result<(), wing_lsp::ServerError> {
        self.notify("exit", Value::Null);
        self.thread.take().expect("thread").join().expect("server thread did not panic")
    }

    /// Shuts the server down cleanly and checks it ended without error.
    pub fn shutdown(mut self) {
        self.request("shutdown", Value::Null);
        self.notify("exit", Value::Null);
        let result = self.thread.take().expect("thread").join().expect("server thread did not panic");
        assert!(result.is_ok(), "{result:?}");
    }
}

/// The (line, character) of the first occurrence of `needle` (0-based, ASCII text).
pub fn find(text: &str, needle: &str) -> (u32, u32) {
    let off = text.find(needle).unwrap_or_else(|| panic!("`{needle}` not in the text"));
    let line = text[..off].matches('\n').count();
    let col = off - text[..off].rfind('\n').map_or(0, |i| i + 1);
    (line as u32, col as u32)
}

/// A paper model's source.
pub fn model(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models").join(format!("{name}.wing"));
    std::fs::read_to_string(path).expect("model file")
}
