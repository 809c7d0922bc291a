//! The `body` block: which fields it takes and how they become a [`Body`].

use super::fields::{collect, Fields};
use super::{Evaluator, Reported, Val, R, U_DENSITY, U_DRAG, U_INERTIA, U_KG, U_M};
use crate::ast::{Block, Expr, ExprKind, ExprUnit, Value, ValueKind};
use crate::diagnostics::Diagnostic;
use crate::model::{Body, ParamExpr, Quantity, Span};
use crate::units::Dim;

/// The fields of `body`.
const BODY_FIELDS: [&str; 7] = ["size", "density", "mass", "inertia", "drag", "rotation", "translation"];

/// The translation axes, in body-frame order.
const AXES: [&str; 3] = ["x", "y", "z"];

impl Evaluator<'_, '_> {
    /// Evaluates a `body` block.
    pub fn body(&mut self, block: &Block) -> R<Body> {
        let f = Fields::new(block, "body", &BODY_FIELDS, self.diags);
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
        let mass = self.body_mass(&f, block, &size);
        let inertia = match f.get("inertia") {
            Some(v) => self.vector3(v, "inertia", "(Jx, Jy, Jz)", U_INERTIA, true),
            None => match (&mass, &size) {
                (Ok(m), Ok(s)) => self.box_inertia(m, *s, block.span),
                _ => Err(Reported),
            },
        };
        let drag = match f.get("drag") {
            Some(v) => self.vector3(v, "drag", "(x, y, z)", U_DRAG, false),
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

    /// The body mass from `density` (times the box volume) or `mass`, exactly one of them.
    fn body_mass(&mut self, f: &Fields<'_>, block: &Block, size: &R<[f64; 3]>) -> R<Val> {
        match (f.get("density"), f.get("mass")) {
            (Some(_), Some(m)) => Err(self.err(Diagnostic::new(
                "give either `density` or `mass` of the body, not both",
                m.span,
                "second way to give the mass",
            ))),
            (Some(d), None) => self.scalar(d, "density", U_DENSITY).and_then(|v| {
                self.positive(v.value, d, "density", true)?;
                let Ok([w, l, h]) = *size else { return Err(Reported) };
                let volume = w * l * h;
                if !(v.value * volume).is_finite() {
                    return Err(self.err(Diagnostic::new(
                        format!("the body mass, density x volume = {} x {volume:e}, is not a finite number", v.value),
                        d.span,
                        "with the body's `size`, this density",
                    )));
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
        }
    }

    /// The principal moments of a uniform box of mass `m` and extent `(w, l, h)`
    /// (docs/model.md#frames-body-and-lattice); symbolic when the mass is.
    fn box_inertia(&mut self, m: &Val, [w, l, h]: [f64; 3], span: Span) -> R<[Quantity; 3]> {
        let k = [(l * l + h * h) / 12.0, (w * w + h * h) / 12.0, (w * w + l * l) / 12.0];
        if let Some(j) = k.iter().map(|k| m.value * k).find(|j| !j.is_finite()) {
            return Err(self.err(Diagnostic::new(
                format!("the body's inertia, {j} kg m^2, is not a finite number"),
                span,
                "from the body's mass and `size`",
            )));
        }
        let js = collect(
            k.iter()
                .map(|&k| {
                    let kv = Val::num(k, Dim::new(0, 2, 0));
                    self.combine(m, &kv, m.value * k, U_INERTIA.dim, span, ParamExpr::Mul).map(|v| v.quantity())
                })
                .collect(),
        )?;
        Ok([js[0].clone(), js[1].clone(), js[2].clone()])
    }

    /// Three values of one unit, each positive (`strict`) or at least zero.
    fn vector3(
        &mut self,
        v: &Value,
        what: &str,
        names: &str,
        unit: super::FieldUnit,
        strict: bool,
    ) -> R<[Quantity; 3]> {
        let els = self.tuple(v, what, 3, names)?;
        let qs = collect(
            els.iter()
                .map(|e| {
                    self.scalar(e, what, unit).and_then(|q| {
                        self.positive(q.value, e, what, strict)?;
                        Ok(q.quantity())
                    })
                })
                .collect(),
        )?;
        Ok([qs[0].clone(), qs[1].clone(), qs[2].clone()])
    }

    /// `translation = (x, y, z)`, `(y)`, `x` or `none`.
    fn axes(&mut self, v: &Value) -> R<[bool; 3]> {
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
}
