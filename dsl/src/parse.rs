//! Source text -> [`ast::File`] with the pest grammar `wing.pest`.
//!
//! The file is parsed one top-level declaration at a time: after a syntax error
//! the parser skips to the next line that starts with a declaration keyword and
//! goes on, so independent syntax errors are all reported in one run. Before pest
//! runs, the nesting depth of brackets is checked (a bounded parser stack), and
//! the file size is bounded.

use crate::ast::*;
use crate::diagnostics::Diagnostic;
use crate::model::Span;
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
fn next_decl_line(src: &str, after: usize, from: usize) -> usize {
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
    // Detailed parse attempts give the literal tokens for "expected ..." messages.
    pest::set_error_detail(true);
    let mut pos = skip_trivia(src, 0);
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
                let mut conv = Converter { offset: pos, diags: &mut *diags };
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

/// Converts pest pairs to the AST, adding diagnostics for bad literals.
struct Converter<'d> {
    offset: usize,
    diags: &'d mut Vec<Diagnostic>,
}

impl Converter<'_> {
    fn ident(&self, p: Pair<'_, Rule>) -> Ident {
        Ident { name: p.as_str().to_string(), span: span(&p, self.offset) }
    }

    fn item(&mut self, item: Pair<'_, Rule>) -> Option<Decl> {
        let sp = span(&item, self.offset);
        let inner = item.into_inner().next()?;
        let rule = inner.as_rule();
        let mut parts = inner.into_inner().filter(|p| !matches!(p.as_rule(), Rule::kw_mirror));
        let kind = match rule {
            Rule::model_decl => {
                parts.next();
                DeclKind::Model(self.ident(parts.next()?))
            }
            Rule::param_decl | Rule::tunable_decl => {
                parts.next();
                let name = self.ident(parts.next()?);
                let value = self.expr_unit(parts.next()?);
                DeclKind::Param { tunable: rule == Rule::tunable_decl, name, value }
            }
            Rule::body_block => {
                parts.next();
                DeclKind::Body(self.block(parts.next()?))
            }
            Rule::wing_block => {
                parts.next();
                let name = self.ident(parts.next()?);
                DeclKind::Wing { name, block: self.block(parts.next()?) }
            }
            Rule::wing_mirror => {
                parts.next();
                let name = self.ident(parts.next()?);
                DeclKind::Mirror { name, of: self.ident(parts.next()?) }
            }
            Rule::gait_block => {
                parts.next();
                DeclKind::Gait(self.block(parts.next()?))
            }
            _ => return None,
        };
        Some(Decl { kind, span: sp })
    }

    fn block(&mut self, p: Pair<'_, Rule>) -> Block {
        let sp = span(&p, self.offset);
        let fields = p
            .into_inner()
            .filter(|f| f.as_rule() == Rule::field)
            .filter_map(|f| {
                let fsp = span(&f, self.offset);
                let mut it = f.into_inner();
                let name = self.ident(it.next()?);
                let value = self.value(it.next()?);
                Some(Field { name, value, span: fsp })
            })
            .collect();
        Block { fields, span: sp }
    }

    fn value(&mut self, p: Pair<'_, Rule>) -> Value {
        let sp = span(&p, self.offset);
        let kind = match p.as_rule() {
            Rule::range => {
                let mut it = p.into_inner();
                match (it.next(), it.next()) {
                    (Some(a), Some(b)) => ValueKind::Range(self.expr_unit(a), self.expr_unit(b)),
                    _ => ValueKind::Expr(ExprUnit {
                        expr: Expr { kind: ExprKind::Invalid, span: sp },
                        unit: None,
                        span: sp,
                    }),
                }
            }
            Rule::tuple => ValueKind::Tuple(p.into_inner().map(|e| self.element(e)).collect()),
            Rule::shape => {
                let mut it = p.into_inner();
                let name = it.next().map(|n| self.ident(n)).unwrap_or(Ident { name: String::new(), span: sp });
                ValueKind::Shape(name, it.map(|e| self.element(e)).collect())
            }
            _ => ValueKind::Expr(self.expr_unit(p)),
        };
        Value { kind, span: sp }
    }

    fn element(&mut self, p: Pair<'_, Rule>) -> Element {
        if p.as_rule() == Rule::labeled {
            let sp = span(&p, self.offset);
            let mut it = p.into_inner();
            let label = it.next().map(|l| self.ident(l));
            let value = it.next().map(|v| self.value(v)).unwrap_or(Value {
                kind: ValueKind::Expr(ExprUnit {
                    expr: Expr { kind: ExprKind::Invalid, span: sp },
                    unit: None,
                    span: sp,
                }),
                span: sp,
            });
            Element { label, value }
        } else {
            Element { label: None, value: self.value(p) }
        }
    }

    fn expr_unit(&mut self, p: Pair<'_, Rule>) -> ExprUnit {
        let sp = span(&p, self.offset);
        let mut it = p.into_inner();
        let expr = match it.next() {
            Some(e) => self.expr(e),
            None => Expr { kind: ExprKind::Invalid, span: sp },
        };
        let unit = it.next().map(|u| self.unit(u));
        let mut count = 0usize;
        count_nodes(&expr, &mut count);
        if count > MAX_EXPR_NODES {
            self.diags.push(Diagnostic::new(
                format!("expression too long: {count} terms (the limit is {MAX_EXPR_NODES})"),
                expr.span,
                "this expression",
            ));
            return ExprUnit { expr: Expr { kind: ExprKind::Invalid, span: expr.span }, unit, span: sp };
        }
        ExprUnit { expr, unit, span: sp }
    }

    fn unit(&mut self, p: Pair<'_, Rule>) -> UnitExpr {
        let sp = span(&p, self.offset);
        let mut factors = Vec::new();
        let mut divide = false;
        for q in p.into_inner().flat_map(|e| e.into_inner()) {
            match q.as_rule() {
                Rule::unit_op => divide = q.as_str() == "/",
                Rule::unit_factor => {
                    let fsp = span(&q, self.offset);
                    let mut it = q.into_inner();
                    let name = it.next().and_then(|n| (n.as_rule() == Rule::unit_name).then(|| n.as_str().to_string()));
                    let exponent = match it.next() {
                        Some(e) => match e.as_str().parse::<i32>() {
                            Ok(v) if v.abs() <= 1000 => v,
                            _ => {
                                self.diags.push(Diagnostic::new(
                                    format!("unit exponent `{}` is too large", e.as_str()),
                                    span(&e, self.offset),
                                    "exponent",
                                ));
                                1
                            }
                        },
                        None => 1,
                    };
                    factors.push((divide, UnitFactor { name, exponent, span: fsp }));
                }
                _ => {}
            }
        }
        UnitExpr { factors, span: sp }
    }

    fn number(&mut self, p: &Pair<'_, Rule>) -> ExprKind {
        let text = p.as_str();
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => ExprKind::Num(v),
            Ok(_) => {
                self.diags.push(Diagnostic::new(
                    format!("number `{text}` is too large to be represented"),
                    span(p, self.offset),
                    "not a finite number",
                ));
                ExprKind::Invalid
            }
            Err(_) => {
                self.diags.push(
                    Diagnostic::new(format!("invalid number `{text}`"), span(p, self.offset), "not a number")
                        .with_note("help: numbers look like `12`, `0.5` or `1e-3`"),
                );
                ExprKind::Invalid
            }
        }
    }

    fn expr(&mut self, p: Pair<'_, Rule>) -> Expr {
        let sp = span(&p, self.offset);
        match p.as_rule() {
            Rule::expr | Rule::product => {
                let mut it = p.into_inner();
                let Some(first) = it.next() else { return Expr { kind: ExprKind::Invalid, span: sp } };
                let mut acc = self.expr(first);
                while let (Some(op), Some(rhs)) = (it.next(), it.next()) {
                    let op = match op.as_str() {
                        "+" => BinOp::Add,
                        "-" => BinOp::Sub,
                        "*" => BinOp::Mul,
                        _ => BinOp::Div,
                    };
                    let rhs = self.expr(rhs);
                    let s = Span { start: acc.span.start, end: rhs.span.end };
                    acc = Expr { kind: ExprKind::Bin(op, Box::new(acc), Box::new(rhs)), span: s };
                }
                acc
            }
            Rule::unary | Rule::pow_arg => {
                // `- - x` is `x`: only the parity of the minus signs matters, and keeping
                // one node bounds the tree's depth however many signs are written.
                let mut negs = 0usize;
                let mut inner = None;
                for q in p.into_inner() {
                    if q.as_rule() == Rule::neg {
                        negs += 1;
                    } else {
                        inner = Some(self.expr(q));
                    }
                }
                let e = inner.unwrap_or(Expr { kind: ExprKind::Invalid, span: sp });
                if negs % 2 == 1 {
                    Expr { kind: ExprKind::Neg(Box::new(e)), span: sp }
                } else {
                    e
                }
            }
            Rule::power => {
                let mut it = p.into_inner();
                let Some(base) = it.next() else { return Expr { kind: ExprKind::Invalid, span: sp } };
                let base = self.expr(base);
                match it.next() {
                    Some(exp) => {
                        let exp = self.expr(exp);
                        Expr { kind: ExprKind::Bin(BinOp::Pow, Box::new(base), Box::new(exp)), span: sp }
                    }
                    None => base,
                }
            }
            Rule::paren => match p.into_inner().next() {
                // Parentheses only group; the span of the group is kept for messages.
                Some(e) => Expr { kind: self.expr(e).kind, span: sp },
                None => Expr { kind: ExprKind::Invalid, span: sp },
            },
            Rule::call => {
                let mut it = p.into_inner();
                match (it.next(), it.next()) {
                    (Some(name), Some(arg)) => {
                        let name = self.ident(name);
                        Expr { kind: ExprKind::Call(name, Box::new(self.expr(arg))), span: sp }
                    }
                    _ => Expr { kind: ExprKind::Invalid, span: sp },
                }
            }
            Rule::quantity => {
                let mut it = p.into_inner();
                match (it.next(), it.next()) {
                    (Some(n), Some(u)) => {
                        let kind = match self.number(&n) {
                            ExprKind::Num(v) => ExprKind::Quantity(v, self.unit(u)),
                            other => other,
                        };
                        Expr { kind, span: sp }
                    }
                    _ => Expr { kind: ExprKind::Invalid, span: sp },
                }
            }
            Rule::number => Expr { kind: self.number(&p), span: sp },
            Rule::ident => Expr { kind: ExprKind::Ref(p.as_str().to_string()), span: sp },
            _ => Expr { kind: ExprKind::Invalid, span: sp },
        }
    }
}

/// Counts the nodes of an expression (bounded recursion: the tree is at most as deep as the bracket nesting
/// times the few levels of one precedence climb, plus the left spine, which is walked in a loop).
fn count_nodes(e: &Expr, n: &mut usize) {
    let mut cur = e;
    loop {
        *n += 1;
        if *n > MAX_EXPR_NODES {
            return;
        }
        match &cur.kind {
            ExprKind::Bin(_, a, b) => {
                count_nodes(b, n);
                cur = a;
            }
            ExprKind::Neg(a) | ExprKind::Call(_, a) => cur = a,
            _ => return,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_ok(src: &str) -> File {
        let mut d = Vec::new();
        let p = parse(src, &mut d);
        assert!(d.is_empty(), "{d:?}");
        p.file
    }

    fn parse_err(src: &str) -> Vec<Diagnostic> {
        let mut d = Vec::new();
        parse(src, &mut d);
        assert!(!d.is_empty(), "expected a syntax error in {src:?}");
        d
    }

    #[test]
    fn precedence_and_associativity() {
        let f = parse_ok("param a = 1 - 2 - 3 * 4 ^ 2\n");
        let DeclKind::Param { value, .. } = &f.decls[0].kind else { panic!("not a param") };
        // ((1 - 2) - (3 * (4 ^ 2)))
        let ExprKind::Bin(BinOp::Sub, l, r) = &value.expr.kind else { panic!("{:?}", value.expr) };
        assert!(matches!(l.kind, ExprKind::Bin(BinOp::Sub, _, _)));
        let ExprKind::Bin(BinOp::Mul, _, p) = &r.kind else { panic!("{r:?}") };
        assert!(matches!(p.kind, ExprKind::Bin(BinOp::Pow, _, _)));
    }

    #[test]
    fn unary_minus_binds_looser_than_power() {
        let f = parse_ok("param a = -2^2");
        let DeclKind::Param { value, .. } = &f.decls[0].kind else { panic!() };
        let ExprKind::Neg(inner) = &value.expr.kind else { panic!("{:?}", value.expr) };
        assert!(matches!(inner.kind, ExprKind::Bin(BinOp::Pow, _, _)));
    }

    #[test]
    fn trailing_unit_belongs_to_the_declaration() {
        let f = parse_ok("tunable v_y = 2 [1/s] * l_b [m/s]");
        let DeclKind::Param { tunable: true, value, .. } = &f.decls[0].kind else { panic!() };
        assert_eq!(value.unit.as_ref().map(|u| u.normalized()), Some("m/s".to_string()));
        let ExprKind::Bin(BinOp::Mul, l, _) = &value.expr.kind else { panic!() };
        let ExprKind::Quantity(2.0, u) = &l.kind else { panic!("{l:?}") };
        assert_eq!(u.normalized(), "1/s");
        // A unit at the end of a declaration is the declaration's, even after a number.
        let f = parse_ok("param x = 2 * 3 [kg / m^3]");
        let DeclKind::Param { value, .. } = &f.decls[0].kind else { panic!() };
        assert_eq!(value.unit.as_ref().map(|u| u.normalized()), Some("kg/m^3".to_string()));
    }

    #[test]
    fn blocks_values_and_separators() {
        let f = parse_ok(
            "model m\nbody { size = (1, 2, 3); rotation = free\n translation = (y) }\n\
             wing r { planform = polygon((0, -1), (0, 1), (2, 0)) stiffness = (span: k, chord: 2*k) }\n\
             wing l = mirror(r)\ngait { search = 0.2 .. 50 [rad/s] }",
        );
        assert_eq!(f.decls.len(), 5);
        let DeclKind::Body(b) = &f.decls[1].kind else { panic!() };
        assert_eq!(b.fields.len(), 3);
        assert!(matches!(b.fields[0].value.kind, ValueKind::Tuple(ref t) if t.len() == 3));
        assert!(matches!(b.fields[2].value.kind, ValueKind::Expr(ref e) if e.expr.kind == ExprKind::Ref("y".into())));
        let DeclKind::Wing { block, .. } = &f.decls[2].kind else { panic!() };
        let ValueKind::Shape(name, pts) = &block.fields[0].value.kind else { panic!() };
        assert_eq!((name.name.as_str(), pts.len()), ("polygon", 3));
        let ValueKind::Tuple(st) = &block.fields[1].value.kind else { panic!() };
        assert_eq!(st[1].label.as_ref().map(|l| l.name.as_str()), Some("chord"));
        assert!(matches!(f.decls[3].kind, DeclKind::Mirror { ref of, .. } if of.name == "r"));
        let DeclKind::Gait(g) = &f.decls[4].kind else { panic!() };
        assert!(matches!(g.fields[0].value.kind, ValueKind::Range(_, ref hi) if hi.unit.is_some()));
    }

    #[test]
    fn spans_point_into_the_source() {
        let src = "model m\nparam rho = 1000 [kg/m^3]";
        let f = parse_ok(src);
        let DeclKind::Param { name, value, .. } = &f.decls[1].kind else { panic!() };
        assert_eq!(&src[name.span.start..name.span.end], "rho");
        assert_eq!(&src[value.span.start..value.span.end], "1000 [kg/m^3]");
        // Trailing whitespace and comments are not part of a span.
        let src = "body {\n  spacing = d   # lattice spacing\n  # more\n  mass = 2\n}";
        let f = parse_ok(src);
        let DeclKind::Body(b) = &f.decls[0].kind else { panic!() };
        let v = b.fields[0].value.span;
        assert_eq!(&src[v.start..v.end], "d");
        assert_eq!(&src[b.fields[0].span.start..b.fields[0].span.end], "spacing = d");
    }

    #[test]
    fn syntax_errors_say_what_was_expected() {
        let d = parse_err("model m\nparam a = 1 +\nparam b = 2");
        assert_eq!(d.len(), 1);
        assert!(d[0].message.contains("expected an expression"), "{}", d[0].message);
        let d = parse_err("model m\nbody { size = (1, 2, 3) ");
        assert!(d[0].message.contains("`}`"), "{}", d[0].message);
        assert!(d[0].message.contains("found end of file"), "{}", d[0].message);
    }

    #[test]
    fn several_syntax_errors_are_reported() {
        let d = parse_err("model m\nparam a = = 1\nparam b = 2\nparam c = (1\nparam d = 3 +* 4\n");
        assert_eq!(d.len(), 3, "{d:?}");
    }

    #[test]
    fn bad_numbers_are_reported_as_numbers() {
        let d = parse_err("param a = 1e");
        assert!(d[0].message.contains("invalid number `1e`"), "{}", d[0].message);
        let d = parse_err("param a = 1e999");
        assert!(d[0].message.contains("too large"), "{}", d[0].message);
    }

    #[test]
    fn deep_nesting_is_refused_before_parsing() {
        let src = format!("param a = {}1{}", "(".repeat(100_000), ")".repeat(100_000));
        let d = parse_err(&src);
        assert!(d[0].message.contains("nested too deeply"));
        let ok = format!("param a = {}1{}", "(".repeat(MAX_NESTING), ")".repeat(MAX_NESTING));
        parse_ok(&ok);
    }

    #[test]
    fn long_expressions_are_bounded() {
        let src = format!("param a = 1{}", " + 1".repeat(MAX_EXPR_NODES));
        let d = parse_err(&src);
        assert!(d[0].message.contains("expression too long"), "{}", d[0].message);
    }

    #[test]
    fn power_does_not_chain() {
        parse_err("param a = 2^2^2");
        parse_ok("param a = 2^(2^2)");
        parse_ok("param a = 2^-1");
    }
}
