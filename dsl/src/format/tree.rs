//! The formatter's view of a file: the pest parse tree with every token of the
//! source, comments included.
//!
//! The grammar skips comments (`COMMENT` is silent), so pest's pairs never show
//! them, and literal tokens such as `=` or `(` are not pairs either. The tree is
//! rebuilt here: each pair becomes a [`Node`] whose children are its inner pairs
//! plus the tokens lexed from the gaps between them. A comment is then moved up to
//! the outermost node it sits between the tokens of, so that a comment after a
//! field belongs to the block, not to the last number of the field's expression.

use crate::diagnostics::Diagnostic;
use crate::parse::{next_decl_line, skip_trivia, Rule, WingParser};
use pest::iterators::Pair;
use pest::Parser;

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TokenKind {
    /// `# ...` to the end of the line.
    Comment,
    /// Literal text of the grammar that is not a pair of its own (`=`, `(`, `..`).
    Literal,
    /// A pair without inner pairs (a name, a number, an operator rule).
    Leaf(Rule),
}

/// One token of the source.
#[derive(Clone, Debug)]
pub(crate) struct Token {
    /// The text (a comment without trailing whitespace).
    pub text: String,
    /// What it is.
    pub kind: TokenKind,
    /// An empty line separates it from the previous token.
    pub blank_before: bool,
    /// For a comment: it follows other tokens on their line.
    pub trailing: bool,
}

impl Token {
    pub(crate) fn is_comment(&self) -> bool {
        self.kind == TokenKind::Comment
    }

    pub(crate) fn is(&self, literal: &str) -> bool {
        self.kind == TokenKind::Literal && self.text == literal
    }
}

/// A child of a node: an inner node or a token.
#[derive(Clone, Debug)]
pub(crate) enum Child {
    /// An inner pair.
    Node(Node),
    /// A token.
    Tok(Token),
}

impl Child {
    /// The first token under this child.
    pub(crate) fn first_token(&self) -> Option<&Token> {
        match self {
            Child::Tok(t) => Some(t),
            Child::Node(n) => n.children.iter().find_map(Child::first_token),
        }
    }

    pub(crate) fn token(&self) -> Option<&Token> {
        match self {
            Child::Tok(t) => Some(t),
            Child::Node(_) => None,
        }
    }

    pub(crate) fn is_comment(&self) -> bool {
        self.token().is_some_and(Token::is_comment)
    }

    pub(crate) fn is(&self, literal: &str) -> bool {
        self.token().is_some_and(|t| t.is(literal))
    }
}

/// A pair of the parse tree (`rule` is `None` for the whole file).
#[derive(Clone, Debug)]
pub(crate) struct Node {
    /// The grammar rule.
    pub rule: Option<Rule>,
    /// Inner nodes and tokens in source order.
    pub children: Vec<Child>,
}

impl Node {
    /// True when a direct child is the literal `text`.
    pub(crate) fn has(&self, literal: &str) -> bool {
        self.children.iter().any(|c| c.is(literal))
    }
}

/// Why a source has no tree.
#[derive(Clone, Debug)]
pub(crate) struct NoTree(pub Vec<Diagnostic>);

/// The tree of a whole source; syntax errors (the front end's own diagnostics) when it does not parse.
pub(crate) fn build(src: &str) -> Result<Node, NoTree> {
    let mut diags = Vec::new();
    crate::parse::parse(src, &mut diags);
    if !diags.is_empty() {
        return Err(NoTree(diags));
    }
    let mut b = Builder { src, last_end: 0, any_token: false };
    let mut root = Vec::new();
    // a byte-order mark is not kept: the canonical layout starts with the model's text
    let mut cursor = crate::parse::text_start(src);
    let mut pos = skip_trivia(src, cursor);
    while pos < src.len() {
        // The same slicing as the front end, which just accepted this file.
        let end_guess = next_decl_line(src, pos, pos);
        let item = WingParser::parse(Rule::item, &src[pos..end_guess]).ok().and_then(|mut p| p.next());
        let Some(item) = item else {
            return Err(NoTree(vec![Diagnostic::new(
                "the formatter could not parse this declaration",
                crate::model::Span { start: pos, end: pos },
                "here",
            )]));
        };
        let end = pos + item.as_span().end();
        b.gap(cursor, pos, &mut root);
        let child = b.pair(item, pos);
        push_hoisted(&mut root, child);
        if end <= pos {
            break;
        }
        cursor = end;
        pos = skip_trivia(src, end);
    }
    b.gap(cursor, src.len(), &mut root);
    Ok(Node { rule: None, children: root })
}

/// Builds nodes in source order, remembering where the previous token ended.
struct Builder<'s> {
    src: &'s str,
    last_end: usize,
    any_token: bool,
}

impl Builder<'_> {
    /// The node (or leaf token) of a pair; `offset` is where the parsed slice starts.
    fn pair(&mut self, p: Pair<'_, Rule>, offset: usize) -> Child {
        let rule = p.as_rule();
        let (start, end) = (p.as_span().start() + offset, p.as_span().end() + offset);
        let inner: Vec<Pair<'_, Rule>> = p.clone().into_inner().collect();
        let text = p.as_str();
        if inner.is_empty() && !text.is_empty() && !text.contains(|c: char| c.is_whitespace() || c == '#') {
            return Child::Tok(self.token(start, end, TokenKind::Leaf(rule)));
        }
        let mut children = Vec::new();
        let mut cursor = start;
        for q in inner {
            let q_start = q.as_span().start() + offset;
            let q_end = q.as_span().end() + offset;
            self.gap(cursor, q_start, &mut children);
            let child = self.pair(q, offset);
            push_hoisted(&mut children, child);
            cursor = q_end;
        }
        self.gap(cursor, end, &mut children);
        let mut node = Node { rule: Some(rule), children };
        // `;` only separates statements; the layout puts each on its own line.
        if rule == Rule::item || node.has("{") {
            node.children.retain(|c| !c.is(";"));
        }
        Child::Node(node)
    }

    /// Lexes the text between pairs: literals and comments.
    fn gap(&mut self, from: usize, to: usize, out: &mut Vec<Child>) {
        let bytes = self.src.as_bytes();
        let mut i = from;
        while i < to {
            let c = bytes[i];
            if c.is_ascii_whitespace() {
                i += 1;
                continue;
            }
            let start = i;
            let kind = if c == b'#' {
                while i < to && bytes[i] != b'\n' {
                    i += 1;
                }
                TokenKind::Comment
            } else if b"()[]{},;".contains(&c) {
                i += 1;
                TokenKind::Literal
            } else {
                let word = is_word(c);
                while i < to && is_word(bytes[i]) == word && !is_single(bytes[i]) && !bytes[i].is_ascii_whitespace() {
                    i += 1;
                }
                TokenKind::Literal
            };
            let tok = self.token(start, i, kind);
            out.push(Child::Tok(tok));
        }
    }

    fn token(&mut self, start: usize, end: usize, kind: TokenKind) -> Token {
        let before = self.src.get(self.last_end.min(start)..start).unwrap_or("");
        let lines = before.matches('\n').count();
        let mut text = self.src[start..end].to_string();
        if kind == TokenKind::Comment {
            text.truncate(text.trim_end().len());
        }
        let tok = Token { text, kind, blank_before: lines > 1, trailing: lines == 0 && self.any_token };
        self.last_end = end;
        self.any_token = true;
        tok
    }
}

fn is_word(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

fn is_single(b: u8) -> bool {
    b"()[]{},;#".contains(&b)
}

/// Adds a child, moving the comments at its edges out to the parent.
fn push_hoisted(out: &mut Vec<Child>, child: Child) {
    let Child::Node(mut node) = child else {
        out.push(child);
        return;
    };
    let lead = node.children.iter().take_while(|c| c.is_comment()).count();
    let trail =
        if lead == node.children.len() { 0 } else { node.children.iter().rev().take_while(|c| c.is_comment()).count() };
    let trailing: Vec<Child> = node.children.drain(node.children.len() - trail..).collect();
    out.extend(node.children.drain(..lead));
    out.push(Child::Node(node));
    out.extend(trailing);
}

/// What the formatter must keep: the rules, names, numbers and literals in order
/// (statement separators and commas aside), and the comments in order.
#[derive(Debug, PartialEq)]
pub(crate) struct Meaning {
    /// (depth, rule, text) in pre-order; text is empty for an inner node.
    pub shape: Vec<(usize, Option<Rule>, String)>,
    /// Every comment's text.
    pub comments: Vec<String>,
}

/// The [`Meaning`] of a tree.
pub(crate) fn meaning(root: &Node) -> Meaning {
    fn walk(n: &Node, depth: usize, m: &mut Meaning) {
        m.shape.push((depth, n.rule, String::new()));
        for c in &n.children {
            match c {
                Child::Node(inner) => walk(inner, depth + 1, m),
                Child::Tok(t) if t.is_comment() => m.comments.push(t.text.clone()),
                Child::Tok(t) if t.is(",") || t.is(";") => {}
                Child::Tok(t) => {
                    let rule = match t.kind {
                        TokenKind::Leaf(r) => Some(r),
                        _ => None,
                    };
                    m.shape.push((depth + 1, rule, t.text.clone()));
                }
            }
        }
    }
    let mut m = Meaning { shape: Vec::new(), comments: Vec::new() };
    walk(root, 0, &mut m);
    m
}
