//! Random edit sequences (seeded) never crash or hang the server: every request is
//! answered (within the client's bound), no check of a text fails inside the server, and
//! the server shuts down cleanly at the end.

mod support;

use serde_json::json;
use support::{model, Client};
use wing_testkit::Rng;

/// Text pieces inserted at random places: tokens of the language, brackets, junk.
const PIECES: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    "=",
    "..",
    "#",
    "\n",
    " ",
    "-",
    "^",
    "*",
    "/",
    "1e",
    "0.5",
    "k",
    "d",
    "wing",
    "param",
    "body",
    "x",
    "mirror(",
    "[kg/m^3]",
    "é",
    "😀",
    ";",
    ":",
    "polygon((0,0),",
    "1e999",
];

/// Requests at a position, and whether an error answer is acceptable for them.
const POSITIONED: &[(&str, bool)] = &[
    ("textDocument/hover", false),
    ("textDocument/completion", false),
    ("textDocument/definition", false),
    ("textDocument/references", false),
    ("textDocument/rename", true),
];

fn pick<T: Copy>(rng: &mut Rng, items: &[T]) -> T {
    items[(rng.next_u64() % items.len() as u64) as usize]
}

/// Every this many steps the whole text is replaced (the other form of a change).
const FULL_CHANGE_EVERY: u32 = 40;

#[test]
fn random_edits_never_break_the_server() {
    let mut rng = Rng::new(17);
    let base = model("triangular");
    let lines = base.lines().count() as u64;
    let mut c = Client::start();
    c.open("r.wing", &base);
    let uri = support::uri("r.wing");
    for step in 0..300u32 {
        let change = if step % FULL_CHANGE_EVERY == FULL_CHANGE_EVERY - 1 {
            // A prefix of the model, cut anywhere (possibly inside a character).
            let cut = (rng.next_u64() % base.len() as u64) as usize;
            json!({ "text": String::from_utf8_lossy(&base.as_bytes()[..cut]) })
        } else {
            let (line, character) = (rng.next_u64() % (lines + 2), rng.next_u64() % 90);
            let range = json!({ "start": { "line": line, "character": character },
                                "end": { "line": line + rng.next_u64() % 2, "character": character + rng.next_u64() % 12 } });
            let insert = if rng.uniform() < 0.5 { pick(&mut rng, PIECES) } else { "" };
            json!({ "range": range, "text": insert })
        };
        c.notify(
            "textDocument/didChange",
            json!({ "textDocument": { "uri": uri, "version": step + 2 }, "contentChanges": [change] }),
        );
        let (method, may_fail) = pick(&mut rng, POSITIONED);
        let position = json!({ "line": rng.next_u64() % (lines + 2), "character": rng.next_u64() % 90 });
        let mut params = json!({ "textDocument": { "uri": uri }, "position": position });
        match method {
            "textDocument/references" => params["context"] = json!({ "includeDeclaration": true }),
            "textDocument/rename" => params["newName"] = json!("renamed"),
            _ => {}
        }
        let resp = c.response(method, params);
        assert!(may_fail || resp.error.is_none(), "step {step}: {method} failed: {:?}", resp.error);
        // the server publishes once the edits pause: every tenth step pauses for them
        if step % 10 == 9 {
            let _ = c.diagnostics_of("r.wing", step as i32 + 2);
        }
        for method in ["textDocument/documentSymbol", "textDocument/formatting"] {
            let p = json!({ "textDocument": { "uri": uri }, "options": { "tabSize": 2, "insertSpaces": true } });
            let resp = c.response(method, p);
            assert!(resp.error.is_none(), "step {step}: {method} failed: {:?}", resp.error);
        }
    }
    // a panic while checking a text is caught and published as an "internal error"
    // diagnostic: the server lives on, but it is a bug all the same
    let published = c.notifications.iter().filter(|n| n.method == "textDocument/publishDiagnostics");
    let diagnostics: Vec<_> =
        published.flat_map(|n| n.params["diagnostics"].as_array().cloned().unwrap_or_default()).collect();
    assert!(diagnostics.len() > 10, "diagnostics were published ({})", diagnostics.len());
    let internal = diagnostics.iter().find(|d| d["message"].as_str().is_some_and(|m| m.contains("internal error")));
    assert!(internal.is_none(), "{internal:?}");
    c.shutdown();
}
