//! The server's features over an in-memory connection, against the front end itself.

mod support;

use serde_json::{json, Value};
use support::{find, model, Client};

/// Diagnostics equal what `wingc check --json` builds (`Diagnostics::located`):
/// the same line, column and message, for every independent error.
#[test]
fn diagnostics_are_those_of_check() {
    let src = "model m\nparam d = 0.01 [kg]\nparam x = d + 1 [m]\nbody { size = (d, d, d); density = rhoo }\n";
    let expected = match wing_dsl::compile_source("m.wing", src) {
        Err(d) => d.located(),
        Ok(_) => panic!("the file has errors"),
    };
    assert!(expected.len() >= 2, "several independent errors: {expected:?}");
    let mut c = Client::start();
    c.open("m.wing", src);
    let got = c.diagnostics("m.wing");
    assert_eq!(got.len(), expected.len(), "{got:?}");
    for (g, e) in got.iter().zip(&expected) {
        assert_eq!(g["range"]["start"]["line"], json!(e.line.unwrap_or(1) - 1));
        assert_eq!(g["range"]["start"]["character"], json!(e.column.unwrap_or(1) - 1));
        let message = g["message"].as_str().unwrap_or("");
        assert_eq!(message.lines().next(), Some(e.message.as_str()));
        if let Some(h) = &e.hint {
            assert!(message.contains(h.as_str()), "{message} lacks the hint {h}");
        }
    }
    // Fixing the file clears them.
    c.change("m.wing", &model("triangular"));
    assert!(c.diagnostics("m.wing").is_empty());
    c.shutdown();
}

#[test]
fn lattice_errors_are_reported_like_check() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/invalid/lattice/no_masses.wing");
    let src = std::fs::read_to_string(path).expect("corpus file");
    let model = wing_dsl::compile_source("x.wing", &src).expect("the language part is valid");
    let items = wing_compiler::lattice::build(&model).expect_err("the lattice is empty");
    let mut c = Client::start();
    c.open("l.wing", &src);
    let got = c.diagnostics("l.wing");
    assert_eq!(got.len(), items.len());
    assert_eq!(got[0]["message"].as_str().and_then(|m| m.lines().next()), Some(items[0].message.as_str()));
    c.shutdown();
}

fn hover_text(c: &mut Client, name: &str, (line, ch): (u32, u32)) -> String {
    let h = c.at("textDocument/hover", name, line, ch, json!({}));
    h["contents"]["value"].as_str().unwrap_or_default().to_string()
}

#[test]
fn hover_shows_values_counts_and_meanings() {
    let src = model("triangular");
    let mut c = Client::start();
    c.open("t.wing", &src);
    let (l, ch) = find(&src, "rho * d^2");
    let d = hover_text(&mut c, "t.wing", (l, ch + 6));
    assert!(d.contains("param `d`** = 0.01 m"), "{d}");
    let right = hover_text(&mut c, "t.wing", find(&src, "right {"));
    let m = wing_dsl::compile_source("t", &src).expect("valid");
    let lattice = wing_compiler::lattice::build(&m).expect("lattice");
    let n = lattice.wing_ranges[0].1;
    let actuators = lattice.joints.iter().filter(|j| j.wing == 0 && j.actuated).count();
    assert!(right.contains(&format!("{n} point masses")), "{right}");
    assert!(right.contains(&format!("{actuators} actuators")), "{right}");
    let spacing = hover_text(&mut c, "t.wing", find(&src, "spacing = d"));
    assert!(spacing.contains("lattice spacing"), "{spacing}");
    let k = hover_text(&mut c, "t.wing", find(&src, "k = 5.69"));
    assert!(k.contains("tunable `k`** = 0.005692091 N*m/rad"), "{k}");
    c.shutdown();
}

#[test]
fn definition_references_and_rename_of_a_parameter() {
    let src = model("triangular");
    let mut c = Client::start();
    c.open("t.wing", &src);
    let (l, ch) = find(&src, "l_b / 2");
    let def = c.at("textDocument/definition", "t.wing", l, ch + 1, json!({}));
    assert_eq!(def["range"]["start"], json!({ "line": find(&src, "l_b = 0.20").0, "character": 6 }));
    let refs = c.at("textDocument/references", "t.wing", l, ch, json!({ "context": { "includeDeclaration": true } }));
    let expected = src.matches("l_b").count();
    assert_eq!(refs.as_array().map(Vec::len), Some(expected), "{refs}");
    let edit = c.at("textDocument/rename", "t.wing", l, ch, json!({ "newName": "body_length" }));
    let edits = edit["changes"][support::uri("t.wing")].as_array().cloned().unwrap_or_default();
    assert_eq!(edits.len(), expected);
    let renamed = apply(&src, &edits);
    assert!(!renamed.contains("l_b") && renamed.contains("body_length"));
    let (a, b) =
        (wing_dsl::compile_source("a", &src).expect("ok"), wing_dsl::compile_source("b", &renamed).expect("ok"));
    let unplaced = |m: wing_dsl::Model| {
        m.wings
            .into_iter()
            .map(|w| wing_dsl::model::Wing { planform_span: Default::default(), spans: Default::default(), ..w })
            .collect::<Vec<_>>()
    };
    assert_eq!(unplaced(a), unplaced(b), "renaming changes no value");
    let taken = c.response(
        "textDocument/rename",
        json!({ "textDocument": { "uri": support::uri("t.wing") }, "position": { "line": l, "character": ch }, "newName": "rho" }),
    );
    assert!(taken.error.is_some(), "renaming onto an existing parameter is refused");
    // a coordinate's name would be read as the coordinate inside a field's expression
    for coordinate in ["sp", "y", "r"] {
        let params = json!({ "textDocument": { "uri": support::uri("t.wing") },
                             "position": { "line": l, "character": ch }, "newName": coordinate });
        assert!(c.response("textDocument/rename", params).error.is_some(), "renaming to `{coordinate}` is refused");
    }
    c.shutdown();
}

/// Applies LSP text edits (non-overlapping) to an ASCII text.
fn apply(text: &str, edits: &[Value]) -> String {
    let starts: Vec<usize> = std::iter::once(0).chain(text.match_indices('\n').map(|(i, _)| i + 1)).collect();
    let off =
        |p: &Value| starts[p["line"].as_u64().unwrap_or(0) as usize] + p["character"].as_u64().unwrap_or(0) as usize;
    let mut spans: Vec<(usize, usize, &str)> = edits
        .iter()
        .map(|e| (off(&e["range"]["start"]), off(&e["range"]["end"]), e["newText"].as_str().unwrap_or("")))
        .collect();
    spans.sort_by_key(|s| std::cmp::Reverse(s.0));
    let mut out = text.to_string();
    for (s, e, t) in spans {
        out.replace_range(s..e, t);
    }
    out
}

fn labels(v: &Value) -> Vec<String> {
    v.as_array().into_iter().flatten().filter_map(|i| i["label"].as_str().map(str::to_string)).collect()
}

#[test]
fn completion_by_context() {
    let src = "model m\nparam d = 1 [k\nparam e = d * \nbody {\n  size = (d, d, d)\n  \n}\n";
    let mut c = Client::start();
    c.open("c.wing", src);
    let (l, ch) = find(src, "[k");
    let units = labels(&c.at("textDocument/completion", "c.wing", l, ch + 2, json!({})));
    assert!(units.contains(&"kg".to_string()) && units.contains(&"Pa".to_string()), "{units:?}");
    let (l, ch) = find(src, "d * ");
    let values = labels(&c.at("textDocument/completion", "c.wing", l, ch + 4, json!({})));
    assert!(values.contains(&"d".to_string()) && values.contains(&"sqrt".to_string()), "{values:?}");
    let fields = labels(&c.at("textDocument/completion", "c.wing", 5, 2, json!({})));
    assert!(fields.contains(&"density".to_string()) && !fields.contains(&"size".to_string()), "{fields:?}");
    let top = labels(&c.at("textDocument/completion", "c.wing", 7, 0, json!({})));
    assert!(top.contains(&"tunable".to_string()) && top.contains(&"wing".to_string()), "{top:?}");
    c.shutdown();
}

#[test]
fn symbols_and_formatting() {
    let src = model("triangular");
    let mut c = Client::start();
    c.open("t.wing", &src);
    let syms = c.request("textDocument/documentSymbol", json!({ "textDocument": { "uri": support::uri("t.wing") } }));
    let names =
        labels(&json!(syms.as_array().map(|a| a.iter().map(|s| json!({ "label": s["name"] })).collect::<Vec<_>>())));
    for n in ["triangular", "d", "k", "body", "right", "left", "gait"] {
        assert!(names.contains(&n.to_string()), "{n} not in {names:?}");
    }
    let fmt =
        json!({ "textDocument": { "uri": support::uri("t.wing") }, "options": { "tabSize": 2, "insertSpaces": true } });
    assert_eq!(c.request("textDocument/formatting", fmt.clone()), json!([]), "the model is formatted already");
    let messy = src.replace("param d = 0.01 [m]", "param   d=0.01[m]");
    c.change("t.wing", &messy);
    let edits = c.request("textDocument/formatting", fmt);
    assert_eq!(apply(&messy, edits.as_array().map(Vec::as_slice).unwrap_or(&[])), src);
    c.shutdown();
}

/// Rename leaves the language's words and a field's coordinates alone, refuses a word as the
/// new name, and refuses to rename while the file has syntax errors (a declaration lost to
/// one may hold uses it would miss).
#[test]
fn rename_spares_words_and_coordinates_and_waits_for_a_clean_parse() {
    let src = model("triangular");
    let mut c = Client::start();
    c.open("t.wing", &src);
    let (l, ch) = find(&src, "tunable v_y");
    let rename = |c: &mut Client, text_name: &str, at: (u32, u32), new: &str| {
        c.response(
            "textDocument/rename",
            json!({ "textDocument": { "uri": support::uri(text_name) },
                    "position": { "line": at.0, "character": at.1 }, "newName": new }),
        )
    };
    for word in ["effort", "free", "left", "chordwise"] {
        assert!(rename(&mut c, "t.wing", (l, ch + 8), word).error.is_some(), "renaming to `{word}` is refused");
    }
    // a parameter named like a word: its rename does not touch the word in `cost`
    let worded = src.replace("v_y", "effort");
    c.change("t.wing", &worded);
    let (l2, ch2) = find(&worded, "tunable effort");
    let edit = rename(&mut c, "t.wing", (l2, ch2 + 8), "speed").result.expect("renamed");
    let edits = edit["changes"][support::uri("t.wing")].as_array().cloned().unwrap_or_default();
    let renamed = apply(&worded, &edits);
    assert!(renamed.contains("cost = effort"), "the cost word was renamed:\n{renamed}");
    assert!(renamed.contains("velocity = speed") && renamed.contains("tunable speed"), "{renamed}");
    // a syntax error anywhere: refused with the reason
    let broken = src.replacen("density = rho", "density = rho *", 1);
    assert_ne!(broken, src);
    c.change("t.wing", &broken);
    let (lr, chr) = find(&broken, "param rho");
    let refused = rename(&mut c, "t.wing", (lr, chr + 7), "RHO");
    assert!(refused.error.as_ref().is_some_and(|e| e.message.contains("syntax errors")), "{refused:?}");
    c.shutdown();
}

/// A wing whose mass varies over the planform shows its total and range, not NaN; a keyword
/// inside a comment has no hover.
#[test]
fn hover_sums_varying_masses_and_ignores_comments() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/designs/graded_fin.wing");
    let src = std::fs::read_to_string(path).expect("model");
    let mut c = Client::start();
    c.open("g.wing", &src);
    let (l, ch) = find(&src, "wing fin");
    let hover = c.at("textDocument/hover", "g.wing", l, ch + 6, json!({}));
    let text = hover["contents"]["value"].as_str().unwrap_or_default().to_string();
    assert!(!text.contains("NaN") && text.contains(" to ") && text.contains("kg in all"), "{text}");
    let commented = format!("# the body is a box\n{src}");
    c.change("g.wing", &commented);
    let in_comment = c.at("textDocument/hover", "g.wing", 0, 6, json!({}));
    assert!(in_comment.is_null(), "{in_comment}");
    c.shutdown();
}

/// Closing a document clears its diagnostics; `exit` without `shutdown` ends the server with
/// an error (the protocol's exit code 1).
#[test]
fn closing_clears_diagnostics_and_exit_without_shutdown_is_an_error() {
    let mut c = Client::start();
    c.open("bad.wing", "model m\nparam a = \n");
    assert!(!c.diagnostics("bad.wing").is_empty());
    c.notify("textDocument/didClose", json!({ "textDocument": { "uri": support::uri("bad.wing") } }));
    c.notifications.clear();
    // what the server sends next for the closed file: empty diagnostics
    let _ = c.response("textDocument/documentSymbol", json!({ "textDocument": { "uri": support::uri("other.wing") } }));
    let cleared = c
        .notifications
        .iter()
        .find(|n| n.method == "textDocument/publishDiagnostics" && n.params["uri"] == json!(support::uri("bad.wing")));
    assert!(cleared.is_some_and(|n| n.params["diagnostics"] == json!([])), "{:?}", c.notifications);
    assert!(c.exit_without_shutdown().is_err());
}
