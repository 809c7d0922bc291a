//! The layout: one statement per line, blocks indented, lists broken one element
//! per line when they do not fit or hold a comment, canonical spaces between tokens.
//!
//! The layout is decided by the shape of a node, not by its rule, so rules added to
//! the grammar later get a reasonable layout: a node with `{ ... }` is a block, a
//! node with `( ... )` and commas is a list, anything else runs on one line.

use super::tree::{Child, Node, Token, TokenKind};
use crate::parse::Rule;

/// One level of indentation.
const INDENT: &str = "  ";
/// Levels of indentation of a statement's continuation lines (after a comment inside it).
const CONTINUATION_LEVELS: usize = 2;
/// Lines longer than this (in characters, comments aside) break their lists.
pub const MAX_WIDTH: usize = 100;

/// What the spacing rules need to know about the previous token.
#[derive(Clone, Debug, Default)]
struct Prev {
    text: String,
    kind: Option<TokenKind>,
    in_unit: bool,
}

/// The text being written.
#[derive(Clone, Debug, Default)]
pub(crate) struct Printer {
    out: String,
    /// The previous token on the current line; `None` at the start of a line.
    prev: Option<Prev>,
    /// A line break (to this indentation) owed before the next token.
    pending: Option<usize>,
    /// Inside a `[UNIT]`.
    unit_depth: usize,
    /// Measuring: a comment or a block makes the attempt fail.
    flat: bool,
    failed: bool,
    /// Characters already on the line when measuring started.
    start_col: usize,
}

impl Printer {
    /// The formatted file.
    pub(crate) fn file(root: &Node) -> String {
        let mut p = Printer::default();
        p.lines(&root.children, 0, true);
        p.out
    }

    fn col(&self) -> usize {
        let line = self.out.rfind('\n').map_or(&self.out[..], |i| &self.out[i + 1..]);
        self.start_col + line.chars().count()
    }

    fn newline(&mut self, indent: usize) {
        if self.flat {
            self.failed = true;
        }
        self.pending = None;
        let trimmed = self.out.trim_end_matches(' ').len();
        self.out.truncate(trimmed);
        self.out.push('\n');
        self.out.push_str(&INDENT.repeat(indent));
        self.prev = None;
    }

    fn flush(&mut self) {
        if let Some(indent) = self.pending.take() {
            self.newline(indent);
        }
    }

    /// Writes a non-comment token with the space the rules ask for.
    fn token(&mut self, t: &Token) {
        self.flush();
        let in_unit = self.unit_depth > 0;
        if let Some(prev) = &self.prev {
            if space_between(prev, t, in_unit) {
                self.out.push(' ');
            }
        }
        self.out.push_str(&t.text);
        self.prev = Some(Prev { text: t.text.clone(), kind: Some(t.kind), in_unit });
    }

    /// Writes a comment: after the line's tokens if it trails them, else on a line of its own.
    fn comment(&mut self, t: &Token, indent: usize) {
        if self.flat {
            self.failed = true;
            return;
        }
        if t.trailing && self.prev.is_some() {
            self.pending = None;
            self.out.push(' ');
        } else if self.prev.is_some() || self.pending.is_some() {
            self.newline(indent);
        }
        self.out.push_str(&t.text);
        self.prev = None;
        self.pending = Some(indent);
    }

    /// Children that each start a line (the file, a block's inside).
    fn lines(&mut self, children: &[Child], indent: usize, first_of_file: bool) {
        let mut first = true;
        for child in children {
            let tok = child.first_token();
            let attach = !(first && first_of_file);
            match child {
                Child::Tok(t) if t.is_comment() && t.trailing && attach => self.comment(t, indent),
                _ => {
                    if !first || !first_of_file {
                        if tok.is_some_and(|t| t.blank_before) && !first {
                            self.newline(0);
                        }
                        self.newline(indent);
                    }
                    match child {
                        Child::Tok(t) if t.is_comment() => {
                            self.out.push_str(&t.text);
                            self.pending = Some(indent);
                        }
                        _ => self.inline(child, indent),
                    }
                }
            }
            first = false;
        }
        self.pending = None;
        if first_of_file && !self.out.is_empty() {
            let trimmed = self.out.trim_end().len();
            self.out.truncate(trimmed);
            self.out.push('\n');
        }
    }

    /// A child within a line.
    fn inline(&mut self, child: &Child, indent: usize) {
        match child {
            Child::Tok(t) if t.is_comment() => self.comment(t, indent + CONTINUATION_LEVELS),
            Child::Tok(t) => self.token(t),
            Child::Node(n) => {
                let unit = n.rule == Some(Rule::unit);
                self.unit_depth += usize::from(unit);
                if n.has("{") && n.has("}") {
                    self.block(n, indent);
                } else if n.has("(") && n.has(")") && n.has(",") {
                    self.list(n, indent);
                } else {
                    for c in &n.children {
                        self.inline(c, indent);
                    }
                }
                self.unit_depth -= usize::from(unit);
            }
        }
    }

    /// `... { fields } ...`: the fields one per line, one level deeper.
    fn block(&mut self, n: &Node, indent: usize) {
        if self.flat {
            self.failed = true;
            return;
        }
        let open = n.children.iter().position(|c| c.is("{")).unwrap_or(0);
        let close = n.children.iter().rposition(|c| c.is("}")).unwrap_or(n.children.len());
        for c in &n.children[..=open] {
            self.inline(c, indent);
        }
        let inside = &n.children[open + 1..close];
        if !inside.is_empty() {
            self.lines(inside, indent + 1, false);
            self.newline(indent);
        }
        for c in &n.children[close..] {
            self.inline(c, indent);
        }
    }

    /// `... ( a, b, ... ) ...`: on one line if it fits, else one element per line.
    fn list(&mut self, n: &Node, indent: usize) {
        if let Some(text) = self.measure(n, indent) {
            if self.flat || self.col() + text.chars().count() <= MAX_WIDTH {
                self.flat_list(n, indent);
                return;
            }
        }
        if self.flat {
            self.failed = true;
            return;
        }
        let open = n.children.iter().position(|c| c.is("(")).unwrap_or(0);
        let close = n.children.iter().rposition(|c| c.is(")")).unwrap_or(n.children.len());
        for c in &n.children[..=open] {
            self.inline(c, indent);
        }
        let inner = indent + 1;
        for element in elements(&n.children[open + 1..close]) {
            for c in element.leading {
                self.comment(c, inner);
            }
            if !element.parts.is_empty() {
                self.newline(inner);
                for c in element.parts {
                    self.inline(c, inner);
                }
                self.token(&comma());
            }
            for c in element.trailing.iter().filter_map(|c| c.token()) {
                self.comment(c, inner);
            }
        }
        self.newline(indent);
        for c in &n.children[close..] {
            self.inline(c, indent);
        }
    }

    /// A list on one line, without a trailing comma.
    fn flat_list(&mut self, n: &Node, indent: usize) {
        let last_part = n.children.iter().rposition(|c| !c.is(")") && !c.is_comment() && !c.is(",")).unwrap_or(0);
        for (i, c) in n.children.iter().enumerate() {
            if c.is(",") && i > last_part {
                continue;
            }
            self.inline(c, indent);
        }
    }

    /// The node on one line, as it would be written here; `None` if it cannot be.
    fn measure(&self, n: &Node, indent: usize) -> Option<String> {
        let mut p = Printer {
            out: String::new(),
            prev: self.prev.clone(),
            pending: None,
            unit_depth: self.unit_depth,
            flat: true,
            failed: false,
            start_col: 0,
        };
        if self.pending.is_some() {
            p.prev = None;
        }
        p.flat_list(n, indent);
        (!p.failed).then_some(p.out)
    }
}

fn comma() -> Token {
    Token { text: ",".into(), kind: TokenKind::Literal, blank_before: false, trailing: false }
}

/// One element of a broken list with the comments around it.
#[derive(Default)]
struct Element<'n> {
    leading: Vec<&'n Token>,
    parts: Vec<&'n Child>,
    trailing: Vec<&'n Child>,
}

/// Splits a list's inside at its commas; a comment at an element's edge goes with it
/// (one that trails a comma trails the element before).
fn elements(inside: &[Child]) -> Vec<Element<'_>> {
    let mut out: Vec<Element<'_>> = Vec::new();
    let mut cur = Element::default();
    for c in inside {
        if c.is(",") {
            out.push(std::mem::take(&mut cur));
            continue;
        }
        match c.token() {
            Some(t) if t.is_comment() => {
                if cur.parts.is_empty() && cur.leading.is_empty() && t.trailing && !out.is_empty() {
                    if let Some(last) = out.last_mut() {
                        last.trailing.push(c);
                    }
                } else if cur.parts.is_empty() {
                    cur.leading.push(t);
                } else {
                    cur.trailing.push(c);
                }
            }
            _ => {
                // A comment between two parts of one element stays inside it.
                let between = std::mem::take(&mut cur.trailing);
                cur.parts.extend(between);
                cur.parts.push(c);
            }
        }
    }
    if !cur.parts.is_empty() || !cur.leading.is_empty() || !cur.trailing.is_empty() {
        out.push(cur);
    }
    out
}

/// The canonical spacing: spaces around binary operators, `=` and `..`; none inside
/// units and brackets, before `,` `:`, around `^`, after a minus sign, or between a
/// name and its `(`.
fn space_between(prev: &Prev, next: &Token, in_unit: bool) -> bool {
    let p = prev.text.as_str();
    let n = next.text.as_str();
    if prev.in_unit && in_unit && p != "]" {
        return false;
    }
    if matches!(p, "(" | "[") || matches!(n, ")" | "]" | "," | ":") {
        return false;
    }
    if p == "^" || n == "^" || prev.kind == Some(TokenKind::Leaf(Rule::neg)) {
        return false;
    }
    let word = p.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_');
    !(n == "(" && word)
}
