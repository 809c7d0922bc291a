//! The registry module a build script can write next to the models: one `pub mod`
//! per model and lookup functions by name (`names`, `source`, `tunable_names`,
//! `default_params`, `bilinear_at`), so a new `.wing` file needs no hand edit.

use super::Emitted;
use crate::emit::rust::keywords;
use crate::emit::GENERATED_MARKER;
use askama::Template;
use std::path::Path;

/// The file name of the registry in the output directory; a model name is an
/// identifier, so no model output can have this name.
pub const REGISTRY_FILE: &str = "wing-registry.rs";

struct Entry {
    name: String,
    ident: String,
    file_name: String,
    rust_path: String,
    source_path: String,
}

#[derive(Template)]
#[template(path = "registry.rs.txt", escape = "none")]
struct Registry {
    marker: &'static str,
    models: Vec<Entry>,
}

/// A Rust string literal naming a path (absolute, so `include!` finds it from anywhere).
fn path_literal(path: &Path) -> String {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    format!("{:?}", absolute.to_string_lossy())
}

/// The registry source of the emitted models, sorted by name; `out_dir` holds their `.rs` files.
pub(super) fn registry(emitted: &[Emitted], out_dir: &Path) -> String {
    let mut models: Vec<Entry> = emitted
        .iter()
        .map(|e| Entry {
            name: e.name.clone(),
            ident: keywords::escape(&e.name),
            file_name: e.source.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
            rust_path: path_literal(&out_dir.join(format!("{}.rs", e.name))),
            source_path: path_literal(&e.source),
        })
        .collect();
    models.sort_by(|a, b| a.name.cmp(&b.name));
    match (Registry { marker: GENERATED_MARKER, models }).render() {
        Ok(text) => text,
        // rendering into a String cannot fail; keep the failure visible in the output anyway
        Err(e) => format!("compile_error!(\"wingc: template error: {e}\");\n"),
    }
}
