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
