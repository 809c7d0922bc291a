//! Go to definition, find references, rename (parameters) and document symbols.

use crate::analysis::Analysis;
use lsp_types::{DocumentSymbol, SymbolKind, TextEdit};
use wing_dsl::ast::{DeclKind, Ident};
use wing_dsl::model::Span;

/// Where the parameter (or the mirrored wing) under `offset` is declared.
pub fn definition(a: &Analysis, offset: usize) -> Option<Span> {
    if let Some((name, _)) = a.name_at(offset) {
        if let Some(p) = a.param(&name) {
            return Some(p.name.span);
        }
    }
    let inside = |s: &Span| s.start <= offset && offset <= s.end;
    let of = a.file.decls.iter().find_map(|d| match &d.kind {
        DeclKind::Mirror { of, .. } if inside(&of.span) => Some(of),
        _ => None,
    })?;
    a.blocks().find_map(|(_, name, _)| name.filter(|n| n.name == of.name).map(|n| n.span))
}

/// Every place the parameter under `offset` is written (its declaration only if asked).
pub fn references(a: &Analysis, offset: usize, include_declaration: bool) -> Vec<Span> {
    let Some((name, _)) = a.name_at(offset) else { return Vec::new() };
    if a.param(&name).is_none() {
        return Vec::new();
    }
    let mut spans = a.occurrences(&name);
    if !include_declaration {
        spans.remove(0);
    }
    spans
}

/// Why a rename cannot be done.
#[derive(Clone, Debug, PartialEq)]
pub enum RenameError {
    /// Nothing renamable under the cursor.
    NotAParameter,
    /// The new name is not a valid name.
    InvalidName(String),
    /// Another parameter already has the new name.
    Taken(String),
    /// The file has syntax errors: a declaration lost to one may hold uses the rename
    /// would miss.
    SyntaxErrors,
}

impl std::fmt::Display for RenameError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RenameError::NotAParameter => write!(f, "only a parameter (`param` or `tunable`) can be renamed"),
            RenameError::InvalidName(n) => {
                write!(f, "`{n}` is not a valid name (a letter or `_`, then letters, digits, `_`; not a keyword)")
            }
            RenameError::Taken(n) => write!(f, "a parameter named `{n}` already exists"),
            RenameError::SyntaxErrors => {
                write!(f, "the file has syntax errors, which may hide uses of the name; fix them, then rename")
            }
        }
    }
}

/// The edits that rename the parameter under `offset` to `new_name`.
pub fn rename(a: &Analysis, offset: usize, new_name: &str) -> Result<Vec<(Span, String)>, RenameError> {
    let (name, _) = a.name_at(offset).ok_or(RenameError::NotAParameter)?;
    a.param(&name).ok_or(RenameError::NotAParameter)?;
    if a.syntax_errors {
        return Err(RenameError::SyntaxErrors);
    }
    if !valid_name(new_name) {
        return Err(RenameError::InvalidName(new_name.to_string()));
    }
    if new_name != name && a.param(new_name).is_some() {
        return Err(RenameError::Taken(new_name.to_string()));
    }
    Ok(a.occurrences(&name).into_iter().map(|s| (s, new_name.to_string())).collect())
}

/// A name the grammar accepts as a parameter name, and that is not one of the wing's
/// coordinates (`sp`, `y`, `r`, ...), which a field's expression would read instead, nor a
/// word of a word-valued field (`free`, `effort`), which reads as the word there.
fn valid_name(n: &str) -> bool {
    const KEYWORDS: [&str; 7] = ["model", "param", "tunable", "body", "wing", "gait", "mirror"];
    let mut chars = n.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !KEYWORDS.contains(&n)
        && wing_dsl::model::Coord::from_name(n).is_none()
        && !crate::docs::WORDS.iter().any(|(_, words)| words.contains(&n))
}

/// LSP text edits of span edits.
pub fn text_edits(a: &Analysis, edits: Vec<(Span, String)>) -> Vec<TextEdit> {
    edits.into_iter().map(|(s, new_text)| TextEdit { range: a.index.range(&a.text, s), new_text }).collect()
}

/// The outline: model, parameters, body, wings (with their fields), gait.
#[allow(deprecated)] // `DocumentSymbol::deprecated` must be written; the protocol keeps it
pub fn symbols(a: &Analysis) -> Vec<DocumentSymbol> {
    let sym = |name: &str, detail: Option<String>, kind, span: Span, sel: Span, children| DocumentSymbol {
        name: name.to_string(),
        detail,
        kind,
        tags: None,
        deprecated: None,
        range: a.index.range(&a.text, span),
        selection_range: a.index.range(&a.text, sel),
        children,
    };
    let kw = |span: Span, len: usize| Span { start: span.start, end: span.start + len };
    let fields = |b: &wing_dsl::ast::Block| {
        let f: Vec<DocumentSymbol> =
            b.fields.iter().map(|f| sym(&f.name.name, None, SymbolKind::FIELD, f.span, f.name.span, None)).collect();
        Some(f)
    };
    let named = |id: &Ident, detail: &str, kind, span: Span, children| {
        sym(&id.name, Some(detail.to_string()), kind, span, id.span, children)
    };
    a.file
        .decls
        .iter()
        .map(|d| match &d.kind {
            DeclKind::Model(id) => named(id, "model", SymbolKind::MODULE, d.span, None),
            DeclKind::Param { tunable, name, .. } => {
                let (detail, kind) =
                    if *tunable { ("tunable", SymbolKind::VARIABLE) } else { ("param", SymbolKind::CONSTANT) };
                named(name, detail, kind, d.span, None)
            }
            DeclKind::Body(b) => sym("body", None, SymbolKind::STRUCT, d.span, kw(d.span, 4), fields(b)),
            DeclKind::Gait(b) => sym("gait", None, SymbolKind::EVENT, d.span, kw(d.span, 4), fields(b)),
            DeclKind::Wing { name, block } => named(name, "wing", SymbolKind::CLASS, d.span, fields(block)),
            DeclKind::Mirror { name, of } => {
                named(name, &format!("wing, mirror of {}", of.name), SymbolKind::CLASS, d.span, None)
            }
        })
        .collect()
}
