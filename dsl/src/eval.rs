//! Evaluation of a resolved file to the checked [`Model`]: units, dimensions,
//! folding of `param`s, symbolic `tunable`s, field checks and planform checks.
//!
//! Unit rule (docs/language.md): a trailing `[UNIT]` states the dimension of a
//! value. A dimensionless expression (for example one made only of numbers) is
//! read in that unit; any other expression must have exactly that dimension. In
//! a field without a unit a dimensionless value is read in the field's SI unit,
//! and anything else must have the field's dimension.

use crate::ast::*;
use crate::diagnostics::Diagnostic;
use crate::model::{self, Actuation, Body, CostSpec, Func, GaitSpec, ParamExpr, Quantity, Side, Span, Wing};
use crate::resolve::{hint, Resolved};
use crate::units::{eval_unit, Dim, Rational, UnitError, ATOMS};
use std::collections::HashMap;

/// Most nodes in the expression of a quantity over tunables (the compiler recurses over it).
pub const MAX_PARAM_EXPR_NODES: usize = 4096;
/// Most vertices of a planform polygon (the self-intersection check is quadratic).
pub const MAX_POLYGON_VERTICES: usize = 4096;
/// Most lattice points a wing may have, estimated from its area (the compiler's work grows with it).
pub const MAX_MASSES_PER_WING: f64 = 1e6;

const FUNCS: [Func; 7] = [Func::Sqrt, Func::Sin, Func::Cos, Func::Tan, Func::Exp, Func::Ln, Func::Abs];

/// A value during evaluation: SI value at the tunables' defaults, dimension, and
/// the expression over tunables (`None` when it is a plain number).
#[derive(Clone, Debug, PartialEq)]
pub struct Val {
    /// Value in SI units at the default tunable values.
    pub value: f64,
    /// Dimension.
    pub dim: Dim,
    /// Expression over tunables; `None` when constant.
    pub expr: Option<ParamExpr>,
    /// Node count of `expr` (1 when constant).
    pub size: usize,
}

impl Val {
    fn num(value: f64, dim: Dim) -> Val {
        Val { value, dim, expr: None, size: 1 }
    }

    fn pexpr(&self) -> ParamExpr {
        self.expr.clone().unwrap_or(ParamExpr::Num(self.value))
    }

    /// The value as a model quantity.
    pub fn quantity(&self) -> Quantity {
        Quantity { value: self.value, expr: self.pexpr() }
    }
}

/// Evaluation failed; the reason is already in the diagnostics.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reported;

type R<T> = Result<T, Reported>;

/// A constructor of a binary [`ParamExpr`] node.
type MakeNode = fn(Box<ParamExpr>, Box<ParamExpr>) -> ParamExpr;

/// The dimension a field expects, with its unit as shown in messages.
#[derive(Clone, Copy, Debug)]
pub struct FieldUnit {
    /// The dimension.
    pub dim: Dim,
    /// How the unit is written, e.g. `N*s/m`.
    pub text: &'static str,
}

const U_M: FieldUnit = FieldUnit { dim: Dim::new(0, 1, 0), text: "m" };
const U_KG: FieldUnit = FieldUnit { dim: Dim::new(1, 0, 0), text: "kg" };
const U_DENSITY: FieldUnit = FieldUnit { dim: Dim::new(1, -3, 0), text: "kg/m^3" };
const U_INERTIA: FieldUnit = FieldUnit { dim: Dim::new(1, 2, 0), text: "kg*m^2" };
const U_DRAG: FieldUnit = FieldUnit { dim: Dim::new(1, 0, -1), text: "N*s/m" };
const U_STIFF: FieldUnit = FieldUnit { dim: Dim::new(1, 2, -2), text: "N*m/rad" };
const U_VEL: FieldUnit = FieldUnit { dim: Dim::new(0, 1, -1), text: "m/s" };
const U_FREQ: FieldUnit = FieldUnit { dim: Dim::new(0, 0, -1), text: "rad/s" };

/// The evaluator's state: parameter values and the diagnostics sink.
pub struct Evaluator<'a, 'd> {
    res: &'a Resolved<'a>,
    vals: Vec<Option<Val>>,
    units: Vec<String>,
    tunable_of: Vec<Option<usize>>,
    tunables: Vec<model::Tunable>,
    broken: &'a [String],
    diags: &'d mut Vec<Diagnostic>,
}

impl<'a, 'd> Evaluator<'a, 'd> {
    /// Evaluates every parameter in dependency order.
    pub fn new(res: &'a Resolved<'a>, broken: &'a [String], diags: &'d mut Vec<Diagnostic>) -> Self {
        let n = res.params.len();
        let mut tunable_of = vec![None; n];
        let mut count = 0;
        for (i, p) in res.params.iter().enumerate() {
            if p.tunable {
                tunable_of[i] = Some(count);
                count += 1;
            }
        }
        let mut ev = Evaluator {
            res,
            vals: vec![None; n],
            units: vec![String::new(); n],
            tunable_of,
            tunables: Vec::with_capacity(count),
            broken,
            diags,
        };
        for &i in &res.order {
            let p = &res.params[i];
            if !p.ok {
                continue;
            }
            let Ok(v) = ev.expr_unit(p.value) else { continue };
            let unit = match &p.value.unit {
                Some(u) => u.normalized(),
                None if v.dim.is_none() => String::new(),
                None => v.dim.to_string(),
            };
            ev.units[i] = unit;
            if p.tunable {
                if let Some(t) = ev.first_tunable(&v) {
                    let msg = format!("the default of tunable `{}` depends on tunable `{t}`", p.name.name);
                    ev.diags.push(Diagnostic::new(msg, p.value.span, "not a constant").with_note(
                        "help: a tunable's default must be a constant; tunables are independent at run time",
                    ));
                    continue;
                }
                let t = ev.tunable_of[i].unwrap_or(0);
                ev.vals[i] = Some(Val { value: v.value, dim: v.dim, expr: Some(ParamExpr::Tunable(t)), size: 1 });
            } else {
                ev.vals[i] = Some(v);
            }
        }
        // Tunables are numbered in declaration order.
        for (i, p) in res.params.iter().enumerate() {
            if let (Some(_), Some(v)) = (ev.tunable_of[i], ev.vals[i].as_ref()) {
                ev.tunables.push(model::Tunable {
                    name: p.name.name.clone(),
                    default: v.value,
                    unit: ev.units[i].clone(),
                });
            }
        }
        ev
    }

    /// Every parameter with its value and unit, in declaration order (those that evaluated).
    pub fn param_infos(&self) -> Vec<model::ParamInfo> {
        self.res
            .params
            .iter()
            .enumerate()
            .filter_map(|(i, p)| {
                let v = self.vals[i].as_ref()?;
                Some(model::ParamInfo {
                    name: p.name.name.clone(),
                    value: v.value,
                    unit: self.units[i].clone(),
                    tunable: p.tunable,
                })
            })
            .collect()
    }

    /// The tunables, numbered as `ParamExpr::Tunable` indexes them.
    pub fn tunables(&self) -> Vec<model::Tunable> {
        self.tunables.clone()
    }

    /// Adds a diagnostic found outside the evaluator (declaration-level checks).
    pub fn report(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    fn err(&mut self, d: Diagnostic) -> Reported {
        self.diags.push(d);
        Reported
    }

    /// The name of the first tunable an expression depends on.
    fn first_tunable(&self, v: &Val) -> Option<String> {
        fn find(e: &ParamExpr) -> Option<usize> {
            match e {
                ParamExpr::Num(_) => None,
                ParamExpr::Tunable(i) => Some(*i),
                ParamExpr::Add(a, b)
                | ParamExpr::Sub(a, b)
                | ParamExpr::Mul(a, b)
                | ParamExpr::Div(a, b)
                | ParamExpr::Pow(a, b) => find(a).or_else(|| find(b)),
                ParamExpr::Neg(a) | ParamExpr::Func(_, a) => find(a),
            }
        }
        let t = find(v.expr.as_ref()?)?;
        // Tunables are numbered by declaration order among the tunable parameters.
        let names: Vec<&str> = self.res.params.iter().filter(|p| p.tunable).map(|p| p.name.name.as_str()).collect();
        Some(names.get(t).copied().unwrap_or("?").to_string())
    }

    /// Combines two values into an expression over tunables, bounded in size.
    fn combine(&mut self, a: &Val, b: &Val, value: f64, dim: Dim, span: Span, f: MakeNode) -> R<Val> {
        if a.expr.is_none() && b.expr.is_none() {
            return Ok(Val::num(value, dim));
        }
        let size = a.size.saturating_add(b.size).saturating_add(1);
        if size > MAX_PARAM_EXPR_NODES {
            return Err(self.err(Diagnostic::new(
                format!("expression over tunable parameters too large (more than {MAX_PARAM_EXPR_NODES} terms)"),
                span,
                "this expression",
            )));
        }
        Ok(Val { value, dim, expr: Some(f(Box::new(a.pexpr()), Box::new(b.pexpr()))), size })
    }

    fn finite(&mut self, v: Val, span: Span, what: &str) -> R<Val> {
        if v.value.is_finite() {
            Ok(v)
        } else {
            Err(self.err(Diagnostic::new(
                format!("{what} is not a finite number ({})", v.value),
                span,
                "evaluates to a non-finite value",
            )))
        }
    }

    fn dim_overflow(&mut self, span: Span) -> Reported {
        self.err(Diagnostic::new("unit exponent out of range", span, "this dimension is too large"))
    }

    /// Evaluates an expression.
    pub fn expr(&mut self, e: &Expr) -> R<Val> {
        match &e.kind {
            ExprKind::Invalid => Err(Reported),
            ExprKind::Num(x) => Ok(Val::num(*x, Dim::NONE)),
            ExprKind::Quantity(x, u) => {
                let (scale, dim) = self.unit(u)?;
                self.finite(Val::num(x * scale, dim), e.span, "this number")
            }
            ExprKind::Ref(name) => self.reference(name, e.span),
            ExprKind::Neg(a) => {
                let v = self.expr(a)?;
                Ok(match v.expr {
                    None => Val::num(-v.value, v.dim),
                    Some(x) => {
                        Val { value: -v.value, dim: v.dim, expr: Some(ParamExpr::Neg(Box::new(x))), size: v.size + 1 }
                    }
                })
            }
            ExprKind::Bin(op, a, b) => {
                let (l, r) = (self.expr(a), self.expr(b));
                let (l, r) = (l?, r?);
                self.binary(*op, &l, &r, a.span, b.span, e.span)
            }
            ExprKind::Call(name, arg) => {
                let Some(func) = FUNCS.iter().copied().find(|f| f.name() == name.name) else {
                    let mut d =
                        Diagnostic::new(format!("unknown function `{}`", name.name), name.span, "not a function");
                    d =
                        d.with_note(hint(&name.name, FUNCS.iter().map(|f| f.name())).unwrap_or_else(|| {
                            "help: the functions are sqrt, sin, cos, tan, exp, ln and abs".to_string()
                        }));
                    let _ = self.expr(arg);
                    return Err(self.err(d));
                };
                let v = self.expr(arg)?;
                let dim = match func {
                    Func::Sqrt => v.dim.pow(Rational { num: 1, den: 2 }).ok_or_else(|| self.dim_overflow(arg.span))?,
                    Func::Abs => v.dim,
                    _ => {
                        if !v.dim.is_none() {
                            return Err(self.err(Diagnostic::new(
                                format!("`{}` needs a dimensionless argument, found [{}]", func.name(), v.dim),
                                arg.span,
                                format!("has dimension [{}]", v.dim),
                            )));
                        }
                        Dim::NONE
                    }
                };
                let value = func.apply(v.value);
                if !value.is_finite() || (func == Func::Sqrt && v.value < 0.0) {
                    return Err(self.err(Diagnostic::new(
                        format!("`{}` of {} is not a finite real number", func.name(), v.value),
                        e.span,
                        "outside the function's domain",
                    )));
                }
                Ok(match v.expr {
                    None => Val::num(value, dim),
                    Some(x) => Val { value, dim, expr: Some(ParamExpr::Func(func, Box::new(x))), size: v.size + 1 },
                })
            }
        }
    }

    fn reference(&mut self, name: &str, span: Span) -> R<Val> {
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

    fn binary(&mut self, op: BinOp, l: &Val, r: &Val, ls: Span, rs: Span, span: Span) -> R<Val> {
        match op {
            BinOp::Add | BinOp::Sub => {
                if l.dim != r.dim {
                    let verb = if op == BinOp::Add { "add" } else { "subtract" };
                    return Err(self.err(Diagnostic {
                        message: format!("cannot {verb} [{}] and [{}]", l.dim, r.dim),
                        labels: vec![(ls, format!("this is [{}]", l.dim)), (rs, format!("this is [{}]", r.dim))],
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
                if r.value == 0.0 {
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
    fn unit(&mut self, u: &UnitExpr) -> R<(f64, Dim)> {
        match eval_unit(u) {
            Ok(x) => Ok(x),
            Err(UnitError::Unknown(name, span)) => {
                let mut d = Diagnostic::new(format!("unknown unit `{name}`"), span, "not a unit");
                d = d.with_note(hint(&name, ATOMS.iter().map(|a| a.0)).unwrap_or_else(|| {
                    "help: the units are m, mm, cm, kg, g, s, N, J, W, Pa, Hz, rad and 1 (as in 1/s)".to_string()
                }));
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
        if v.dim.is_none() {
            // A dimensionless expression is read in the unit.
            let value = v.value * scale;
            let scaled = match v.expr {
                None => Val::num(value, dim),
                Some(x) if scale == 1.0 => Val { value, dim, expr: Some(x), size: v.size },
                Some(x) => Val {
                    value,
                    dim,
                    expr: Some(ParamExpr::Mul(Box::new(x), Box::new(ParamExpr::Num(scale)))),
                    size: v.size + 2,
                },
            };
            return self.finite(scaled, eu.span, "this value");
        }
        if v.dim != dim {
            return Err(self.err(Diagnostic {
                message: format!("unit mismatch: found [{}], expected [{}]", v.dim, u.normalized()),
                labels: vec![
                    (eu.expr.span, format!("this has dimension [{}]", v.dim)),
                    (u.span, format!("[{}] is [{dim}]", u.normalized())),
                ],
                notes: vec!["help: an expression with a dimension must match the unit written after it".into()],
            }));
        }
        Ok(v)
    }

    /// A scalar field value with the field's dimension (a dimensionless value is read in SI).
    fn scalar(&mut self, v: &Value, what: &str, unit: FieldUnit) -> R<Val> {
        let ValueKind::Expr(eu) = &v.kind else {
            return Err(self.err(Diagnostic::new(
                format!("`{what}` needs a single value"),
                v.span,
                "not a single value",
            )));
        };
        let val = self.expr_unit(eu)?;
        if val.dim.is_none() || val.dim == unit.dim {
            return Ok(Val { dim: unit.dim, ..val });
        }
        Err(self.err(
            Diagnostic::new(
                format!("unit mismatch: found [{}], expected [{}]", val.dim, unit.text),
                eu.span,
                format!("this has dimension [{}]", val.dim),
            )
            .with_note(format!("help: `{what}` is in [{}] = [{}]", unit.text, unit.dim)),
        ))
    }

    /// A field value that must be known at compile time (geometry).
    fn constant(&mut self, v: &Value, what: &str, unit: FieldUnit) -> R<f64> {
        let val = self.scalar(v, what, unit)?;
        if let Some(t) = self.first_tunable(&val) {
            return Err(self.err(
                Diagnostic::new(format!("`{what}` depends on tunable `{t}`"), v.span, "must be known at compile time")
                    .with_note("help: the lattice (body size, spacing, planform) is fixed when the model is compiled; declare it with `param`, not `tunable`"),
            ));
        }
        Ok(val.value)
    }

    fn positive(&mut self, x: f64, v: &Value, what: &str, strict: bool) -> R<f64> {
        if (strict && x <= 0.0) || (!strict && x < 0.0) {
            let need = if strict { "positive" } else { "zero or positive" };
            return Err(self.err(Diagnostic::new(
                format!("`{what}` must be {need}, found {x}"),
                v.span,
                format!("must be {need}"),
            )));
        }
        Ok(x)
    }

    /// A word from a list (`free`, `fixed`, ...), written as a bare name.
    fn word<'v>(&mut self, v: &'v Value, what: &str, allowed: &[&str]) -> R<&'v str> {
        if let ValueKind::Expr(ExprUnit { expr: Expr { kind: ExprKind::Ref(name), .. }, unit: None, .. }) = &v.kind {
            if allowed.contains(&name.as_str()) {
                return Ok(name);
            }
        }
        let list: Vec<String> = allowed.iter().map(|a| format!("`{a}`")).collect();
        let mut d = Diagnostic::new(format!("`{what}` must be one of {}", list.join(", ")), v.span, "not allowed here");
        if let ValueKind::Expr(ExprUnit { expr: Expr { kind: ExprKind::Ref(name), .. }, .. }) = &v.kind {
            if let Some(h) = hint(name, allowed.iter().copied()) {
                d = d.with_note(h);
            }
        }
        Err(self.err(d))
    }

    /// A tuple of exactly `n` unlabelled values.
    fn tuple<'v>(&mut self, v: &'v Value, what: &str, n: usize, names: &str) -> R<Vec<&'v Value>> {
        match &v.kind {
            ValueKind::Tuple(els) if els.len() == n && els.iter().all(|e| e.label.is_none()) => {
                Ok(els.iter().map(|e| &e.value).collect())
            }
            ValueKind::Tuple(els) if els.len() != n => Err(self.err(Diagnostic::new(
                format!("`{what}` needs {n} values {names}, found {}", els.len()),
                v.span,
                format!("expected {n} values"),
            ))),
            _ => Err(self.err(Diagnostic::new(
                format!("`{what}` needs {n} values {names}"),
                v.span,
                format!("expected a tuple {names}"),
            ))),
        }
    }

    /// A labelled pair `(a: X, b: Y)` (or one value for both when `single_ok`).
    fn labelled<'v>(&mut self, v: &'v Value, what: &str, labels: [&str; 2], single_ok: bool) -> R<[&'v Value; 2]> {
        if let ValueKind::Tuple(els) = &v.kind {
            let mut out: [Option<&Value>; 2] = [None, None];
            let mut bad = false;
            for e in els {
                let Some(l) = &e.label else {
                    bad = true;
                    continue;
                };
                match labels.iter().position(|x| *x == l.name) {
                    Some(i) if out[i].is_none() => out[i] = Some(&e.value),
                    Some(_) => {
                        self.diags.push(Diagnostic::new(
                            format!("`{}` is given twice in `{what}`", l.name),
                            l.span,
                            "again here",
                        ));
                        bad = true;
                    }
                    None => {
                        let mut d =
                            Diagnostic::new(format!("unknown label `{}` in `{what}`", l.name), l.span, "unknown label");
                        if let Some(h) = hint(&l.name, labels.iter().copied()) {
                            d = d.with_note(h);
                        }
                        self.diags.push(d);
                        bad = true;
                    }
                }
            }
            if let (Some(a), Some(b), false) = (out[0], out[1], bad) {
                return Ok([a, b]);
            }
        } else if single_ok {
            return Ok([v, v]);
        }
        Err(self.err(Diagnostic::new(
            format!("`{what}` needs `({}: ..., {}: ...)`", labels[0], labels[1]),
            v.span,
            "expected a labelled pair",
        )))
    }
}

/// The fields of one block: duplicates and unknown names are reported on construction.
struct Fields<'a> {
    map: HashMap<&'static str, &'a Field>,
    span: Span,
    block: &'static str,
}

impl<'a> Fields<'a> {
    fn new(block: &'a Block, kind: &'static str, allowed: &[&'static str], diags: &mut Vec<Diagnostic>) -> Self {
        let mut map: HashMap<&'static str, &'a Field> = HashMap::new();
        for f in &block.fields {
            let Some(&key) = allowed.iter().find(|a| **a == f.name.name) else {
                let mut d = Diagnostic::new(
                    format!("unknown field `{}` in `{kind}`", f.name.name),
                    f.name.span,
                    "unknown field",
                );
                d = d.with_note(hint(&f.name.name, allowed.iter().copied()).unwrap_or_else(|| {
                    let list: Vec<String> = allowed.iter().map(|a| format!("`{a}`")).collect();
                    format!("help: the fields of `{kind}` are {}", list.join(", "))
                }));
                diags.push(d);
                continue;
            };
            if let Some(first) = map.get(key) {
                diags.push(Diagnostic {
                    message: format!("field `{key}` is given twice"),
                    labels: vec![
                        (f.name.span, "given again here".into()),
                        (first.name.span, "first given here".into()),
                    ],
                    notes: vec![],
                });
                continue;
            }
            map.insert(key, f);
        }
        Fields { map, span: block.span, block: kind }
    }

    fn get(&self, name: &str) -> Option<&'a Value> {
        self.map.get(name).map(|f| &f.value)
    }

    fn require(&self, name: &str, diags: &mut Vec<Diagnostic>) -> Option<&'a Value> {
        let v = self.get(name);
        if v.is_none() {
            let open = Span { start: self.span.start, end: (self.span.start + 1).min(self.span.end) };
            diags.push(Diagnostic::new(format!("missing field `{name}` in `{}`", self.block), open, "in this block"));
        }
        v
    }
}

fn collect<T>(results: Vec<R<T>>) -> R<Vec<T>> {
    results.into_iter().collect()
}

impl Evaluator<'_, '_> {
    /// Evaluates a `body` block.
    pub fn body(&mut self, block: &Block) -> R<Body> {
        let f = Fields::new(
            block,
            "body",
            &["size", "density", "mass", "inertia", "drag", "rotation", "translation"],
            self.diags,
        );
        let size = match f.require("size", self.diags) {
            Some(v) => self.tuple(v, "size", 3, "(x, y, z)").and_then(|els| {
                let xs = collect(
                    els.iter()
                        .map(|e| self.constant(e, "size", U_M).and_then(|x| self.positive(x, e, "size", true)))
                        .collect(),
                )?;
                Ok([xs[0], xs[1], xs[2]])
            }),
            None => Err(Reported),
        };
        let volume = size.as_ref().map(|s| s[0] * s[1] * s[2]).unwrap_or(f64::NAN);
        let mass = match (f.get("density"), f.get("mass")) {
            (Some(_), Some(m)) => Err(self.err(Diagnostic::new(
                "give either `density` or `mass` of the body, not both",
                m.span,
                "second way to give the mass",
            ))),
            (Some(d), None) => self.scalar(d, "density", U_DENSITY).and_then(|v| {
                self.positive(v.value, d, "density", true)?;
                if size.is_err() {
                    return Err(Reported);
                }
                let vol = Val::num(volume, Dim::new(0, 3, 0));
                self.combine(&v, &vol, v.value * volume, U_KG.dim, d.span, ParamExpr::Mul)
            }),
            (None, Some(m)) => self.scalar(m, "mass", U_KG).and_then(|v| {
                self.positive(v.value, m, "mass", true)?;
                Ok(v)
            }),
            (None, None) => {
                self.diags.push(Diagnostic::new(
                    "missing field `density` or `mass` in `body`",
                    Span { start: block.span.start, end: block.span.start + 1 },
                    "in this block",
                ));
                Err(Reported)
            }
        };
        let inertia = match f.get("inertia") {
            Some(v) => self.tuple(v, "inertia", 3, "(Jx, Jy, Jz)").and_then(|els| {
                let js = collect(
                    els.iter()
                        .map(|e| {
                            self.scalar(e, "inertia", U_INERTIA).and_then(|j| {
                                self.positive(j.value, e, "inertia", true)?;
                                Ok(j.quantity())
                            })
                        })
                        .collect(),
                )?;
                Ok([js[0].clone(), js[1].clone(), js[2].clone()])
            }),
            // The uniform box of MODEL.md section 1.
            None => match (&mass, &size) {
                (Ok(m), Ok(s)) => {
                    let [w, l, h] = *s;
                    let k = [(l * l + h * h) / 12.0, (w * w + h * h) / 12.0, (w * w + l * l) / 12.0];
                    let js = collect(
                        k.iter()
                            .map(|&k| {
                                let kv = Val::num(k, Dim::new(0, 2, 0));
                                self.combine(m, &kv, m.value * k, U_INERTIA.dim, block.span, ParamExpr::Mul)
                                    .map(|v| v.quantity())
                            })
                            .collect(),
                    )?;
                    Ok([js[0].clone(), js[1].clone(), js[2].clone()])
                }
                _ => Err(Reported),
            },
        };
        let drag = match f.get("drag") {
            Some(v) => self.tuple(v, "drag", 3, "(x, y, z)").and_then(|els| {
                let ds = collect(
                    els.iter()
                        .map(|e| {
                            self.scalar(e, "drag", U_DRAG).and_then(|d| {
                                self.positive(d.value, e, "drag", false)?;
                                Ok(d.quantity())
                            })
                        })
                        .collect(),
                )?;
                Ok([ds[0].clone(), ds[1].clone(), ds[2].clone()])
            }),
            None => Ok([Quantity::constant(0.0), Quantity::constant(0.0), Quantity::constant(0.0)]),
        };
        let rotation_free = match f.get("rotation") {
            Some(v) => self.word(v, "rotation", &["free", "fixed"]).map(|w| w == "free"),
            None => Ok(true),
        };
        let free_axes = match f.get("translation") {
            Some(v) => self.axes(v),
            None => Ok([true; 3]),
        };
        Ok(Body {
            size: size?,
            mass: mass?.quantity(),
            inertia: inertia?,
            drag: drag?,
            rotation_free: rotation_free?,
            free_axes: free_axes?,
        })
    }

    fn axes(&mut self, v: &Value) -> R<[bool; 3]> {
        const AXES: [&str; 3] = ["x", "y", "z"];
        let items: Vec<&Value> = match &v.kind {
            ValueKind::Tuple(els) => els.iter().map(|e| &e.value).collect(),
            _ => {
                if let ValueKind::Expr(ExprUnit { expr: Expr { kind: ExprKind::Ref(n), .. }, .. }) = &v.kind {
                    if n == "none" {
                        return Ok([false; 3]);
                    }
                }
                vec![v]
            }
        };
        let mut free = [false; 3];
        for it in items {
            let w = self.word(it, "translation", &AXES)?;
            let i = AXES.iter().position(|a| *a == w).unwrap_or(0);
            if free[i] {
                return Err(self.err(Diagnostic::new(format!("axis `{w}` is listed twice"), it.span, "again here")));
            }
            free[i] = true;
        }
        Ok(free)
    }

    /// Evaluates a `wing NAME { ... }` block.
    pub fn wing(&mut self, name: &Ident, block: &Block) -> R<Wing> {
        let f = Fields::new(
            block,
            "wing",
            &["side", "spacing", "planform", "mass", "density", "thickness", "stiffness", "drag", "actuate"],
            self.diags,
        );
        let side = f.require("side", self.diags).ok_or(Reported).and_then(|v| {
            self.word(v, "side", &["right", "left"]).map(|w| if w == "right" { Side::Right } else { Side::Left })
        });
        let spacing = f.require("spacing", self.diags).ok_or(Reported).and_then(|v| {
            let d = self.constant(v, "spacing", U_M)?;
            self.positive(d, v, "spacing", true)
        });
        let planform = match (f.require("planform", self.diags), &spacing) {
            (Some(v), Ok(d)) => self.planform(v, *d),
            (Some(v), Err(_)) => self.planform(v, f64::NAN),
            (None, _) => Err(Reported),
        };
        let point_mass = match (f.get("mass"), f.get("density"), f.get("thickness")) {
            (Some(m), None, None) => self.scalar(m, "mass", U_KG).and_then(|v| {
                self.positive(v.value, m, "mass", true)?;
                Ok(v.quantity())
            }),
            (Some(m), _, _) => Err(self.err(Diagnostic::new(
                "give either `mass` or `density` with `thickness`, not both",
                m.span,
                "the point mass is given here",
            ))),
            (None, Some(rho), Some(t)) => {
                let rho_v = self
                    .scalar(rho, "density", U_DENSITY)
                    .and_then(|v| self.positive(v.value, rho, "density", true).map(|_| v));
                let t_v = self
                    .scalar(t, "thickness", U_M)
                    .and_then(|v| self.positive(v.value, t, "thickness", true).map(|_| v));
                let (rho_v, t_v, d) = (rho_v?, t_v?, spacing.as_ref().map_err(|_| Reported)?);
                // m_i = rho * d^2 * t_w (MODEL.md section 1).
                let area = Val::num(d * d, Dim::new(0, 2, 0));
                let ra =
                    self.combine(&rho_v, &area, rho_v.value * d * d, Dim::new(1, -1, 0), rho.span, ParamExpr::Mul)?;
                self.combine(&ra, &t_v, ra.value * t_v.value, U_KG.dim, t.span, ParamExpr::Mul).map(|v| v.quantity())
            }
            (None, Some(_), None) | (None, None, Some(_)) => {
                let at = f.get("density").or(f.get("thickness")).map_or(block.span, |v| v.span);
                Err(self.err(Diagnostic::new(
                    "`density` and `thickness` go together: the point mass is density * spacing^2 * thickness",
                    at,
                    "the other one is missing",
                )))
            }
            (None, None, None) => {
                self.diags.push(Diagnostic::new(
                    "missing field `mass` (or `density` with `thickness`) in `wing`",
                    Span { start: block.span.start, end: block.span.start + 1 },
                    "in this block",
                ));
                Err(Reported)
            }
        };
        let stiffness = f.require("stiffness", self.diags).ok_or(Reported).and_then(|v| {
            let [a, b] = self.labelled(v, "stiffness", ["span", "chord"], true)?;
            let ka = self
                .scalar(a, "stiffness", U_STIFF)
                .and_then(|k| self.positive(k.value, a, "stiffness", false).map(|_| k));
            let kb = self
                .scalar(b, "stiffness", U_STIFF)
                .and_then(|k| self.positive(k.value, b, "stiffness", false).map(|_| k));
            Ok((ka?.quantity(), kb?.quantity()))
        });
        let drag = f.require("drag", self.diags).ok_or(Reported).and_then(|v| {
            let [a, b] = self.labelled(v, "drag", ["normal", "tangential"], false)?;
            let cn = self.scalar(a, "drag", U_DRAG).and_then(|k| self.positive(k.value, a, "drag", false).map(|_| k));
            let ct = self.scalar(b, "drag", U_DRAG).and_then(|k| self.positive(k.value, b, "drag", false).map(|_| k));
            Ok((cn?.quantity(), ct?.quantity()))
        });
        let actuate = match f.get("actuate") {
            Some(v) => self.word(v, "actuate", &["spanwise", "root", "none"]).map(|w| match w {
                "root" => Actuation::Root,
                "none" => Actuation::None,
                _ => Actuation::Spanwise,
            }),
            None => Ok(Actuation::Spanwise),
        };
        let planform_span = f.get("planform").map_or(block.span, |v| v.span);
        let (planform, (stiffness_span, stiffness_chord), (drag_normal, drag_tangential)) =
            (planform?, stiffness?, drag?);
        Ok(Wing {
            name: name.name.clone(),
            side: side?,
            spacing: spacing?,
            planform,
            point_mass: point_mass?,
            stiffness_span,
            stiffness_chord,
            drag_normal,
            drag_tangential,
            actuate: actuate?,
            mirror_of: None,
            planform_span,
        })
    }

    /// A planform polygon in (span, chord) coordinates, checked (MODEL.md section 1).
    fn planform(&mut self, v: &Value, d: f64) -> R<Vec<[f64; 2]>> {
        let ValueKind::Shape(kind, args) = &v.kind else {
            return Err(self.err(Diagnostic::new(
                "`planform` must be `rectangle(span, chord)` or `polygon((sp, y), ...)`",
                v.span,
                "not a planform",
            )));
        };
        if let Some(l) = args.iter().find_map(|a| a.label.as_ref()) {
            return Err(self.err(Diagnostic::new(
                format!("unexpected label `{}` in `{}`", l.name, kind.name),
                l.span,
                "no labels here",
            )));
        }
        let pts: Vec<[f64; 2]> = if kind.name == "rectangle" {
            if args.len() != 2 {
                return Err(self.err(Diagnostic::new(
                    format!("`rectangle` needs 2 values (span, chord), found {}", args.len()),
                    v.span,
                    "expected rectangle(span, chord)",
                )));
            }
            let span = self
                .constant(&args[0].value, "planform", U_M)
                .and_then(|x| self.positive(x, &args[0].value, "span", true));
            let chord = self
                .constant(&args[1].value, "planform", U_M)
                .and_then(|x| self.positive(x, &args[1].value, "chord", true));
            let (s, c) = (span?, chord?);
            vec![[0.0, -c / 2.0], [s, -c / 2.0], [s, c / 2.0], [0.0, c / 2.0]]
        } else {
            if args.len() > MAX_POLYGON_VERTICES {
                return Err(self.err(Diagnostic::new(
                    format!("polygon has {} vertices (the limit is {MAX_POLYGON_VERTICES})", args.len()),
                    v.span,
                    "too many vertices",
                )));
            }
            let mut pts = Vec::with_capacity(args.len());
            let mut failed = false;
            for a in args {
                let Ok(xy) = self.tuple(&a.value, "polygon vertex", 2, "(sp, y)") else {
                    failed = true;
                    continue;
                };
                let sp = self.constant(xy[0], "planform", U_M);
                let y = self.constant(xy[1], "planform", U_M);
                match (sp, y) {
                    (Ok(sp), Ok(y)) => {
                        if sp < 0.0 {
                            self.diags.push(
                                Diagnostic::new(
                                    format!("planform vertex has negative span {sp}"),
                                    a.value.span,
                                    "span must be >= 0",
                                )
                                .with_note("help: span is measured outward from the root line, so sp >= 0"),
                            );
                            failed = true;
                        }
                        pts.push([sp, y]);
                    }
                    _ => failed = true,
                }
            }
            if failed {
                return Err(Reported);
            }
            pts
        };
        self.check_polygon(&pts, v.span, d)?;
        Ok(pts)
    }

    fn check_polygon(&mut self, pts: &[[f64; 2]], span: Span, d: f64) -> R<()> {
        let n = pts.len();
        if n < 3 {
            return Err(self.err(Diagnostic::new(
                format!("planform needs at least 3 vertices, found {n}"),
                span,
                "not a polygon",
            )));
        }
        let scale = pts.iter().fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
        let area = 0.5
            * (0..n)
                .map(|i| {
                    let (a, b) = (pts[i], pts[(i + 1) % n]);
                    a[0] * b[1] - b[0] * a[1]
                })
                .sum::<f64>();
        // All vertices on one line: an empty planform (checked before crossings, which it would also show).
        let far = pts.iter().copied().fold(pts[0], |f, p| {
            if (p[0] - pts[0][0]).hypot(p[1] - pts[0][1]) > (f[0] - pts[0][0]).hypot(f[1] - pts[0][1]) {
                p
            } else {
                f
            }
        });
        let collinear = pts.iter().all(|p| {
            ((far[0] - pts[0][0]) * (p[1] - pts[0][1]) - (far[1] - pts[0][1]) * (p[0] - pts[0][0])).abs()
                <= 1e-12 * scale * scale
        });
        if collinear || scale == 0.0 {
            return Err(self.err(Diagnostic::new("planform has zero area", span, "all vertices lie on one line")));
        }
        for i in 0..n {
            if pts[i] == pts[(i + 1) % n] {
                return Err(self.err(Diagnostic::new(
                    format!("planform repeats vertex ({}, {})", pts[i][0], pts[i][1]),
                    span,
                    "consecutive vertices are equal",
                )));
            }
        }
        if let Some((i, j)) = self_intersection(pts) {
            return Err(self.err(
                Diagnostic::new(
                    format!("planform is self-intersecting: edge {} crosses edge {}", i + 1, j + 1),
                    span,
                    "edges cross",
                )
                .with_note("help: list the vertices in order around the outline"),
            ));
        }
        if area.abs() <= 1e-12 * scale * scale {
            return Err(self.err(Diagnostic::new("planform has zero area", span, "the outline encloses no area")));
        }
        let tol = if d.is_finite() { 1e-9 * d } else { 1e-12 * scale };
        let root = (0..n).any(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            a[0].abs() <= tol && b[0].abs() <= tol && (a[1] - b[1]).abs() > tol
        });
        if !root {
            return Err(self.err(
                Diagnostic::new("planform does not touch the root line sp = 0 along an edge", span, "no root chord")
                    .with_note("help: the wing joins the body along its root chord: an edge with sp = 0 at both ends"),
            ));
        }
        if d.is_finite() && area.abs() / (d * d) > MAX_MASSES_PER_WING {
            return Err(self.err(Diagnostic::new(
                format!(
                    "about {:.0} masses in this wing (the limit is {MAX_MASSES_PER_WING:.0})",
                    area.abs() / (d * d)
                ),
                span,
                "planform area / spacing^2 is too large",
            )));
        }
        Ok(())
    }

    /// Evaluates a `gait` block.
    pub fn gait(&mut self, block: &Block) -> R<GaitSpec> {
        let f = Fields::new(block, "gait", &["velocity", "cost", "omega", "search"], self.diags);
        let velocity = f.get("velocity").map(|v| {
            self.scalar(v, "velocity", U_VEL)
                .and_then(|x| self.positive(x.value, v, "velocity", true).map(|_| x.quantity()))
        });
        let cost = f.get("cost").map(|v| self.cost(v));
        let omega =
            f.get("omega").map(|v| self.constant(v, "omega", U_FREQ).and_then(|w| self.positive(w, v, "omega", true)));
        let search = f.get("search").map(|v| {
            let ValueKind::Range(lo, hi) = &v.kind else {
                return Err(self.err(Diagnostic::new("`search` needs a range `LO .. HI`", v.span, "not a range")));
            };
            let lo_v = Value { kind: ValueKind::Expr(lo.clone()), span: lo.span };
            let hi_v = Value { kind: ValueKind::Expr(hi.clone()), span: hi.span };
            let (a, b) = (self.constant(&lo_v, "search", U_FREQ), self.constant(&hi_v, "search", U_FREQ));
            let (a, b) = (a?, b?);
            if !(a > 0.0 && b > a) {
                return Err(self.err(Diagnostic::new(
                    format!("`search` range must satisfy 0 < LO < HI, found {a} .. {b}"),
                    v.span,
                    "empty or non-positive range",
                )));
            }
            Ok((a, b))
        });
        Ok(GaitSpec {
            velocity: velocity.transpose()?,
            cost: cost.transpose()?,
            omega: omega.transpose()?,
            search: search.transpose()?,
        })
    }

    /// `effort`, `curvature`, `power`, or a weighted sum such as `1.0*effort + 0.1*power`.
    fn cost(&mut self, v: &Value) -> R<CostSpec> {
        const WORDS: [&str; 3] = ["effort", "curvature", "power"];
        let ValueKind::Expr(ExprUnit { expr, unit: None, .. }) = &v.kind else {
            return Err(self.err(Diagnostic::new(
                "`cost` must be a weighted sum of effort, curvature and power",
                v.span,
                "not a cost",
            )));
        };
        // Flatten the sum along its left spine.
        let mut terms: Vec<(f64, &Expr)> = Vec::new();
        let mut cur = expr;
        let mut sign = 1.0;
        loop {
            match &cur.kind {
                ExprKind::Bin(op @ (BinOp::Add | BinOp::Sub), a, b) => {
                    terms.push((if *op == BinOp::Add { sign } else { -sign }, b));
                    cur = a;
                }
                ExprKind::Neg(a) => {
                    sign = -sign;
                    cur = a;
                }
                _ => {
                    terms.push((sign, cur));
                    break;
                }
            }
        }
        let mut spec = CostSpec::default();
        let is_word = |e: &Expr| matches!(&e.kind, ExprKind::Ref(n) if WORDS.contains(&n.as_str()));
        for (sign, t) in terms.into_iter().rev() {
            let (weight_expr, word) = match &t.kind {
                ExprKind::Ref(_) if is_word(t) => (None, t),
                ExprKind::Bin(BinOp::Mul, a, b) if is_word(b) => (Some(&**a), &**b),
                ExprKind::Bin(BinOp::Mul, a, b) if is_word(a) => (Some(&**b), &**a),
                _ => {
                    let mut d = Diagnostic::new(
                        "each term of `cost` must be `WEIGHT * effort`, `curvature` or `power`",
                        t.span,
                        "not a cost term",
                    );
                    if let ExprKind::Ref(n) = &t.kind {
                        if let Some(h) = hint(n, WORDS) {
                            d = d.with_note(h);
                        }
                    }
                    return Err(self.err(d));
                }
            };
            let w = match weight_expr {
                None => 1.0,
                Some(e) => {
                    let val = self.expr(e)?;
                    if !val.dim.is_none() || val.expr.is_some() {
                        return Err(self.err(Diagnostic::new(
                            "a cost weight must be a dimensionless constant",
                            e.span,
                            "not a plain number",
                        )));
                    }
                    val.value
                }
            } * sign;
            if w < 0.0 {
                return Err(self.err(Diagnostic::new(
                    format!("cost weight {w} is negative"),
                    t.span,
                    "weights must be >= 0",
                )));
            }
            let ExprKind::Ref(n) = &word.kind else { continue };
            match n.as_str() {
                "effort" => spec.effort += w,
                "curvature" => spec.curvature += w,
                _ => spec.power += w,
            }
        }
        if spec.effort + spec.curvature + spec.power <= 0.0 {
            return Err(self.err(Diagnostic::new("the cost has no positive weight", v.span, "all weights are zero")));
        }
        Ok(spec)
    }
}

/// The first pair of non-adjacent polygon edges that touch or cross, if any.
fn self_intersection(pts: &[[f64; 2]]) -> Option<(usize, usize)> {
    let n = pts.len();
    let orient = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        let v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        if v > 0.0 {
            1
        } else if v < 0.0 {
            -1
        } else {
            0
        }
    };
    let on_seg = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        c[0] >= a[0].min(b[0]) && c[0] <= a[0].max(b[0]) && c[1] >= a[1].min(b[1]) && c[1] <= a[1].max(b[1])
    };
    let hit = |p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]| {
        let (o1, o2, o3, o4) = (orient(p1, p2, q1), orient(p1, p2, q2), orient(q1, q2, p1), orient(q1, q2, p2));
        (o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0 && !(o1 == 0 && o2 == 0))
            || (o1 == 0 && on_seg(p1, p2, q1))
            || (o2 == 0 && on_seg(p1, p2, q2))
            || (o3 == 0 && on_seg(q1, q2, p1))
            || (o4 == 0 && on_seg(q1, q2, p2))
    };
    for i in 0..n {
        for j in i + 1..n {
            // Adjacent edges share a vertex; they may only meet there (checked by collinear overlap below).
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            let (p1, p2, q1, q2) = (pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n]);
            if adjacent {
                // Adjacent edges folding back onto each other overlap.
                let (shared, a, b) = if j == i + 1 { (p2, p1, q2) } else { (p1, p2, q1) };
                if orient(shared, a, b) == 0 {
                    let da = [a[0] - shared[0], a[1] - shared[1]];
                    let db = [b[0] - shared[0], b[1] - shared[1]];
                    if da[0] * db[0] + da[1] * db[1] > 0.0 {
                        return Some((i, j));
                    }
                }
                continue;
            }
            if hit(p1, p2, q1, q2) {
                return Some((i, j));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use crate::model::{Actuation, Model, ParamExpr};

    const BODY: &str = "body { size = (0.06, 0.2, 0.06); density = 1000 }\n";
    const WING: &str = "wing right { side = right; spacing = 0.01; planform = rectangle(0.1, 0.2); mass = 0.001; \
                        stiffness = (span: 0.05, chord: 0.05); drag = (normal: 0.015, tangential: 0.0004) }\n";

    fn compile(extra: &str, body: &str, wing: &str) -> Result<Model, String> {
        let src = format!("model m\n{extra}\n{body}{wing}");
        crate::compile_source("t.wing", &src).map_err(|d| d.render(false))
    }

    fn ok(extra: &str) -> Model {
        compile(extra, BODY, WING).unwrap_or_else(|e| panic!("{e}"))
    }

    fn err(extra: &str, body: &str, wing: &str) -> String {
        match compile(extra, body, wing) {
            Ok(_) => panic!("expected an error for {extra:?} {body:?} {wing:?}"),
            Err(e) => e,
        }
    }

    fn param(m: &Model, name: &str) -> (f64, String) {
        let p = m.params.iter().find(|p| p.name == name).unwrap_or_else(|| panic!("no {name}"));
        (p.value, p.unit.clone())
    }

    #[test]
    fn dimensionless_expressions_are_read_in_the_unit() {
        let m = ok("param a = 5 [mm]\nparam b = 2 * 3 [g/cm^3]\nparam n = 4\nparam c = n / 2 [cm]");
        assert!((param(&m, "a").0 - 0.005).abs() < 1e-15);
        assert!((param(&m, "b").0 - 6000.0).abs() < 1e-9);
        assert_eq!(param(&m, "b").1, "g/cm^3");
        assert!((param(&m, "c").0 - 0.02).abs() < 1e-15);
        assert_eq!(param(&m, "n"), (4.0, String::new()));
    }

    #[test]
    fn dimensioned_expressions_must_match_the_unit() {
        let m = ok("param l = 0.2 [m]\nparam y = l [mm]\nparam v = 2 [1/s] * l [m/s]\nparam q = l * l");
        // The unit states the dimension; a dimensioned value is already in SI.
        assert_eq!(param(&m, "y").0, 0.2);
        assert!((param(&m, "v").0 - 0.4).abs() < 1e-15);
        assert_eq!(param(&m, "q").1, "m^2", "an undeclared unit is derived from the dimension");
        let e = err("param l = 0.2 [m]\nparam v = 2 * l [m/s]", BODY, WING);
        assert!(e.contains("unit mismatch: found [m], expected [m/s]"), "{e}");
    }

    #[test]
    fn dimensions_flow_through_functions_and_powers() {
        let m = ok("param d = 0.01 [m]\nparam a = sqrt(d^2 * 4) [m]\nparam r = d^(1/2) * d^0.5 [m]\nparam s = sin(0.5) + abs(-1)");
        assert!((param(&m, "a").0 - 0.02).abs() < 1e-15);
        assert!((param(&m, "r").0 - 0.01).abs() < 1e-15);
        assert!((param(&m, "s").0 - (0.5f64.sin() + 1.0)).abs() < 1e-15);
        let e = err("param d = 0.01 [m]\nparam s = sin(d)", BODY, WING);
        assert!(e.contains("`sin` needs a dimensionless argument, found [m]"), "{e}");
        let e = err("param d = 0.01 [m]\nparam s = d^0.123", BODY, WING);
        assert!(e.contains("has no dimension"), "{e}");
        let e = err("param s = ln(0)", BODY, WING);
        assert!(e.contains("`ln` of 0 is not a finite real number"), "{e}");
    }

    #[test]
    fn tunables_stay_symbolic() {
        let body = "body { size = (0.06, 0.2, 0.06); density = rho; drag = (0, 3 * v, 0) }\n";
        let m = compile("tunable rho = 1000 [kg/m^3]\ntunable v = 0.4 [N*s/m]", body, WING)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(m.tunables.iter().map(|t| t.name.as_str()).collect::<Vec<_>>(), ["rho", "v"]);
        let vol = 0.06 * 0.2 * 0.06;
        assert!((m.body.mass.value - 1000.0 * vol).abs() < 1e-12);
        assert!((m.body.mass.expr.eval(&[2000.0, 0.4]) - 2000.0 * vol).abs() < 1e-12);
        // The default inertia follows the (symbolic) mass.
        let jx = m.body.inertia[0].expr.eval(&[2000.0, 0.4]);
        assert!((jx - 2000.0 * vol * (0.2 * 0.2 + 0.06 * 0.06) / 12.0).abs() < 1e-15);
        assert_eq!(m.body.drag[1].expr, ParamExpr::Mul(Box::new(ParamExpr::Num(3.0)), Box::new(ParamExpr::Tunable(1))));
        let e = err("tunable a = 1\ntunable b = 2 * a", BODY, WING);
        assert!(e.contains("the default of tunable `b` depends on tunable `a`"), "{e}");
    }

    #[test]
    fn tunables_cannot_shape_the_lattice() {
        let e = err("param q = 2 * d\ntunable d = 0.01 [m]", BODY, &WING.replace("spacing = 0.01", "spacing = q"));
        assert!(e.contains("`spacing` depends on tunable `d`"), "{e}");
        assert!(e.contains("known at compile time") || e.contains("fixed when the model is compiled"), "{e}");
        let e = err("tunable c = 0.2 [m]", BODY, &WING.replace("rectangle(0.1, 0.2)", "rectangle(0.1, c)"));
        assert!(e.contains("`planform` depends on tunable `c`"), "{e}");
    }

    #[test]
    fn wing_variants() {
        let wing = WING
            .replace("mass = 0.001", "density = 1000; thickness = 10 [mm]")
            .replace("stiffness = (span: 0.05, chord: 0.05)", "stiffness = 0.05; actuate = root");
        let m = compile("", BODY, &wing).unwrap_or_else(|e| panic!("{e}"));
        let w = &m.wings[0];
        assert!((w.point_mass.value - 1000.0 * 0.01 * 0.01 * 0.01).abs() < 1e-15);
        assert_eq!((w.stiffness_span.value, w.stiffness_chord.value, w.actuate), (0.05, 0.05, Actuation::Root));
        let e = err("", BODY, &WING.replace("mass = 0.001", "density = 1000"));
        assert!(e.contains("`density` and `thickness` go together"), "{e}");
    }

    #[test]
    fn body_variants() {
        let body =
            "body { size = (0.06, 0.2, 0.06); mass = 2; inertia = (1, 2, 3); rotation = fixed; translation = none }\n";
        let m = compile("", body, WING).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(m.body.mass.value, 2.0);
        assert_eq!(m.body.inertia.iter().map(|q| q.value).collect::<Vec<_>>(), [1.0, 2.0, 3.0]);
        assert!(!m.body.rotation_free);
        assert_eq!(m.body.free_axes, [false; 3]);
        // Defaults: rotation free, all axes free, no drag.
        let m = ok("");
        assert!(m.body.rotation_free);
        assert_eq!(m.body.free_axes, [true; 3]);
        assert!(m.body.drag.iter().all(|q| q.value == 0.0));
        let e = err("", &BODY.replace("density = 1000", "density = 1000; translation = (y, y)"), WING);
        assert!(e.contains("axis `y` is listed twice"), "{e}");
    }

    #[test]
    fn gait_costs() {
        let m = ok("gait { velocity = 0.4; omega = 4; cost = 1.0*effort + 0.1*power + curvature * 2 }");
        let c = m.gait.cost.clone().expect("cost");
        assert_eq!((c.effort, c.curvature, c.power), (1.0, 2.0, 0.1));
        assert_eq!(m.gait.omega, Some(4.0));
        assert_eq!(m.gait.velocity.map(|q| q.value), Some(0.4));
        let e = err("gait { cost = effort - 2*power }", BODY, WING);
        assert!(e.contains("cost weight -2 is negative"), "{e}");
    }

    #[test]
    fn mirrors() {
        let m = compile("", BODY, &format!("wing left = mirror(right)\n{WING}")).unwrap_or_else(|e| panic!("{e}"));
        // Declaration order is kept; the mirror may name a later wing.
        assert_eq!(m.wings.iter().map(|w| w.name.as_str()).collect::<Vec<_>>(), ["left", "right"]);
        assert_eq!(m.wings[0].side, crate::model::Side::Left);
        let e = err("", BODY, &format!("{WING}wing a = mirror(right)\nwing b = mirror(a)\n"));
        assert!(e.contains("`a` is itself a mirror"), "{e}");
    }

    #[test]
    fn planform_checks() {
        let tri = |pts: &str| WING.replace("rectangle(0.1, 0.2)", &format!("polygon({pts})"));
        let m = compile("", BODY, &tri("(0, -0.1), (0, 0.1), (0.2, 0)")).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(m.wings[0].planform.len(), 3);
        for (pts, msg) in [
            ("(0, -0.1), (0, 0.1)", "at least 3 vertices"),
            ("(0, 0), (0.1, 0), (0.2, 0)", "zero area"),
            ("(0, -0.1), (0.1, 0.1), (0.1, -0.1), (0, 0.1)", "self-intersecting"),
            ("(0, -0.1), (0, 0.1), (0.1, 0.1), (0.1, 0.1)", "repeats vertex"),
            ("(0, 0), (0.1, -0.1), (0.1, 0.1)", "does not touch the root line"),
        ] {
            let e = err("", BODY, &tri(pts));
            assert!(e.contains(msg), "{pts}: {e}");
        }
        let e = err("", BODY, &WING.replace("spacing = 0.01", "spacing = 1e-6"));
        assert!(e.contains("masses in this wing"), "{e}");
    }
}
