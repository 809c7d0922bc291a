//! The `wing NAME { ... }` block: which fields it takes and how they become a [`Wing`].

use super::fields::Fields;
use super::{Evaluator, FieldUnit, Reported, Val, R, U_DENSITY, U_DRAG, U_KG, U_M, U_STIFF};
use crate::ast::{Block, Ident, Value};
use crate::diagnostics::Diagnostic;
use crate::model::{Actuation, ParamExpr, Quantity, Side, Span, Wing};
use crate::units::Dim;

/// The fields of `wing`.
const WING_FIELDS: [&str; 9] =
    ["side", "spacing", "planform", "mass", "density", "thickness", "stiffness", "drag", "actuate"];

impl Evaluator<'_, '_> {
    /// Evaluates a `wing NAME { ... }` block.
    pub fn wing(&mut self, name: &Ident, block: &Block) -> R<Wing> {
        let f = Fields::new(block, "wing", &WING_FIELDS, self.diags);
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
        let point_mass = self.point_mass(&f, block, &spacing);
        let stiffness = f.require("stiffness", self.diags).ok_or(Reported).and_then(|v| {
            let [a, b] = self.labelled(v, "stiffness", ["span", "chord"], true)?;
            self.pair(a, b, "stiffness", U_STIFF)
        });
        let drag = f.require("drag", self.diags).ok_or(Reported).and_then(|v| {
            let [a, b] = self.labelled(v, "drag", ["normal", "tangential"], false)?;
            self.pair(a, b, "drag", U_DRAG)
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

    /// Two coefficients of one unit, each at least zero (both are evaluated, so both may report).
    fn pair(&mut self, a: &Value, b: &Value, what: &str, unit: FieldUnit) -> R<(Quantity, Quantity)> {
        let mut one =
            |v: &Value| self.scalar(v, what, unit).and_then(|k| self.positive(k.value, v, what, false).map(|_| k));
        let (ka, kb) = (one(a), one(b));
        Ok((ka?.quantity(), kb?.quantity()))
    }

    /// The point mass `m_i`: `mass`, or `density * spacing^2 * thickness`
    /// (docs/model.md#frames-body-and-lattice).
    fn point_mass(&mut self, f: &Fields<'_>, block: &Block, spacing: &R<f64>) -> R<Quantity> {
        match (f.get("mass"), f.get("density"), f.get("thickness")) {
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
        }
    }
}
