//! Evaluation of a resolved file to the checked [`Model`](crate::model::Model):
//! units, dimensions, folding of `param`s, symbolic `tunable`s, field checks and
//! planform checks.
//!
//! The concerns live in submodules: `expr` (expressions and the unit rule),
//! `fields` (typed field values: scalars, words, tuples), `body`, `wing` and
//! `gait` (the block schemas: which fields each block takes), `planform`
//! (polygon geometry).
//!
//! Unit rule (docs/language.md): a trailing `[UNIT]` states the dimension of a
//! value. A dimensionless expression (for example one made only of numbers) is
//! read in that unit; any other expression must have exactly that dimension. In
//! a field without a unit a dimensionless value is read in the field's SI unit,
//! and anything else must have the field's dimension.

mod actuate;
mod body;
mod builtins;
pub use builtins::position_misuse;
mod expr;
mod fields;
mod gait;
mod planform;
#[cfg(test)]
mod tests;
mod wing;

use crate::diagnostics::Diagnostic;
use crate::model::{self, ParamExpr, Quantity, Span};
use crate::resolve::Resolved;
use crate::units::Dim;

/// Most nodes in the expression of a quantity over tunables (the compiler recurses over it).
pub const MAX_PARAM_EXPR_NODES: usize = 4096;
/// Most vertices of a planform polygon (the self-intersection check is quadratic).
pub const MAX_POLYGON_VERTICES: usize = 4096;
/// Most lattice points a wing may have, estimated from its area (the compiler's work grows with it).
pub const MAX_MASSES_PER_WING: f64 = 1e6;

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
    /// True when a quantity written in `Hz` (cycles per second) went into the value:
    /// an angular-frequency field refuses it unless the field itself says `[Hz]`.
    pub hz: bool,
    /// True when the value depends on the position on the wing (a field over the planform):
    /// then `value` means nothing, `expr` is set, and the compiler checks every point.
    pub pos: bool,
}

impl Val {
    fn num(value: f64, dim: Dim) -> Val {
        Val { value, dim, expr: None, size: 1, hz: false, pos: false }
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

/// A parameter's unit as written: its normalized text and the SI value of one such unit.
#[derive(Clone, Debug, Default)]
struct WrittenUnit {
    text: String,
    scale: f64,
}

/// The evaluator's state: parameter values and the diagnostics sink.
pub struct Evaluator<'a, 'd> {
    res: &'a Resolved<'a>,
    vals: Vec<Option<Val>>,
    units: Vec<WrittenUnit>,
    tunable_of: Vec<Option<usize>>,
    tunables: Vec<model::Tunable>,
    broken: &'a [String],
    /// The wing property being evaluated, where the coordinates `sp`, `y`, `r` may be used.
    field: Option<&'static str>,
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
            units: vec![WrittenUnit::default(); n],
            tunable_of,
            tunables: Vec::with_capacity(count),
            broken,
            field: None,
            diags,
        };
        for &i in &res.order {
            let p = &res.params[i];
            if !p.ok {
                continue;
            }
            let Ok(v) = ev.expr_unit(p.value) else { continue };
            ev.units[i] = match &p.value.unit {
                // The unit evaluated inside `expr_unit`, so its scale is known to exist.
                Some(u) => WrittenUnit {
                    text: u.normalized(),
                    scale: crate::units::eval_unit(u).map_or(1.0, |(scale, _)| scale),
                },
                None if v.dim.is_none() => WrittenUnit { text: String::new(), scale: 1.0 },
                None => WrittenUnit { text: v.dim.to_string(), scale: 1.0 },
            };
            if p.tunable {
                if let Some(t) = ev.first_tunable(&v) {
                    let msg = format!("the default of tunable `{}` depends on tunable `{t}`", p.name.name);
                    ev.diags.push(Diagnostic::new(msg, p.value.span, "not a constant").with_note(
                        "help: a tunable's default must be a constant; tunables are independent at run time",
                    ));
                    continue;
                }
                let t = ev.tunable_of[i].unwrap_or(0);
                let symbol = Some(ParamExpr::Tunable(t));
                ev.vals[i] = Some(Val { expr: symbol, size: 1, ..v });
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
                    unit: ev.units[i].text.clone(),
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
                let unit = &self.units[i];
                Some(model::ParamInfo {
                    name: p.name.name.clone(),
                    value: v.value,
                    unit: unit.text.clone(),
                    value_in_unit: v.value / unit.scale,
                    si_unit: if v.dim.is_none() { String::new() } else { v.dim.to_string() },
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

    pub(crate) fn err(&mut self, d: Diagnostic) -> Reported {
        self.diags.push(d);
        Reported
    }

    /// The name of the first tunable an expression depends on.
    pub(crate) fn first_tunable(&self, v: &Val) -> Option<String> {
        fn find(e: &ParamExpr) -> Option<usize> {
            match e {
                ParamExpr::Num(_) | ParamExpr::Coord(_) => None,
                ParamExpr::Tunable(i) => Some(*i),
                ParamExpr::Add(a, b)
                | ParamExpr::Sub(a, b)
                | ParamExpr::Mul(a, b)
                | ParamExpr::Div(a, b)
                | ParamExpr::Pow(a, b)
                | ParamExpr::Min(a, b)
                | ParamExpr::Max(a, b) => find(a).or_else(|| find(b)),
                ParamExpr::Neg(a) | ParamExpr::Func(_, a) => find(a),
                ParamExpr::Select(s) => {
                    find(&s.lhs).or_else(|| find(&s.rhs)).or_else(|| find(&s.then)).or_else(|| find(&s.other))
                }
            }
        }
        let t = find(v.expr.as_ref()?)?;
        // Tunables are numbered by declaration order among the tunable parameters.
        let names: Vec<&str> = self.res.params.iter().filter(|p| p.tunable).map(|p| p.name.name.as_str()).collect();
        Some(names.get(t).copied().unwrap_or("?").to_string())
    }

    /// Combines two values into an expression over tunables, bounded in size.
    pub(super) fn combine(&mut self, a: &Val, b: &Val, value: f64, dim: Dim, span: Span, f: MakeNode) -> R<Val> {
        let hz = a.hz || b.hz;
        let pos = a.pos || b.pos;
        let value = if pos { f64::NAN } else { value };
        if a.expr.is_none() && b.expr.is_none() {
            return Ok(Val { hz, ..Val::num(value, dim) });
        }
        let size = a.size.saturating_add(b.size).saturating_add(1);
        if size > MAX_PARAM_EXPR_NODES {
            return Err(self.err(Diagnostic::new(
                format!("expression over tunable parameters too large (more than {MAX_PARAM_EXPR_NODES} terms)"),
                span,
                "this expression",
            )));
        }
        Ok(Val { value, dim, expr: Some(f(Box::new(a.pexpr()), Box::new(b.pexpr()))), size, hz, pos })
    }

    pub(super) fn finite(&mut self, v: Val, span: Span, what: &str) -> R<Val> {
        // A field over the planform is checked at every point by the compiler.
        if v.pos || v.value.is_finite() {
            Ok(v)
        } else {
            Err(self.err(Diagnostic::new(
                format!("{what} is not a finite number ({})", v.value),
                span,
                "evaluates to a non-finite value",
            )))
        }
    }

    pub(super) fn dim_overflow(&mut self, span: Span) -> Reported {
        self.err(Diagnostic::new("unit exponent out of range", span, "this dimension is too large"))
    }
}
