//! Fields over the planform: the coordinates `sp`, `y`, `r`, and the functions of
//! several arguments, `min`, `max` and the piecewise `select(a OP b, then, other)`
//! (docs/language.md#fields-over-the-planform).
//!
//! A value that mentions a coordinate is *position-dependent*: it stays an expression
//! ([`crate::model::ParamExpr::Coord`] inside) and the compiler evaluates it at every
//! mass and joint. Conditions and the arguments of `min`/`max` may not mention a tunable,
//! so that at each point they fold to a number and only products with tunables remain.

use super::{Evaluator, Reported, Val, R};
use crate::ast::{Expr, ExprKind, Ident};
use crate::diagnostics::Diagnostic;
use crate::model::{CmpOp, Coord, ParamExpr, Select, Span};
use crate::units::Dim;

/// The functions of several arguments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Builtin {
    /// `min(a, b)`.
    Min,
    /// `max(a, b)`.
    Max,
    /// `select(a OP b, then, other)`.
    Select,
}

impl Builtin {
    /// Every built-in, for hints.
    pub(super) const NAMES: [&'static str; 3] = ["min", "max", "select"];

    /// The built-in written `name`, if any.
    pub(super) fn from_name(name: &str) -> Option<Builtin> {
        match name {
            "min" => Some(Builtin::Min),
            "max" => Some(Builtin::Max),
            "select" => Some(Builtin::Select),
            _ => None,
        }
    }
}

/// The error for a coordinate used where no point of a wing is meant.
pub fn position_misuse(c: Coord, span: Span, place: &str) -> Diagnostic {
    Diagnostic::new(
        format!("`{}` is a position on the wing and cannot be used in {place}", c.name()),
        span,
        "a position, not a constant",
    )
    .with_note(
        "help: `sp`, `y` and `r` exist only inside a wing's property fields (mass, density, thickness, \
         areal_mass, stiffness, bending, drag, areal_drag, torque_limit) and actuator selections; \
         geometry (spacing, planform, body) and parameters must be constants",
    )
}

impl Evaluator<'_, '_> {
    /// A coordinate, inside a property field; `None` when `name` is not one.
    pub(super) fn coordinate(&mut self, name: &str, span: Span) -> Option<R<Val>> {
        let c = Coord::from_name(name)?;
        let Some(field) = self.field else {
            if self.res.index.contains_key(name) {
                return None;
            }
            return Some(Err(self.err(position_misuse(c, span, "this field"))));
        };
        if self.res.index.contains_key(name) {
            let d = Diagnostic::new(
                format!("parameter `{name}` is hidden by the coordinate `{name}` in `{field}`"),
                span,
                "the coordinate",
            )
            .with_note(format!("help: rename the parameter; inside `{field}`, `{name}` is a position on the wing"));
            return Some(Err(self.err(d)));
        }
        let v = Val { expr: Some(ParamExpr::Coord(c)), pos: true, ..Val::num(f64::NAN, Dim::new(0, 1, 0)) };
        Some(Ok(v))
    }

    /// `min`, `max` or `select`.
    pub(super) fn builtin(&mut self, b: Builtin, name: &Ident, args: &[Expr], span: Span) -> R<Val> {
        let want = if b == Builtin::Select { 3 } else { 2 };
        if args.len() != want {
            let form = if b == Builtin::Select { "select(a < b, then, other)" } else { "min(a, b)" };
            return Err(self.err(
                Diagnostic::new(
                    format!("`{}` takes {want} arguments, found {}", name.name, args.len()),
                    span,
                    "wrong number of arguments",
                )
                .with_note(format!("help: write it as `{form}`")),
            ));
        }
        match b {
            Builtin::Min | Builtin::Max => {
                let (x, y) = (self.no_tunable(&args[0], &name.name), self.no_tunable(&args[1], &name.name));
                let (x, y) = (x?, y?);
                self.same_dim(&x, &y, &args[0], &args[1], &name.name)?;
                let is_min = b == Builtin::Min;
                if !x.pos && !y.pos {
                    let value = if is_min { x.value.min(y.value) } else { x.value.max(y.value) };
                    return Ok(Val::num(value, x.dim));
                }
                let node = if is_min { ParamExpr::Min } else { ParamExpr::Max };
                let size = x.size + y.size + 1;
                let expr = node(Box::new(x.pexpr()), Box::new(y.pexpr()));
                Ok(Val { expr: Some(expr), size, pos: true, ..Val::num(f64::NAN, x.dim) })
            }
            Builtin::Select => {
                let cond = self.condition(&args[0], "select");
                let (then, other) = (self.expr(&args[1]), self.expr(&args[2]));
                let ((op, lhs, rhs), then, other) = (cond?, then?, other?);
                self.same_dim(&then, &other, &args[1], &args[2], "select")?;
                if !lhs.pos && !rhs.pos {
                    return Ok(if op.holds(lhs.value, rhs.value) { then } else { other });
                }
                let size = lhs.size + rhs.size + then.size + other.size + 1;
                let (dim, hz) = (then.dim, then.hz || other.hz);
                let sel = Select { op, lhs: lhs.pexpr(), rhs: rhs.pexpr(), then: then.pexpr(), other: other.pexpr() };
                Ok(Val { expr: Some(ParamExpr::Select(Box::new(sel))), size, hz, pos: true, ..Val::num(f64::NAN, dim) })
            }
        }
    }

    /// A comparison `a OP b` without tunables, its two sides of one dimension.
    pub(super) fn condition(&mut self, e: &Expr, what: &str) -> R<(CmpOp, Val, Val)> {
        let ExprKind::Cmp(op, a, b) = &e.kind else {
            let _ = self.expr(e);
            return Err(self.err(
                Diagnostic::new(format!("the condition of `{what}` must be a comparison"), e.span, "not a comparison")
                    .with_note("help: compare with <, <=, > or >=, for example `sp < 0.1 [m]`"),
            ));
        };
        let (l, r) = (self.no_tunable(a, what), self.no_tunable(b, what));
        let (l, r) = (l?, r?);
        self.same_dim(&l, &r, a, b, what)?;
        Ok((*op, l, r))
    }

    /// A value that must not depend on a tunable (it is folded to a number at each point).
    fn no_tunable(&mut self, e: &Expr, what: &str) -> R<Val> {
        let v = self.expr(e)?;
        if let Some(t) = self.first_tunable(&v) {
            return Err(self.err(
                Diagnostic::new(format!("an argument of `{what}` depends on tunable `{t}`"), e.span, "not a constant")
                    .with_note(format!(
                        "help: `{what}` is evaluated once per point when the model is compiled; \
                         multiply its result by the tunable instead"
                    )),
            ));
        }
        Ok(v)
    }

    fn same_dim(&mut self, x: &Val, y: &Val, a: &Expr, b: &Expr, what: &str) -> R<()> {
        if x.dim == y.dim {
            return Ok(());
        }
        let mut labels = vec![(a.span, format!("this is [{}]", x.dim)), (b.span, format!("this is [{}]", y.dim))];
        labels.extend(self.declaration_labels(&[a, b]));
        Err(self.err(Diagnostic {
            message: format!("the arguments of `{what}` have different dimensions, [{}] and [{}]", x.dim, y.dim),
            labels,
            notes: vec![format!("help: the compared or chosen values of `{what}` must have the same dimension")],
        }))
    }

    /// A comparison outside `select(..)` or an actuator selection.
    pub(super) fn stray_comparison(&mut self, span: Span) -> Reported {
        self.err(
            Diagnostic::new("a comparison is not a value", span, "a comparison")
                .with_note("help: comparisons are the conditions of `select(a < b, then, other)` and of actuator selections such as `spanwise(sp <= 0.05 [m])`"),
        )
    }

    /// Evaluates `f` with the coordinates in scope, for the wing property `field`.
    pub(super) fn in_field<T>(&mut self, field: &'static str, f: impl FnOnce(&mut Self) -> T) -> T {
        let before = self.field.replace(field);
        let out = f(self);
        self.field = before;
        out
    }
}
