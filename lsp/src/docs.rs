//! What fields and keywords mean, read from the language reference
//! (docs/language.md, compiled in), so hover and completion say what the docs say.

use crate::analysis::BlockKind;
use std::sync::OnceLock;

/// The language reference, the one source of the field tables.
const LANGUAGE_MD: &str = include_str!("../../docs/language.md");

/// One row of a block's field table.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldDoc {
    /// The block it belongs to.
    pub block: BlockKind,
    /// The field name.
    pub name: String,
    /// What the value is.
    pub value: String,
    /// Its unit dimension and constraints.
    pub dimension: String,
    /// Its default, or "required".
    pub default: String,
}

/// A top-level declaration form and what it declares.
#[derive(Clone, Debug, PartialEq)]
pub struct KeywordDoc {
    /// The keyword (`param`, `wing`, ...).
    pub keyword: String,
    /// The form as written (`param NAME = EXPR [UNIT]`).
    pub form: String,
    /// What it means.
    pub meaning: String,
}

/// The words a word-valued field accepts (the evaluator's lists).
pub const WORDS: &[(&str, &[&str])] = &[
    ("rotation", &["free", "fixed"]),
    ("translation", &["x", "y", "z", "none"]),
    ("side", &["right", "left"]),
    ("actuate", &["spanwise", "root", "chordwise", "none"]),
    ("cost", &["effort", "curvature", "power"]),
];

/// The cells of a Markdown table row, trimmed; `None` for other lines and the rule row.
fn cells(line: &str) -> Option<Vec<&str>> {
    let inner = line.trim().strip_prefix('|')?.strip_suffix('|')?;
    let cells: Vec<&str> = inner.split('|').map(str::trim).collect();
    (!cells.iter().all(|c| c.chars().all(|ch| ch == '-' || ch == ':'))).then_some(cells)
}

/// The `code` spans of a cell.
fn backticked(cell: &str) -> Vec<&str> {
    cell.split('`').skip(1).step_by(2).collect()
}

/// Every documented field of every block.
pub fn fields() -> &'static [FieldDoc] {
    static FIELDS: OnceLock<Vec<FieldDoc>> = OnceLock::new();
    FIELDS.get_or_init(|| {
        let mut out = Vec::new();
        let mut block = None;
        for line in LANGUAGE_MD.lines() {
            if line.starts_with('#') {
                block = match line {
                    l if l.starts_with("### `body`") => Some(BlockKind::Body),
                    l if l.starts_with("### `wing") => Some(BlockKind::Wing),
                    l if l.starts_with("### `gait`") => Some(BlockKind::Gait),
                    _ => None,
                };
                continue;
            }
            let (Some(block), Some(row)) = (block, cells(line)) else { continue };
            if row.len() < 4 || row[0] == "field" {
                continue;
            }
            for name in backticked(row[0]) {
                out.push(FieldDoc {
                    block,
                    name: name.to_string(),
                    value: row[1].to_string(),
                    dimension: row[2].to_string(),
                    default: row[3].to_string(),
                });
            }
        }
        out
    })
}

/// The documented field `name` of a block.
pub fn field(block: BlockKind, name: &str) -> Option<&'static FieldDoc> {
    fields().iter().find(|f| f.block == block && f.name == name)
}

/// Every documented declaration form.
pub fn keywords() -> &'static [KeywordDoc] {
    static KEYWORDS: OnceLock<Vec<KeywordDoc>> = OnceLock::new();
    KEYWORDS.get_or_init(|| {
        let mut out: Vec<KeywordDoc> = Vec::new();
        let mut inside = false;
        for line in LANGUAGE_MD.lines() {
            if line.starts_with("## ") {
                inside = line.starts_with("## Declarations");
                continue;
            }
            let (true, Some(row)) = (inside, cells(line)) else { continue };
            let Some(form) = backticked(row[0]).first().copied() else { continue };
            let Some(keyword) = form.split_whitespace().next() else { continue };
            out.push(KeywordDoc {
                keyword: keyword.to_string(),
                form: form.to_string(),
                meaning: row.get(1).copied().unwrap_or("").to_string(),
            });
        }
        out
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_tables_are_read() {
        let spacing = field(BlockKind::Wing, "spacing").expect("wing spacing is documented");
        assert!(spacing.value.contains("lattice spacing"), "{spacing:?}");
        assert!(field(BlockKind::Wing, "thickness").is_some(), "two names in one row");
        assert!(field(BlockKind::Gait, "search").is_some());
        assert!(field(BlockKind::Body, "search").is_none());
        for k in ["param", "tunable", "body", "wing", "gait"] {
            assert!(keywords().iter().any(|d| d.keyword == k), "{k} is documented");
        }
    }
}
