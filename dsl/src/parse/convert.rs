//! Pest pairs to the AST: spans, number literals and the bound on expression size.

use super::{span, Rule, MAX_EXPR_NODES};
use crate::ast::*;
use crate::diagnostics::Diagnostic;
use crate::model::Span;
use pest::iterators::Pair;

/// Converts pest pairs to the AST, adding diagnostics for bad literals.
pub(super) struct Converter<'d> {
    pub(super) offset: usize,
    pub(super) diags: &'d mut Vec<Diagnostic>,
    /// Binary operations built so far in the current expression. A chain stops growing
    /// past the limit, so that a too-long expression is never built whole: its
    /// left-leaning tree, one level a term, would overflow the stack when dropped.
    pub(super) operations: usize,
}

impl Converter<'_> {
    fn ident(&self, p: Pair<'_, Rule>) -> Ident {
        Ident { name: p.as_str().to_string(), span: span(&p, self.offset) }
    }

    pub(super) fn item(&mut self, item: Pair<'_, Rule>) -> Option<Decl> {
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
        self.operations = 0;
        let expr = match it.next() {
            Some(e) => self.expr(e),
            None => Expr { kind: ExprKind::Invalid, span: sp },
        };
        let unit = it.next().map(|u| self.unit(u));
        let mut count = 0usize;
        count_nodes(&expr, &mut count);
        if count > MAX_EXPR_NODES {
            self.diags.push(Diagnostic::new(
                format!("expression too long: more than {MAX_EXPR_NODES} terms"),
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
            Rule::expr => {
                let mut it = p.into_inner();
                let Some(first) = it.next() else { return Expr { kind: ExprKind::Invalid, span: sp } };
                let lhs = self.expr(first);
                match (it.next(), it.next()) {
                    (Some(op), Some(rhs)) => {
                        let op = CmpOp::from_symbol(op.as_str()).unwrap_or(CmpOp::Lt);
                        let rhs = self.expr(rhs);
                        Expr { kind: ExprKind::Cmp(op, Box::new(lhs), Box::new(rhs)), span: sp }
                    }
                    _ => lhs,
                }
            }
            Rule::sum | Rule::product => {
                let mut it = p.into_inner();
                let Some(first) = it.next() else { return Expr { kind: ExprKind::Invalid, span: sp } };
                let mut acc = self.expr(first);
                // past the limit the rest is not built (expr_unit reports it)
                while let (true, Some(op), Some(rhs)) = (self.operations <= MAX_EXPR_NODES, it.next(), it.next()) {
                    self.operations += 1;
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
                let Some(name) = it.next() else { return Expr { kind: ExprKind::Invalid, span: sp } };
                let name = self.ident(name);
                let args: Vec<Expr> = it.map(|a| self.expr(a)).collect();
                if args.is_empty() {
                    return Expr { kind: ExprKind::Invalid, span: sp };
                }
                Expr { kind: ExprKind::Call(name, args), span: sp }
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
            ExprKind::Bin(_, a, b) | ExprKind::Cmp(_, a, b) => {
                count_nodes(b, n);
                cur = a;
            }
            ExprKind::Call(_, args) => {
                let Some((first, rest)) = args.split_first() else { return };
                for a in rest {
                    count_nodes(a, n);
                }
                cur = first;
            }
            ExprKind::Neg(a) => cur = a,
            _ => return,
        }
    }
}
