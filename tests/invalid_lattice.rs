//! The corpus of models in `tests/invalid/lattice/` that the front end accepts and the
//! compiler rejects (planforms without masses, fields negative or not finite at some
//! point, actuator selections that select nothing): each one's first line is
//! `# expect: <text>`, and the rendered diagnostic must contain that text and a
//! `file:line:column` location (the compiler's errors point into the source).

use std::path::Path;

#[test]
fn every_lattice_error_file_is_rejected_with_its_message() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/invalid/lattice");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/invalid/lattice exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "wing"))
        .collect();
    files.sort();
    assert!(files.len() >= 6, "only {} lattice error files", files.len());
    let mut failures = Vec::new();
    for path in &files {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("?").to_string();
        let src = std::fs::read_to_string(path).expect("readable");
        let Some(expected) = src.lines().next().and_then(|l| l.strip_prefix("# expect:")).map(str::trim) else {
            failures.push(format!("{name}: first line is not `# expect: ...`"));
            continue;
        };
        let model = match wing_dsl::compile_source(&name, &src) {
            Ok(m) => m,
            Err(d) => {
                failures.push(format!("{name}: the front end rejects it:\n{}", d.render(false)));
                continue;
            }
        };
        match wing_compiler::compile(&model) {
            Ok(_) => failures.push(format!("{name}: compiled, expected an error containing {expected:?}")),
            Err(wing_compiler::CompileError::Lattice(items)) => {
                let text = wing_dsl::Diagnostics::from_items(&name, &src, items).render(false);
                let located = text.contains(&format!("{name}:"));
                if !text.contains(expected) || !located {
                    failures.push(format!("{name}: expected {expected:?} with a location in\n{text}"));
                }
            }
            Err(e) => failures.push(format!("{name}: {e}")),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
