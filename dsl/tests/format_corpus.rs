//! The formatter on every paper model and on every file of the invalid corpus that parses:
//! idempotent, and it keeps every comment.

use std::path::{Path, PathBuf};
use wing_dsl::format::{format_source, FormatError};

fn wing_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).expect("readable folder") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "wing") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The comment texts of a source, in order (`#` only ever starts a comment).
fn comments(src: &str) -> Vec<String> {
    src.lines().filter_map(|l| l.find('#').map(|h| l[h..].trim_end().to_string())).collect()
}

fn check_file(path: &Path) -> bool {
    let src = std::fs::read_to_string(path).expect("readable file");
    let name = path.display().to_string();
    let once = match format_source(&name, &src) {
        Ok(s) => s,
        Err(FormatError::Syntax(_)) => return false,
        Err(e) => panic!("{name}: {e}"),
    };
    let twice = format_source(&name, &once).unwrap_or_else(|e| panic!("{name} formatted: {e}"));
    assert_eq!(once, twice, "{name}: formatting is not idempotent");
    assert_eq!(comments(&src), comments(&once), "{name}: comments changed");
    true
}

#[test]
fn models_format_idempotently() {
    let files = wing_files(&root().join("models"));
    assert!(files.len() >= 5, "the paper's models are missing");
    for f in &files {
        assert!(check_file(f), "{} does not parse", f.display());
    }
}

#[test]
fn the_parsing_part_of_the_invalid_corpus_formats_idempotently() {
    let files = wing_files(&root().join("tests/invalid"));
    let parsed = files.iter().filter(|f| check_file(f)).count();
    // Most of the corpus is semantically wrong but well-formed; syntax errors are the rest.
    assert!(parsed >= files.len() / 2, "only {parsed} of {} files parse", files.len());
}

#[test]
fn the_checked_in_models_are_formatted() {
    for f in wing_files(&root().join("models")) {
        let src = std::fs::read_to_string(&f).expect("readable");
        let out = format_source("m", &src).expect("formats");
        assert!(src == out, "{} is not formatted: run `wingc fmt models/*.wing`", f.display());
    }
}
