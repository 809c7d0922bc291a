//! The wing's properties at every mass and joint (docs/model.md#fields-over-the-planform).
//!
//! A property is an expression over the tunables and the coordinates `sp`, `y`, `r`; at
//! each point the coordinates become numbers and everything without a tunable folds, so
//! a mass or joint gets an expression over the tunables only (a number when none is
//! involved). A property without coordinates is the same expression at every point, so a
//! uniform wing compiles exactly as before. Each value is checked at the tunables'
//! defaults: finite, and positive (masses) or at least zero (the rest); an error names the
//! first offending point of each property.

use super::actuators::metres;
use super::{root_chord, Lattice, MassProps, REL_TOL};
use wing_dsl::model::{Model, ParamExpr, Point, Quantity, Span, Wing};
use wing_dsl::Diagnostic;
use wing_model::geometry::JointKind;

/// The point `[sp, y, r]` the fields see at `(sp, y)` of a wing whose root chord's midpoint is `y_mid`.
pub(crate) fn field_point(sp: f64, y: f64, y_mid: f64) -> Point {
    [sp, y, (sp * sp + (y - y_mid) * (y - y_mid)).sqrt()]
}

/// The midpoint of a wing's root chord (y), where the coordinate `r` is zero.
pub(crate) fn root_midpoint(wing: &Wing) -> f64 {
    root_chord(&wing.planform, REL_TOL * wing.spacing).map_or(0.0, |(lo, hi)| 0.5 * (lo + hi))
}

/// How a property may be signed.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Sign {
    /// Strictly positive (a point mass).
    Positive,
    /// Zero or positive.
    NonNegative,
}

/// One property of one wing, checked at its points.
struct Property<'a> {
    /// What it is, in messages ("the point mass").
    what: &'static str,
    /// Its field.
    value: &'a Quantity,
    /// Where it is written.
    span: Span,
    sign: Sign,
}

/// The first bad point of a property: `(station text, value)`.
type Bad = Option<(String, f64)>;

impl Property<'_> {
    /// The property at a point, and whether it is bad there (at the tunables' defaults).
    fn at(&self, p: &Point, defaults: &[f64], station: impl FnOnce() -> String, bad: &mut Bad) -> ParamExpr {
        let e = self.value.expr.at(p);
        let x = e.eval(defaults);
        let ok = x.is_finite() && if self.sign == Sign::Positive { x > 0.0 } else { x >= 0.0 };
        if !ok && bad.is_none() {
            *bad = Some((station(), x));
        }
        e
    }

    fn report(&self, wing: &Wing, bad: Bad, out: &mut Vec<Diagnostic>) {
        let Some((station, x)) = bad else { return };
        let need = if self.sign == Sign::Positive { "positive" } else { "zero or positive" };
        let found = if x.is_finite() { format!("{x}") } else { format!("{x} (not finite)") };
        out.push(
            Diagnostic::new(
                format!("{} of wing `{}` is {found} at {station}", self.what, wing.name,),
                self.span,
                format!("must be finite and {need} at every point"),
            )
            .with_note(
                "help: this field is evaluated at every mass and joint of the wing (at the tunables' defaults); \
                 check it at sp, y of the point named, for example with min/max or select",
            ),
        );
    }
}

/// Evaluates every wing's properties at its masses and joints; the errors name the points.
pub(super) fn attach(model: &Model, lattice: &mut Lattice) -> Vec<Diagnostic> {
    let defaults: Vec<f64> = model.tunables.iter().map(|t| t.default).collect();
    let mut errors = Vec::new();
    for (w, wing) in model.wings.iter().enumerate() {
        let y_mid = root_midpoint(wing);
        let s = &wing.spans;
        let prop = |what, value, span, sign| Property { what, value, span, sign };
        let mass = prop("the point mass", &wing.point_mass, s.mass, Sign::Positive);
        let c_n = prop("the normal drag", &wing.drag_normal, s.drag, Sign::NonNegative);
        let c_t = prop("the tangential drag", &wing.drag_tangential, s.drag, Sign::NonNegative);
        let mut bad: [Bad; 3] = [None, None, None];
        for m in lattice.masses.iter_mut().filter(|m| m.wing == w) {
            let (sp, y) = (m.span_index as f64 * wing.spacing, m.position[1]);
            let p = field_point(sp, y, y_mid);
            let station =
                || format!("mass (i = {}, row {}), sp = {} m, y = {} m", m.span_index, m.row, metres(sp), metres(y));
            m.props = MassProps {
                mass: mass.at(&p, &defaults, station, &mut bad[0]),
                c_n: c_n.at(&p, &defaults, station, &mut bad[1]),
                c_t: c_t.at(&p, &defaults, station, &mut bad[2]),
            };
        }
        for (pr, b) in [&mass, &c_n, &c_t].into_iter().zip(bad) {
            pr.report(wing, b, &mut errors);
        }
        let kinds = [
            (JointKind::Root, prop("the root stiffness", &wing.stiffness_root, s.stiffness, Sign::NonNegative)),
            (JointKind::Span, prop("the spanwise stiffness", &wing.stiffness_span, s.stiffness, Sign::NonNegative)),
            (JointKind::Chord, prop("the chordwise stiffness", &wing.stiffness_chord, s.stiffness, Sign::NonNegative)),
        ];
        let limit = wing.torque_limit.as_ref().map(|q| prop("the torque limit", q, s.torque_limit, Sign::Positive));
        let mut bad_k: [Bad; 3] = [None, None, None];
        let mut bad_limit: Bad = None;
        for (j, joint) in lattice.joints.iter_mut().enumerate().filter(|(_, j)| j.wing == w) {
            let [sp, y] = joint.point;
            let p = field_point(sp, y, y_mid);
            let station = || format!("joint {j} ({:?}), sp = {} m, y = {} m", joint.kind, metres(sp), metres(y));
            let kind = kinds.iter().position(|(k, _)| *k == joint.kind).unwrap_or(1);
            joint.stiffness = kinds[kind].1.at(&p, &defaults, station, &mut bad_k[kind]);
            joint.torque_limit = match (&limit, joint.actuated) {
                (Some(l), true) => Some(l.at(&p, &defaults, station, &mut bad_limit)),
                _ => None,
            };
        }
        for ((_, pr), b) in kinds.iter().zip(bad_k) {
            pr.report(wing, b, &mut errors);
        }
        if let Some(l) = &limit {
            l.report(wing, bad_limit, &mut errors);
        }
    }
    errors
}
