//! The corpus of invalid `.wing` files in `tests/invalid/`: each one's first line is
//! `# expect: <text>`, and the front end must reject it with a rendered diagnostic
//! that contains that text and a `file:line:column` location. (Files in
//! `tests/invalid/lattice/` are rejected by the compiler, not the front end.)

use std::path::Path;

/// The expected substring from the `# expect:` first line.
fn expectation(src: &str) -> Option<&str> {
    src.lines().next()?.strip_prefix("# expect:").map(str::trim)
}

/// True when `text` contains `NAME:LINE:COLUMN` for this file.
fn has_location(text: &str, name: &str) -> bool {
    text.match_indices(name).any(|(i, _)| {
        let rest = &text[i + name.len()..];
        let mut parts = rest.splitn(3, ':');
        let _ = parts.next();
        let line = parts.next().unwrap_or("");
        let col: String = parts.next().unwrap_or("").chars().take_while(|c| c.is_ascii_digit()).collect();
        !line.is_empty() && line.chars().all(|c| c.is_ascii_digit()) && !col.is_empty()
    })
}

#[test]
fn every_invalid_file_is_rejected_with_its_message() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/invalid");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/invalid exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "wing"))
        .collect();
    files.sort();
    assert!(files.len() >= 25, "only {} invalid files", files.len());
    let mut failures = Vec::new();
    for path in &files {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("?").to_string();
        let src = std::fs::read_to_string(path).expect("readable");
        let Some(expected) = expectation(&src) else {
            failures.push(format!("{name}: first line is not `# expect: ...`"));
            continue;
        };
        match wing_dsl::compile_source(&name, &src) {
            Ok(_) => failures.push(format!("{name}: accepted, expected an error containing {expected:?}")),
            Err(diags) => {
                let text = diags.render(false);
                if !text.contains(expected) {
                    failures.push(format!("{name}: expected {expected:?} in\n{text}"));
                } else if !has_location(&text, &name) {
                    failures.push(format!("{name}: no {name}:line:column in\n{text}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
