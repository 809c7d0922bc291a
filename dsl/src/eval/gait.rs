//! The `gait` block: defaults of the gait commands (target speed, cost, frequency or search range).

use super::expr::is_hz;
use super::fields::Fields;
use super::{Evaluator, R, U_FREQ, U_VEL};
use crate::ast::{BinOp, Block, Expr, ExprKind, ExprUnit, Value, ValueKind};
use crate::diagnostics::Diagnostic;
use crate::model::{CostSpec, GaitSpec};
use crate::resolve::hint;
use std::f64::consts::TAU;

/// The fields of `gait`.
const GAIT_FIELDS: [&str; 4] = ["velocity", "cost", "omega", "search"];

impl Evaluator<'_, '_> {
    /// Evaluates a `gait` block.
    pub fn gait(&mut self, block: &Block) -> R<GaitSpec> {
        let f = Fields::new(block, "gait", &GAIT_FIELDS, self.diags);
        let velocity = f.get("velocity").map(|v| {
            self.scalar(v, "velocity", U_VEL)
                .and_then(|x| self.positive(x.value, v, "velocity", true).map(|_| x.quantity()))
        });
        let cost = f.get("cost").map(|v| self.cost(v));
        let omega =
            f.get("omega").map(|v| self.angular_frequency(v, "omega").and_then(|w| self.positive(w, v, "omega", true)));
        let search = f.get("search").map(|v| self.search(v));
        Ok(GaitSpec {
            velocity: velocity.transpose()?,
            cost: cost.transpose()?,
            omega: omega.transpose()?,
            search: search.transpose()?,
        })
    }

    /// `search = LO .. HI [UNIT]`: a unit written only after HI applies to both bounds.
    fn search(&mut self, v: &Value) -> R<(f64, f64)> {
        let ValueKind::Range(lo, hi) = &v.kind else {
            return Err(self.err(Diagnostic::new("`search` needs a range `LO .. HI`", v.span, "not a range")));
        };
        let mut lo = lo.clone();
        if lo.unit.is_none() {
            lo.unit.clone_from(&hi.unit);
        }
        let lo_v = Value { span: lo.span, kind: ValueKind::Expr(lo) };
        let hi_v = Value { kind: ValueKind::Expr(hi.clone()), span: hi.span };
        let (a, b) = (self.angular_frequency(&lo_v, "search"), self.angular_frequency(&hi_v, "search"));
        let (a, b) = (a?, b?);
        if !(a > 0.0 && b > a) {
            return Err(self.err(Diagnostic::new(
                format!("`search` range must satisfy 0 < LO < HI, found {a} .. {b} rad/s"),
                v.span,
                "empty or non-positive range",
            )));
        }
        Ok((a, b))
    }

    /// An angular frequency in rad/s, known at compile time. A value written
    /// `[Hz]` is in cycles per second and is converted (1 Hz = 2 pi rad/s); a
    /// value that got its `Hz` from elsewhere (a parameter declared in Hz) is
    /// refused, since whether it was already converted cannot be known.
    fn angular_frequency(&mut self, v: &Value, what: &str) -> R<f64> {
        let written_in_hz = matches!(&v.kind, ValueKind::Expr(ExprUnit { unit: Some(u), .. }) if is_hz(u));
        let val = self.scalar(v, what, U_FREQ)?;
        if let Some(t) = self.first_tunable(&val) {
            return Err(self.err(self.compile_time_error(what, &t, v.span)));
        }
        if written_in_hz {
            return Ok(val.value * TAU);
        }
        if val.hz {
            let mut d = Diagnostic::new(
                format!("`{what}` is an angular frequency in rad/s, but this value is in Hz"),
                v.span,
                "a frequency in cycles per second",
            )
            .with_note(format!(
                "help: 1 Hz = 2 pi rad/s; declare the parameter in [rad/s], or write `{what} = X [Hz]` to have it converted"
            ));
            if let ValueKind::Expr(eu) = &v.kind {
                d.labels.extend(self.declaration_labels(&[&eu.expr]));
            }
            return Err(self.err(d));
        }
        Ok(val.value)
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
