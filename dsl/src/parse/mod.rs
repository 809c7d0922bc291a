//! Source text -> [`ast::File`] with the pest grammar `wing.pest`.
//!
//! The file is parsed one top-level declaration at a time: after a syntax error
//! the parser skips to the next line that starts with a declaration keyword and
//! goes on, so independent syntax errors are all reported in one run. Before pest
//! runs, the nesting depth of brackets is checked (a bounded parser stack), and
//! the file size is bounded.

mod convert;
#[cfg(test)]
mod tests;

use crate::ast::*;
use crate::diagnostics::Diagnostic;
use crate::model::Span;
use convert::Converter;
use pest::iterators::Pair;
use pest::Parser;

/// The pest parser generated from `wing.pest`.
#[derive(pest_derive::Parser)]
#[grammar = "wing.pest"]
pub struct WingParser;

/// Deepest allowed nesting of `(` and `[`: protects the recursive-descent parser's stack.
pub const MAX_NESTING: usize = 64;
/// Largest accepted source, bytes (the paper's models are about 1 kB).
pub const MAX_SOURCE_BYTES: usize = 1 << 20;
/// Most nodes in one expression; the evaluator recurses over expressions.
pub const MAX_EXPR_NODES: usize = 2000;

/// The result of parsing: the declarations that parsed, and what was lost to syntax errors.
#[derive(Clone, Debug, Default)]
pub struct Parsed {
    /// The declarations that parsed.
    pub file: File,
    /// Names of parameters and wings whose declarations had syntax errors (their uses are not reported again).
    pub broken_names: Vec<String>,
    /// Top-level keywords (`model`, `body`, `gait`, ...) of declarations that had syntax errors.
    pub broken_keywords: Vec<String>,
}

const KEYWORDS: [&str; 6] = ["model", "param", "tunable", "body", "wing", "gait"];

/// The span of a pair without the whitespace and comments pest consumed after it
/// (so that a label underlines `d`, not `d  # lattice spacing` and the next line).
fn span(p: &Pair<'_, Rule>, offset: usize) -> Span {
    let start = p.as_span().start();
    let mut text = p.as_str();
    loop {
        let trimmed = text.trim_end();
        // `#` only ever starts a comment (the language has no strings), so a `#` on the
        // last line of the text begins a trailing comment.
        let last_line = trimmed.rfind('\n').map_or(0, |i| i + 1);
        match trimmed[last_line..].find('#') {
            Some(h) => text = &trimmed[..last_line + h],
            None => {
                text = trimmed;
                break;
            }
        }
    }
    Span { start: start + offset, end: start + text.len() + offset }
}

/// Where the text after a leading UTF-8 byte-order mark starts (0 without one).
///
/// Some Windows editors begin a UTF-8 file with U+FEFF; it is not part of the model.
pub fn text_start(src: &str) -> usize {
    if src.starts_with('\u{feff}') {
        '\u{feff}'.len_utf8()
    } else {
        0
    }
}

/// The first carriage return that does not start a CRLF, if any.
///
/// Lines end with `\n` or `\r\n`. A lone `\r` (classic Mac OS line ends) would end a
/// line for some editors and the language protocol but not for comments or error
/// positions here, so it is refused rather than read two ways.
fn lone_carriage_return(src: &str) -> Option<usize> {
    let bytes = src.as_bytes();
    bytes.iter().enumerate().position(|(i, &b)| b == b'\r' && bytes.get(i + 1) != Some(&b'\n'))
}

/// Skips whitespace and comments from `pos`; returns the first other byte's position.
pub fn skip_trivia(src: &str, mut pos: usize) -> usize {
    let bytes = src.as_bytes();
    while pos < bytes.len() {
        match bytes[pos] {
            b' ' | b'\t' | b'\r' | b'\n' => pos += 1,
            b'#' => {
                while pos < bytes.len() && bytes[pos] != b'\n' {
                    pos += 1;
                }
            }
            _ => break,
        }
    }
    pos
}

fn ident_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The keyword at `pos`, if a declaration keyword starts there.
fn keyword_at(src: &str, pos: usize) -> Option<&'static str> {
    let rest = &src.as_bytes()[pos..];
    KEYWORDS
        .iter()
        .find(|k| rest.starts_with(k.as_bytes()) && !matches!(rest.get(k.len()), Some(&b) if ident_byte(b)))
        .copied()
}

/// The start of the first line at or after the line of `from` (and after `after`) that begins with a keyword.
pub(crate) fn next_decl_line(src: &str, after: usize, from: usize) -> usize {
    let bytes = src.as_bytes();
    let mut line = src[..from.min(src.len())].rfind('\n').map_or(0, |i| i + 1);
    loop {
        let mut p = line;
        while p < bytes.len() && (bytes[p] == b' ' || bytes[p] == b'\t') {
            p += 1;
        }
        if p > after && p < bytes.len() && keyword_at(src, p).is_some() {
            return p;
        }
        match src[line..].find('\n') {
            Some(i) => line += i + 1,
            None => return src.len(),
        }
    }
}

/// Checks the nesting depth of `(` and `[` outside comments.
fn check_nesting(src: &str) -> Result<(), Diagnostic> {
    let bytes = src.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'#' => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            b'(' | b'[' => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Err(Diagnostic::new(
                        format!("brackets nested too deeply (more than {MAX_NESTING} levels)"),
                        Span { start: i, end: i + 1 },
                        "this bracket is too deep",
                    )
                    .with_note("help: name an inner part with a `param` declaration"));
                }
            }
            b')' | b']' => depth = depth.saturating_sub(1),
            _ => {}
        }
        i += 1;
    }
    Ok(())
}

/// Words for a grammar rule in an "expected ..." message.
fn rule_words(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::ident => "a name",
        Rule::number => "a number",
        Rule::expr | Rule::product | Rule::unary | Rule::power | Rule::pow_arg | Rule::paren | Rule::call => {
            "an expression"
        }
        Rule::quantity | Rule::expr_unit | Rule::range | Rule::tuple | Rule::shape | Rule::labeled => "a value",
        Rule::add_op | Rule::mul_op => "an operator",
        Rule::unit | Rule::unit_expr | Rule::unit_factor | Rule::unit_name | Rule::unit_one => "a unit",
        Rule::unit_op => "`*` or `/` in a unit",
        Rule::unit_exp => "an integer exponent",
        Rule::shape_name => "`rectangle` or `polygon`",
        Rule::field => "a field `name = value`",
        Rule::block => "a `{ ... }` block",
        Rule::kw_model => "`model`",
        Rule::kw_param => "`param`",
        Rule::kw_tunable => "`tunable`",
        Rule::kw_body => "`body`",
        Rule::kw_wing => "`wing`",
        Rule::kw_gait => "`gait`",
        Rule::kw_mirror => "`mirror`",
        Rule::item
        | Rule::model_decl
        | Rule::param_decl
        | Rule::tunable_decl
        | Rule::body_block
        | Rule::wing_block
        | Rule::wing_mirror
        | Rule::gait_block => "a declaration (`param`, `tunable`, `body`, `wing` or `gait`)",
        _ => return None,
    })
}

/// Turns a pest error into a diagnostic with an "expected ..." message in words.
fn syntax_error(err: &pest::error::Error<Rule>, src: &str, offset: usize) -> Diagnostic {
    let loc = match err.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    };
    let attempts = err.parse_attempts();
    let positives: Vec<Rule> = match &err.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => positives.clone(),
        _ => Vec::new(),
    };
    // When the whole declaration failed at its first token, pest blames its start; the
    // furthest attempt (e.g. the missing `=`) is the useful place.
    let whole_item = positives.iter().all(|r| *r == Rule::item);
    let furthest = attempts.as_ref().map_or(loc, |a| a.max_position);
    let (pos, use_rules, use_tokens) =
        if whole_item && furthest > loc { (furthest, false, true) } else { (loc, true, furthest == loc) };
    let pos = (pos + offset).min(src.len());
    let mut expected: Vec<String> = Vec::new();
    if use_rules {
        expected.extend(positives.iter().filter_map(|r| rule_words(*r)).map(str::to_string));
    }
    let has = |r: Rule| use_rules && positives.contains(&r);
    if let (Some(attempts), true) = (&attempts, use_tokens) {
        for tok in attempts.expected_tokens() {
            // `ParsingToken` is not exported by pest; its Display is the literal token.
            let token = tok.to_string();
            // Keywords, character ranges and whitespace are covered by the rule words.
            // `.` only continues a number.
            if token.chars().any(|c| c.is_ascii_alphanumeric() || c == '_')
                || token.trim().is_empty()
                || token == "#"
                || token == "."
            {
                continue;
            }
            let op = matches!(token.as_str(), "+" | "-" | "*" | "/" | "^");
            if (op && (has(Rule::add_op) || has(Rule::mul_op))) || (token == "[" && has(Rule::unit)) {
                continue;
            }
            expected.push(format!("`{token}`"));
        }
    }
    let mut seen = std::collections::HashSet::new();
    expected.retain(|e| seen.insert(e.clone()));
    let found = describe_at(src, pos);
    let message = match expected.len() {
        0 => format!("syntax error: unexpected {found}"),
        1 => format!("expected {}, found {found}", expected[0]),
        _ => {
            let (last, rest) = expected.split_last().unwrap_or((&expected[0], &[]));
            format!("expected {} or {last}, found {found}", rest.join(", "))
        }
    };
    let end = src[pos..].chars().next().map_or(pos, |c| pos + c.len_utf8());
    Diagnostic::new(message, Span { start: pos, end }, "unexpected here")
}

/// A short description of what is at `pos`: "end of file", "`}`", "`foo`".
fn describe_at(src: &str, pos: usize) -> String {
    let rest = &src[pos.min(src.len())..];
    let Some(c) = rest.chars().next() else { return "end of file".to_string() };
    if c == '\n' || c == '\r' {
        return "end of line".to_string();
    }
    if c.is_ascii_alphanumeric() || c == '_' {
        let word: String =
            rest.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == '.').take(30).collect();
        return format!("`{word}`");
    }
    if c.is_control() {
        return format!("character {:?}", c);
    }
    format!("`{c}`")
}

/// Parses a whole source text; syntax errors go to `diags`.
pub fn parse(src: &str, diags: &mut Vec<Diagnostic>) -> Parsed {
    let mut out = Parsed::default();
    if src.len() > MAX_SOURCE_BYTES {
        diags.push(Diagnostic::new(
            format!("file too large: {} bytes (the limit is {MAX_SOURCE_BYTES})", src.len()),
            Span { start: 0, end: 0 },
            "in this file",
        ));
        out.broken_keywords = KEYWORDS.iter().map(|k| k.to_string()).collect();
        return out;
    }
    if let Err(d) = check_nesting(src) {
        diags.push(d);
        out.broken_keywords = KEYWORDS.iter().map(|k| k.to_string()).collect();
        return out;
    }
    if let Some(at) = lone_carriage_return(src) {
        diags.push(
            Diagnostic::new(
                "a carriage return that does not end a CRLF line",
                Span { start: at, end: at + 1 },
                "lone `\\r`",
            )
            .with_note("help: lines end with `\\n` or `\\r\\n`; save the file with LF or CRLF line ends"),
        );
    }
    // Detailed parse attempts give the literal tokens for "expected ..." messages.
    pest::set_error_detail(true);
    let mut pos = skip_trivia(src, text_start(src));
    while pos < src.len() {
        // A declaration ends before the next line that starts with a keyword, so pest
        // only sees that slice (it indexes the lines of its whole input on every call).
        let end_guess = next_decl_line(src, pos, pos);
        let rest = &src[pos..end_guess];
        if diags.len() > 4 * crate::diagnostics::Diagnostics::MAX_ITEMS {
            break;
        }
        match WingParser::parse(Rule::item, rest) {
            Ok(mut pairs) => {
                let Some(item) = pairs.next() else { break };
                let end = pos + item.as_span().end();
                let mut conv = Converter { offset: pos, diags: &mut *diags, operations: 0 };
                if let Some(decl) = conv.item(item) {
                    out.file.decls.push(decl);
                }
                if end <= pos {
                    break;
                }
                pos = skip_trivia(src, end);
            }
            Err(err) => {
                let d = syntax_error(&err, src, pos);
                let at = d.labels[0].0.start;
                diags.push(d);
                if let Some(k) = keyword_at(src, pos) {
                    out.broken_keywords.push(k.to_string());
                    // `param NAME`, `tunable NAME`, `wing NAME`: remember NAME so its uses are not reported.
                    let after = skip_trivia(src, pos + k.len());
                    let name: String =
                        src[after..].chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
                    if !name.is_empty() {
                        out.broken_names.push(name);
                    }
                } else {
                    out.broken_keywords.extend(KEYWORDS.iter().map(|k| k.to_string()));
                }
                pos = next_decl_line(src, pos, at);
            }
        }
    }
    out
}
