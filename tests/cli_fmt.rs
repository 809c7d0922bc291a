//! `wingc fmt`: in place, `--check`, and formatting never changes the compiled model.

mod common;

use common::{code, stderr, wingc};
use std::path::Path;

/// The paper's models and the designs (paths under `models/`, without `.wing`).
const MODELS: [&str; 7] = [
    "high_aspect_single",
    "low_aspect_single",
    "high_aspect_pair",
    "low_aspect_pair",
    "triangular",
    "designs/manta",
    "designs/graded_fin",
];

fn model_source(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("models").join(format!("{name}.wing")))
        .expect("model file")
}

/// The same file laid out badly: no indentation, doubled spaces, declarations run
/// together with `;`, comments kept as they are.
fn scramble(src: &str) -> String {
    let mut out = String::new();
    for line in src.lines() {
        let (code, comment) = match line.find('#') {
            Some(h) => (&line[..h], &line[h..]),
            None => (line, ""),
        };
        let code = code.trim().replace(' ', "  ").replace('(', "( ").replace(',', " ,");
        let sep = if comment.is_empty() && (code.starts_with("param") || code.starts_with("model")) { ";" } else { "" };
        out.push_str(&format!("{code}{sep} {comment}\n"));
    }
    out
}

fn compile(dir: &Path, name: &str) -> (Vec<u8>, Vec<u8>) {
    let wing = dir.join(format!("{name}.wing"));
    let (rs, h) = (dir.join("out.rs"), dir.join("out.h"));
    let o = wingc(&[
        "compile",
        wing.to_str().expect("path"),
        "--rust",
        rs.to_str().expect("path"),
        "--c",
        h.to_str().expect("path"),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    (std::fs::read(&rs).expect("rust"), std::fs::read(&h).expect("header"))
}

#[test]
fn formatting_a_scrambled_model_gives_the_checked_in_file_and_the_same_code() {
    for name in MODELS {
        let tmp = tempfile::tempdir().expect("tempdir");
        let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
        // a design's file sits in a subfolder, as in models/
        for dir in [&a, &b] {
            std::fs::create_dir_all(dir.join(name).parent().expect("parent")).expect("dir");
        }
        let scrambled = scramble(&model_source(name));
        assert_ne!(scrambled, model_source(name));
        std::fs::write(a.join(format!("{name}.wing")), &scrambled).expect("write");
        std::fs::write(b.join(format!("{name}.wing")), &scrambled).expect("write");
        let before = compile(&a, name);
        let file = b.join(format!("{name}.wing"));
        let o = wingc(&["fmt", file.to_str().expect("path")]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        assert_eq!(std::fs::read_to_string(&file).expect("read"), model_source(name), "{name}");
        assert!(before == compile(&b, name), "{name}: formatting changed the emitted code");
    }
}

#[test]
fn check_reports_an_unformatted_file_and_changes_nothing() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let file = tmp.path().join("m.wing");
    let messy = scramble(&model_source("triangular"));
    std::fs::write(&file, &messy).expect("write");
    let o = wingc(&["fmt", "--check", file.to_str().expect("path")]);
    assert_eq!(code(&o), 1);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains(&format!("Diff in {}", file.display())), "{out}");
    assert!(stderr(&o).contains("not formatted"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&file).expect("read"), messy);
    let formatted = tmp.path().join("ok.wing");
    std::fs::write(&formatted, model_source("triangular")).expect("write");
    assert_eq!(code(&wingc(&["fmt", "--check", formatted.to_str().expect("path")])), 0);
}

#[test]
fn a_syntax_error_is_reported_and_the_file_kept() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let file = tmp.path().join("bad.wing");
    std::fs::write(&file, "model m\nparam = 3\n").expect("write");
    let o = wingc(&["fmt", file.to_str().expect("path")]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("bad.wing:2:7"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&file).expect("read"), "model m\nparam = 3\n");
}
