//! The `wing NAME { ... }` block: which fields it takes and how they become a [`Wing`].
//!
//! Every property (masses, stiffness, drag, torque limit) may be a field over the planform
//! (the coordinates `sp`, `y`, `r` in scope, see `builtins`). Each has a per-point form
//! (`mass`, `stiffness`, `drag`) and a continuum form (`areal_mass`, `bending`, `areal_drag`)
//! that is discretized with the spacing (docs/language.md#continuum-properties).

use super::fields::Fields;
use super::{Evaluator, FieldUnit, Reported, Val, R, U_DENSITY, U_DRAG, U_KG, U_M, U_STIFF};
use crate::ast::{Block, Ident, Value};
use crate::diagnostics::Diagnostic;
use crate::model::{Actuation, ParamExpr, Quantity, Side, Span, Wing, WingSpans};
use crate::units::Dim;

/// The fields of `wing`.
const WING_FIELDS: [&str; 13] = [
    "side",
    "spacing",
    "planform",
    "mass",
    "density",
    "thickness",
    "areal_mass",
    "stiffness",
    "bending",
    "drag",
    "areal_drag",
    "actuate",
    "torque_limit",
];

/// Mass per area, kg/m^2.
const U_AREAL_MASS: FieldUnit = FieldUnit { dim: Dim::new(1, -2, 0), text: "kg/m^2" };
/// Root stiffness per length of root chord, N/rad.
const U_ROOT_PER_LENGTH: FieldUnit = FieldUnit { dim: Dim::new(1, 1, -2), text: "N/rad" };
/// Drag per area, N s/m^3.
const U_AREAL_DRAG: FieldUnit = FieldUnit { dim: Dim::new(1, -2, -1), text: "N*s/m^3" };
/// Torque, N m.
const U_TORQUE: FieldUnit = FieldUnit { dim: Dim::new(1, 2, -2), text: "N*m" };

/// The three joint stiffnesses of a wing: interior spanwise, chordwise, root.
type Stiffness = (Quantity, Quantity, Quantity);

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
        let point_mass = self.in_field("mass", |ev| ev.point_mass(&f, block, &spacing));
        let stiffness = self.in_field("stiffness", |ev| ev.stiffness(&f, block, &spacing));
        let drag = self.in_field("drag", |ev| ev.drag(&f, block, &spacing));
        let actuate = match f.get("actuate") {
            Some(v) => self.actuation(v),
            None => Ok(Actuation::Spanwise),
        };
        let torque_limit = match f.get("torque_limit") {
            Some(v) => self.in_field("torque_limit", |ev| ev.property(v, "torque_limit", U_TORQUE, true)).map(Some),
            None => Ok(None),
        };
        let at = |names: &[&str]| names.iter().find_map(|n| f.get(n)).map_or(block.span, |v| v.span);
        let spans = WingSpans {
            mass: at(&["mass", "density", "thickness", "areal_mass"]),
            stiffness: at(&["stiffness", "bending"]),
            drag: at(&["drag", "areal_drag"]),
            actuate: at(&["actuate"]),
            torque_limit: at(&["torque_limit"]),
        };
        let planform_span = f.get("planform").map_or(block.span, |v| v.span);
        let (planform, (stiffness_span, stiffness_chord, stiffness_root), (drag_normal, drag_tangential)) =
            (planform?, stiffness?, drag?);
        Ok(Wing {
            name: name.name.clone(),
            side: side?,
            spacing: spacing?,
            planform,
            point_mass: point_mass?,
            stiffness_span,
            stiffness_chord,
            stiffness_root,
            drag_normal,
            drag_tangential,
            actuate: actuate?,
            torque_limit: torque_limit?,
            spans,
            mirror_of: None,
            planform_span,
        })
    }

    /// A property value of one unit, positive (`strict`) or at least zero; a field over the
    /// planform is checked at every point by the compiler instead.
    fn property(&mut self, v: &Value, what: &str, unit: FieldUnit, strict: bool) -> R<Quantity> {
        let k = self.scalar(v, what, unit)?;
        if !k.pos {
            self.positive(k.value, v, what, strict)?;
        }
        Ok(k.quantity())
    }

    /// `x * factor` for a constant `factor` (the spacing's power in a continuum property).
    fn scaled(&mut self, q: Quantity, factor: f64, dim: Dim, span: Span) -> R<Quantity> {
        let x =
            Val { value: q.value, expr: Some(q.expr.clone()), pos: q.expr.depends_on_position(), ..Val::num(0.0, dim) };
        let x = if q.expr.is_constant() && !x.pos { Val { expr: None, ..x } } else { x };
        let f = Val::num(factor, Dim::NONE);
        self.combine(&x, &f, q.value * factor, dim, span, ParamExpr::Mul).map(|v| v.quantity())
    }

    /// One of two alternative fields (both given is an error).
    fn one_of<'v>(&mut self, f: &Fields<'v>, a: &str, b: &str) -> R<Option<(&'static str, &'v Value)>> {
        match (f.get(a), f.get(b)) {
            (Some(_), Some(vb)) => Err(self.err(Diagnostic::new(
                format!("give either `{a}` or `{b}`, not both"),
                vb.span,
                format!("`{a}` is given too"),
            ))),
            (Some(va), None) => Ok(Some((leak(a), va))),
            (None, Some(vb)) => Ok(Some((leak(b), vb))),
            (None, None) => Ok(None),
        }
    }

    /// The joint stiffnesses from `stiffness = (span:, chord:, root:)` [N m/rad] per joint, or from
    /// `bending = (span:, chord:, root:)`: plate bending stiffness D [N m] (the joint stiffness of an
    /// interior joint, whatever the spacing) and root stiffness per length [N/rad] (times `d`).
    fn stiffness(&mut self, f: &Fields<'_>, block: &Block, spacing: &R<f64>) -> R<Stiffness> {
        let Some((field, v)) = self.one_of(f, "stiffness", "bending")? else {
            return Err(self.missing(block, "missing field `stiffness` in `wing` (or `bending`)"));
        };
        let [span_v, chord_v, root_v] = self.labelled_opt(v, field, ["span", "chord", "root"], 2, true)?;
        let (span_v, chord_v) = (span_v.ok_or(Reported)?, chord_v.ok_or(Reported)?);
        let (ks, kc) = (self.property(span_v, field, U_STIFF, false), self.property(chord_v, field, U_STIFF, false));
        let root = match (root_v, field) {
            (None, _) => None,
            (Some(r), "stiffness") => Some(self.property(r, field, U_STIFF, false)),
            (Some(r), _) => Some(self.property(r, field, U_ROOT_PER_LENGTH, false).and_then(|k| {
                let d = *spacing.as_ref().map_err(|_| Reported)?;
                self.scaled(k, d, U_STIFF.dim, r.span)
            })),
        };
        let (ks, kc) = (ks?, kc?);
        let kr = match root {
            Some(r) => r?,
            None => ks.clone(),
        };
        Ok((ks, kc, kr))
    }

    /// The drag coefficients from `drag = (normal:, tangential:)` [N s/m] per point, or
    /// `areal_drag = (normal:, tangential:)` [N s/m^3] times `d^2`.
    fn drag(&mut self, f: &Fields<'_>, block: &Block, spacing: &R<f64>) -> R<(Quantity, Quantity)> {
        let Some((field, v)) = self.one_of(f, "drag", "areal_drag")? else {
            return Err(self.missing(block, "missing field `drag` in `wing` (or `areal_drag`)"));
        };
        let [a, b] = self.labelled(v, field, ["normal", "tangential"], false)?;
        if field == "drag" {
            let (cn, ct) = (self.property(a, field, U_DRAG, false), self.property(b, field, U_DRAG, false));
            return Ok((cn?, ct?));
        }
        let (cn, ct) = (self.property(a, field, U_AREAL_DRAG, false), self.property(b, field, U_AREAL_DRAG, false));
        let (cn, ct, d) = (cn?, ct?, *spacing.as_ref().map_err(|_| Reported)?);
        Ok((self.scaled(cn, d * d, U_DRAG.dim, a.span)?, self.scaled(ct, d * d, U_DRAG.dim, b.span)?))
    }

    /// The point mass `m_i`: `mass`, `density * spacing^2 * thickness`, or `areal_mass * spacing^2`
    /// (docs/model.md#frames-body-and-lattice).
    fn point_mass(&mut self, f: &Fields<'_>, block: &Block, spacing: &R<f64>) -> R<Quantity> {
        let given: Vec<&str> = ["mass", "density", "areal_mass"].into_iter().filter(|n| f.get(n).is_some()).collect();
        if given.len() > 1 {
            let v = f.get(given[1]).map_or(block.span, |v| v.span);
            return Err(self.err(Diagnostic::new(
                "give one of `mass`, `density` with `thickness`, or `areal_mass`",
                v,
                format!("`{}` is given too", given[0]),
            )));
        }
        match (f.get("mass"), f.get("density"), f.get("thickness"), f.get("areal_mass")) {
            (Some(m), None, None, None) => self.property(m, "mass", U_KG, true),
            (None, None, None, Some(a)) => {
                let s = self.property(a, "areal_mass", U_AREAL_MASS, true)?;
                let d = *spacing.as_ref().map_err(|_| Reported)?;
                self.scaled(s, d * d, U_KG.dim, a.span)
            }
            (None, Some(rho), Some(t), None) => {
                let rho_v = self.scalar(rho, "density", U_DENSITY).and_then(|v| self.positive_val(v, rho, "density"));
                let t_v = self.scalar(t, "thickness", U_M).and_then(|v| self.positive_val(v, t, "thickness"));
                let (rho_v, t_v, d) = (rho_v?, t_v?, spacing.as_ref().map_err(|_| Reported)?);
                let area = Val::num(d * d, Dim::new(0, 2, 0));
                let ra =
                    self.combine(&rho_v, &area, rho_v.value * d * d, Dim::new(1, -1, 0), rho.span, ParamExpr::Mul)?;
                self.combine(&ra, &t_v, ra.value * t_v.value, U_KG.dim, t.span, ParamExpr::Mul).map(|v| v.quantity())
            }
            (Some(m), _, _, _) | (None, _, _, Some(m)) => Err(self.err(Diagnostic::new(
                "give either the point mass or `density` with `thickness`, not both",
                m.span,
                "the point mass is given here",
            ))),
            (None, Some(_), None, _) | (None, None, Some(_), _) => {
                let at = f.get("density").or(f.get("thickness")).map_or(block.span, |v| v.span);
                Err(self.err(Diagnostic::new(
                    "`density` and `thickness` go together: the point mass is density * spacing^2 * thickness",
                    at,
                    "the other one is missing",
                )))
            }
            (None, None, None, None) => {
                Err(self
                    .missing(block, "missing field `mass` (or `density` with `thickness`, or `areal_mass`) in `wing`"))
            }
        }
    }

    /// A value that must be positive, unless it is a field over the planform (checked per point).
    fn positive_val(&mut self, v: Val, at: &Value, what: &str) -> R<Val> {
        if !v.pos {
            self.positive(v.value, at, what, true)?;
        }
        Ok(v)
    }

    /// A missing-field error at the block's opening brace.
    fn missing(&mut self, block: &Block, msg: &str) -> Reported {
        let open = Span { start: block.span.start, end: (block.span.start + 1).min(block.span.end) };
        self.err(Diagnostic::new(msg, open, "in this block"))
    }
}

/// The static name among the wing's fields (field names come from [`WING_FIELDS`]).
fn leak(name: &str) -> &'static str {
    WING_FIELDS.iter().find(|f| **f == name).copied().unwrap_or("wing")
}
