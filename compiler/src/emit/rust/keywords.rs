//! Rust reserved words, so that tunable names never clash with the language.

/// Strict and reserved keywords of Rust 2021 (a name equal to one is emitted raw, `r#name`).
pub const RESERVED: &[&str] = &[
    "abstract", "as", "async", "await", "become", "box", "break", "const", "continue", "crate", "do", "dyn", "else",
    "enum", "extern", "false", "final", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "macro", "match", "mod",
    "move", "mut", "override", "priv", "pub", "ref", "return", "self", "Self", "static", "struct", "super", "trait",
    "true", "try", "type", "typeof", "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// Keywords that cannot be raw identifiers; they get a trailing underscore instead.
const NOT_RAW: &[&str] = &["crate", "self", "Self", "super"];

/// The identifier to emit for a name from the model.
pub fn escape(name: &str) -> String {
    if NOT_RAW.contains(&name) || name == "_" {
        format!("{name}_")
    } else if RESERVED.contains(&name) {
        format!("r#{name}")
    } else {
        name.to_string()
    }
}
