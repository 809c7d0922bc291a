//! Completion by context, read from the text so that it works while the file is
//! half-typed: units inside `[...]`, fields at the start of a block's statement,
//! keywords at the start of a top-level statement, else parameters, functions and
//! the words of the field being written.

use crate::analysis::{Analysis, BlockKind};
use crate::docs;
use lsp_types::{CompletionItem, CompletionItemKind};
use wing_dsl::model::Func;

/// The top-level keywords.
const KEYWORDS: [&str; 6] = ["model", "param", "tunable", "body", "wing", "gait"];

/// Where the cursor is, for completion.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Context {
    /// Inside `[...]`.
    Unit,
    /// Where a top-level statement starts.
    TopLevel,
    /// Where a field of this block starts.
    FieldName(BlockKind),
    /// In a value: of this field, in this block (`None` in a `param`).
    Value(Option<(BlockKind, String)>),
}

/// The completion context at byte `offset` of `text`.
pub fn context(text: &str, offset: usize) -> Context {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = code_before(&text[..offset]);
    // A `[` not closed yet on this stretch of text.
    if let Some(i) = before.rfind(['[', ']', '=', '\n', '{']) {
        if before.as_bytes()[i] == b'[' {
            return Context::Unit;
        }
    }
    let block = open_block(&before);
    let stmt_start = before.rfind(['\n', ';', '{', '}']).map_or(0, |i| i + 1);
    let stmt = before[stmt_start..].trim_start();
    let at_start = stmt.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    match (block, at_start) {
        (None, true) => Context::TopLevel,
        (Some(b), true) => Context::FieldName(b),
        (None, false) => Context::Value(None),
        (Some(b), false) => {
            let field: String = stmt.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
            Context::Value(Some((b, field)))
        }
    }
}

/// The text with comments blanked out (they may hold any character).
fn code_before(text: &str) -> String {
    text.lines().map(|l| l.find('#').map_or(l, |h| &l[..h])).collect::<Vec<_>>().join("\n")
        + if text.ends_with('\n') { "\n" } else { "" }
}

/// The kind of the innermost `{` still open.
fn open_block(code: &str) -> Option<BlockKind> {
    let mut opens: Vec<usize> = Vec::new();
    for (i, c) in code.char_indices() {
        match c {
            '{' => opens.push(i),
            '}' => {
                opens.pop();
            }
            _ => {}
        }
    }
    let at = *opens.last()?;
    let line_start = code[..at].rfind(['\n', ';', '}']).map_or(0, |i| i + 1);
    match code[line_start..at].split_whitespace().next()? {
        "body" => Some(BlockKind::Body),
        "wing" => Some(BlockKind::Wing),
        "gait" => Some(BlockKind::Gait),
        _ => None,
    }
}

fn item(label: &str, kind: CompletionItemKind, detail: String) -> CompletionItem {
    CompletionItem { label: label.to_string(), kind: Some(kind), detail: Some(detail), ..CompletionItem::default() }
}

/// The completion items at byte `offset`.
pub fn complete(a: &Analysis, offset: usize) -> Vec<CompletionItem> {
    match context(&a.text, offset) {
        Context::Unit => wing_dsl::units::ATOMS
            .iter()
            .map(|(name, factor, dim)| {
                item(name, CompletionItemKind::UNIT, format!("{} {}", crate::hover::number(*factor), dim))
            })
            .collect(),
        Context::TopLevel => KEYWORDS
            .iter()
            .map(|k| {
                let doc = docs::keywords().iter().find(|d| d.keyword == *k);
                item(k, CompletionItemKind::KEYWORD, doc.map_or_else(|| format!("{k} NAME"), |d| d.form.clone()))
            })
            .collect(),
        Context::FieldName(block) => {
            let given: Vec<&str> = a
                .blocks()
                .filter(|(k, _, b)| *k == block && b.span.start <= offset && offset <= b.span.end)
                .flat_map(|(_, _, b)| b.fields.iter().map(|f| f.name.name.as_str()))
                .collect();
            docs::fields()
                .iter()
                .filter(|f| f.block == block && !given.contains(&f.name.as_str()))
                .map(|f| item(&f.name, CompletionItemKind::FIELD, format!("{} [{}]", f.value, f.dimension)))
                .collect()
        }
        Context::Value(field) => {
            let mut out: Vec<CompletionItem> = a
                .params
                .iter()
                .map(|p| {
                    let kind = if p.tunable { "tunable" } else { "param" };
                    let text = a.text.get(p.span.start..p.span.end).unwrap_or("").trim().to_string();
                    item(&p.name.name, CompletionItemKind::CONSTANT, format!("{kind}: {text}"))
                })
                .collect();
            out.extend(
                Func::ALL.iter().map(|f| item(f.name(), CompletionItemKind::FUNCTION, format!("{}(x)", f.name()))),
            );
            // the functions of more than one argument, and the planform and station forms
            let forms: &[(&str, &str)] = &[
                ("min", "min(a, b)"),
                ("max", "max(a, b)"),
                ("select", "select(condition, then, else)"),
                ("rectangle", "rectangle(span, chord)"),
                ("polygon", "polygon((sp, y), ...)"),
                ("at", "at(class, sp, y): the one joint of the class at a station"),
            ];
            out.extend(forms.iter().map(|(name, form)| item(name, CompletionItemKind::FUNCTION, (*form).into())));
            if let Some((_, name)) = field {
                if let Some((_, words)) = docs::WORDS.iter().find(|(f, _)| *f == name) {
                    out.extend(words.iter().map(|w| item(w, CompletionItemKind::ENUM_MEMBER, format!("{name} = {w}"))));
                }
            }
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contexts() {
        let src = "model m\nparam d = 1 [m\nbody {\n  si\n  rotation = fr";
        assert_eq!(context(src, src.find("[m").unwrap_or(0) + 2), Context::Unit);
        assert_eq!(context(src, 3), Context::TopLevel);
        assert_eq!(context(src, src.find("si").unwrap_or(0) + 2), Context::FieldName(BlockKind::Body));
        assert_eq!(context(src, src.len()), Context::Value(Some((BlockKind::Body, "rotation".into()))));
        assert_eq!(context(src, src.find("= 1").unwrap_or(0) + 2), Context::Value(None));
        let closed = "body { size = (1, 2, 3) }\n# { not a block\nwi";
        assert_eq!(context(closed, closed.len()), Context::TopLevel);
    }
}
