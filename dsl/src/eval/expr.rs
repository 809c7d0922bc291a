//! Expressions and the unit rule: values with dimensions, folded `param`s and
//! symbolic `tunable`s.

use super::builtins::Builtin;
use super::{Evaluator, MakeNode, Reported, Val, R};
use crate::ast::{BinOp, Expr, ExprKind, ExprUnit, Ident, UnitExpr};
use crate::diagnostics::Diagnostic;
use crate::model::{Func, ParamExpr, Span};
use crate::resolve::{for_each_ref, hint};
use crate::units::{eval_unit, unit_hint, Dim, Rational, UnitError};

/// Most declarations pointed at by one unit error (the rest would only add noise).
const MAX_DECLARATION_LABELS: usize = 3;

impl Evaluator<'_, '_> {
    /// Evaluates an expression.
    pub fn expr(&mut self, e: &Expr) -> R<Val> {
        match &e.kind {
            ExprKind::Invalid => Err(Reported),
            ExprKind::Num(x) => Ok(Val::num(*x, Dim::NONE)),
            ExprKind::Quantity(x, u) => {
                let (scale, dim) = self.unit(u)?;
                let v = Val { hz: mentions_hz(u), ..Val::num(x * scale, dim) };
                self.finite(v, e.span, "this number")
            }
            ExprKind::Ref(name) => self.reference(name, e.span),
            ExprKind::Neg(a) => {
                let v = self.expr(a)?;
                Ok(match v.expr {
                    None => Val { value: -v.value, ..v },
                    Some(x) => Val { value: -v.value, expr: Some(ParamExpr::Neg(Box::new(x))), size: v.size + 1, ..v },
                })
            }
            ExprKind::Bin(op, a, b) => {
                let (l, r) = (self.expr(a), self.expr(b));
                let (l, r) = (l?, r?);
                self.binary(*op, &l, &r, a, b, e.span)
            }
            ExprKind::Call(name, args) => self.call(name, args, e.span),
            ExprKind::Cmp(_, a, b) => {
                let _ = (self.expr(a), self.expr(b));
                Err(self.stray_comparison(e.span))
            }
        }
    }

    /// A function call `NAME(ARG, ...)`.
    fn call(&mut self, name: &Ident, args: &[Expr], span: Span) -> R<Val> {
        if let Some(b) = Builtin::from_name(&name.name) {
            return self.builtin(b, name, args, span);
        }
        let Some(func) = Func::from_name(&name.name) else {
            let mut d = Diagnostic::new(format!("unknown function `{}`", name.name), name.span, "not a function");
            let names = Func::ALL.iter().map(|f| f.name()).chain(Builtin::NAMES);
            d = d.with_note(hint(&name.name, names).unwrap_or_else(|| {
                "help: the functions are sqrt, sin, cos, tan, exp, ln, abs, min, max and select".to_string()
            }));
            for a in args {
                let _ = self.expr(a);
            }
            return Err(self.err(d));
        };
        let [arg] = args else {
            return Err(self.err(Diagnostic::new(
                format!("`{}` takes one argument, found {}", func.name(), args.len()),
                span,
                "wrong number of arguments",
            )));
        };
        let v = self.expr(arg)?;
        let dim = match func {
            Func::Sqrt => v.dim.pow(Rational { num: 1, den: 2 }).ok_or_else(|| self.dim_overflow(arg.span))?,
            Func::Abs => v.dim,
            _ => {
                if !v.dim.is_none() {
                    let mut d = Diagnostic::new(
                        format!("`{}` needs a dimensionless argument, found [{}]", func.name(), v.dim),
                        arg.span,
                        format!("has dimension [{}]", v.dim),
                    );
                    d.labels.extend(self.declaration_labels(&[arg]));
                    return Err(self.err(d));
                }
                Dim::NONE
            }
        };
        let value = func.apply(v.value);
        if !v.pos && (!value.is_finite() || (func == Func::Sqrt && v.value < 0.0)) {
            return Err(self.err(Diagnostic::new(
                format!("`{}` of {} is not a finite real number", func.name(), v.value),
                span,
                "outside the function's domain",
            )));
        }
        Ok(match v.expr {
            None => Val { value, dim, ..v },
            Some(x) => Val { value, dim, expr: Some(ParamExpr::Func(func, Box::new(x))), size: v.size + 1, ..v },
        })
    }

    fn reference(&mut self, name: &str, span: Span) -> R<Val> {
        if let Some(v) = self.coordinate(name, span) {
            return v;
        }
        match self.res.index.get(name) {
            Some(&i) => self.vals[i].clone().ok_or(Reported),
            None if self.broken.iter().any(|b| b == name) => Err(Reported),
            None => {
                let mut d = Diagnostic::new(format!("unknown parameter `{name}`"), span, "not declared");
                if let Some(h) = hint(name, self.res.params.iter().map(|p| p.name.name.as_str())) {
                    d = d.with_note(h);
                }
                Err(self.err(d))
            }
        }
    }

    /// Secondary labels at the declarations of the dimensioned parameters these
    /// expressions use: a unit error at a use often comes from the unit a parameter was declared with.
    pub(super) fn declaration_labels(&self, exprs: &[&Expr]) -> Vec<(Span, String)> {
        let mut seen: Vec<usize> = Vec::new();
        for e in exprs {
            for_each_ref(e, &mut |name, _| {
                if let Some(&i) = self.res.index.get(name) {
                    let dimensioned = self.vals[i].as_ref().is_some_and(|v| !v.dim.is_none());
                    if dimensioned && !seen.contains(&i) {
                        seen.push(i);
                    }
                }
            });
        }
        seen.into_iter()
            .take(MAX_DECLARATION_LABELS)
            .map(|i| {
                let decl = &self.res.params[i];
                let span = decl.value.unit.as_ref().map_or(decl.value.span, |u| u.span);
                let dim = self.vals[i].as_ref().map(|v| v.dim.to_string()).unwrap_or_default();
                let unit = &self.units[i].text;
                let shown = if *unit == dim { format!("[{dim}]") } else { format!("[{unit}] = [{dim}]") };
                (span, format!("`{}` is declared here as {shown}", decl.name.name))
            })
            .collect()
    }

    fn binary(&mut self, op: BinOp, l: &Val, r: &Val, a: &Expr, b: &Expr, span: Span) -> R<Val> {
        let (ls, rs) = (a.span, b.span);
        match op {
            BinOp::Add | BinOp::Sub => {
                if l.dim != r.dim {
                    let verb = if op == BinOp::Add { "add" } else { "subtract" };
                    let mut labels = vec![(ls, format!("this is [{}]", l.dim)), (rs, format!("this is [{}]", r.dim))];
                    labels.extend(self.declaration_labels(&[a, b]));
                    return Err(self.err(Diagnostic {
                        message: format!("cannot {verb} [{}] and [{}]", l.dim, r.dim),
                        labels,
                        notes: vec!["help: both sides of `+` and `-` must have the same dimension".into()],
                    }));
                }
                let (value, f): (f64, MakeNode) = if op == BinOp::Add {
                    (l.value + r.value, ParamExpr::Add)
                } else {
                    (l.value - r.value, ParamExpr::Sub)
                };
                let v = self.combine(l, r, value, l.dim, span, f)?;
                self.finite(v, span, "the result")
            }
            BinOp::Mul => {
                let dim = l.dim.mul(&r.dim).ok_or_else(|| self.dim_overflow(span))?;
                let v = self.combine(l, r, l.value * r.value, dim, span, ParamExpr::Mul)?;
                self.finite(v, span, "the product")
            }
            BinOp::Div => {
                if !r.pos && r.value == 0.0 {
                    let label = if r.expr.is_some() { "is zero at the tunables' defaults" } else { "is zero" };
                    return Err(self.err(Diagnostic::new("division by zero", rs, label)));
                }
                let dim = l.dim.div(&r.dim).ok_or_else(|| self.dim_overflow(span))?;
                let v = self.combine(l, r, l.value / r.value, dim, span, ParamExpr::Div)?;
                self.finite(v, span, "the quotient")
            }
            BinOp::Pow => {
                if !r.dim.is_none() {
                    return Err(self.err(Diagnostic::new(
                        format!("the exponent of `^` must be dimensionless, found [{}]", r.dim),
                        rs,
                        "has a dimension",
                    )));
                }
                if r.pos && !l.dim.is_none() {
                    return Err(self.err(
                        Diagnostic::new(
                            "the exponent of `^` depends on the position on the wing",
                            rs,
                            "not a constant",
                        )
                        .with_note(
                            "help: a dimensioned base needs a constant exponent, so that the result has one dimension",
                        ),
                    ));
                }
                if let Some(t) = self.first_tunable(r) {
                    return Err(self.err(
                        Diagnostic::new(format!("the exponent of `^` depends on tunable `{t}`"), rs, "not a constant")
                            .with_note(
                                "help: exponents must be constants, so that the dimension of the result is known",
                            ),
                    ));
                }
                let dim = if l.dim.is_none() {
                    Dim::NONE
                } else {
                    let Some(p) = Rational::from_f64(r.value) else {
                        return Err(self.err(Diagnostic::new(
                            format!("[{}] raised to {} has no dimension", l.dim, r.value),
                            rs,
                            "needs a simple fraction like 2 or 1/2",
                        )));
                    };
                    l.dim.pow(p).ok_or_else(|| self.dim_overflow(span))?
                };
                let value = l.value.powf(r.value);
                let v = self.combine(l, r, value, dim, span, ParamExpr::Pow)?;
                self.finite(v, span, "the power")
            }
        }
    }

    /// A unit's scale and dimension, reporting unknown atoms with a hint.
    pub(super) fn unit(&mut self, u: &UnitExpr) -> R<(f64, Dim)> {
        match eval_unit(u) {
            Ok(x) => Ok(x),
            Err(UnitError::Unknown(name, span)) => {
                let d = Diagnostic::new(format!("unknown unit `{name}`"), span, "not a unit").with_note(
                    unit_hint(&name).unwrap_or_else(|| {
                        "help: the units are m, mm, cm, kg, g, s, N, J, W, Pa, Hz, rad and 1 (as in 1/s)".to_string()
                    }),
                );
                Err(self.err(d))
            }
            Err(UnitError::Overflow(span)) => Err(self.dim_overflow(span)),
        }
    }

    /// Evaluates `EXPR [UNIT]` by the unit rule.
    pub fn expr_unit(&mut self, eu: &ExprUnit) -> R<Val> {
        let v = self.expr(&eu.expr);
        let Some(u) = &eu.unit else { return v };
        let unit = self.unit(u);
        let (v, (scale, dim)) = (v?, unit?);
        let hz = v.hz || mentions_hz(u);
        if v.dim.is_none() {
            // A dimensionless expression is read in the unit.
            let value = v.value * scale;
            let scaled = match v.expr {
                None => Val { hz, ..Val::num(value, dim) },
                Some(x) if scale == 1.0 => Val { value, dim, expr: Some(x), size: v.size, hz, pos: v.pos },
                Some(x) => Val {
                    value,
                    dim,
                    expr: Some(ParamExpr::Mul(Box::new(x), Box::new(ParamExpr::Num(scale)))),
                    size: v.size + 2,
                    hz,
                    pos: v.pos,
                },
            };
            return self.finite(scaled, eu.span, "this value");
        }
        if v.dim != dim {
            let mut labels = vec![
                (eu.expr.span, format!("this has dimension [{}]", v.dim)),
                (u.span, format!("[{}] is [{dim}]", u.normalized())),
            ];
            labels.extend(self.declaration_labels(&[&eu.expr]));
            return Err(self.err(Diagnostic {
                message: format!("unit mismatch: found [{}], expected [{}]", v.dim, u.normalized()),
                labels,
                notes: vec!["help: an expression with a dimension must match the unit written after it".into()],
            }));
        }
        Ok(Val { hz, ..v })
    }
}

/// True when a unit uses the atom `Hz` (cycles per second, not radians per second).
pub(super) fn mentions_hz(u: &UnitExpr) -> bool {
    u.factors.iter().any(|(_, f)| f.name.as_deref() == Some(crate::units::HERTZ))
}

/// True when a unit is exactly `[Hz]`.
pub(super) fn is_hz(u: &UnitExpr) -> bool {
    matches!(u.factors.as_slice(), [(false, f)] if f.exponent == 1 && f.name.as_deref() == Some(crate::units::HERTZ))
}
