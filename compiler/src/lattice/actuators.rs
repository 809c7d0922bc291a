//! Which joints carry actuators: each wing's `actuate` selection applied to its joints
//! (docs/language.md#actuator-sets). A mirrored wing copies the selection, which is
//! written in the wing's own (sp, y) frame, so it picks the mirror images.

use super::fields::{field_point, root_midpoint};
use super::{Lattice, LatticeJoint};
use wing_dsl::model::{Actuation, JointClass, Model, ParamExpr, Selector, SelectorFilter, Wing};
use wing_dsl::Diagnostic;
use wing_model::geometry::JointKind;

/// How far (in spacings) a station may be from the joint it names.
const STATION_TOLERANCE: f64 = 0.5;

/// Whether a joint belongs to a class (`spanwise` includes the root joints).
fn in_class(kind: JointKind, class: JointClass) -> bool {
    match class {
        JointClass::Root => kind == JointKind::Root,
        JointClass::Spanwise => kind != JointKind::Chord,
        JointClass::Chordwise => kind == JointKind::Chord,
    }
}

/// Marks the actuated joints; errors: a selector that picks no joint, a station with no
/// joint of its class nearby, a model without any actuator.
pub(super) fn select(model: &Model, lattice: &mut Lattice) -> Vec<Diagnostic> {
    let mut errors = Vec::new();
    for (w, wing) in model.wings.iter().enumerate() {
        let joints: Vec<&mut LatticeJoint> = lattice.joints.iter_mut().filter(|j| j.wing == w).collect();
        match &wing.actuate {
            Actuation::None => {}
            Actuation::Spanwise => mark(joints, |j| j.kind != JointKind::Chord),
            Actuation::Root => mark(joints, |j| j.kind == JointKind::Root),
            Actuation::Select(selectors) => {
                let mut joints = joints;
                for s in selectors {
                    match picks(wing, s, &joints) {
                        Ok(chosen) => {
                            for i in chosen {
                                joints[i].actuated = true;
                            }
                        }
                        // a mirror repeats its original's selection on the same lattice: one report
                        Err(_) if wing.mirror_of.is_some() => {}
                        Err(d) => errors.push(d),
                    }
                }
            }
        }
    }
    if errors.is_empty() && lattice.n_actuators() == 0 {
        let at = model.wings.first().map(|w| w.spans.actuate).unwrap_or_default();
        errors.push(
            Diagnostic::new("the model has no actuator", at, "no wing selects a joint")
                .with_note("help: give at least one wing an `actuate` selection, for example `actuate = root`"),
        );
    }
    errors
}

fn mark(joints: Vec<&mut LatticeJoint>, f: impl Fn(&LatticeJoint) -> bool) {
    for j in joints {
        j.actuated = f(j);
    }
}

/// The indices (into `joints`) a selector picks.
fn picks(wing: &Wing, s: &Selector, joints: &[&mut LatticeJoint]) -> Result<Vec<usize>, Diagnostic> {
    let class: Vec<usize> = (0..joints.len()).filter(|&i| in_class(joints[i].kind, s.class)).collect();
    let name = s.class.name();
    match &s.filter {
        SelectorFilter::All => {
            if class.is_empty() {
                return Err(empty(wing, s, format!("wing `{}` has no {name} joints", wing.name)));
            }
            Ok(class)
        }
        SelectorFilter::Where { op, lhs, rhs } => {
            let y_mid = root_midpoint(wing);
            let num = |e: &ParamExpr| if let ParamExpr::Num(x) = e { *x } else { f64::NAN };
            let chosen: Vec<usize> = class
                .iter()
                .copied()
                .filter(|&i| {
                    let p = field_point(joints[i].point[0], joints[i].point[1], y_mid);
                    op.holds(num(&lhs.at(&p)), num(&rhs.at(&p)))
                })
                .collect();
            if chosen.is_empty() {
                let (lo, hi) = class.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &i| {
                    (lo.min(joints[i].point[0]), hi.max(joints[i].point[0]))
                });
                return Err(empty(
                    wing,
                    s,
                    format!(
                        "the {name} joints of wing `{}` lie at sp from {} m to {} m",
                        wing.name,
                        metres(lo),
                        metres(hi)
                    ),
                ));
            }
            Ok(chosen)
        }
        SelectorFilter::At([sp, y]) => {
            let dist = |i: usize| (joints[i].point[0] - sp).hypot(joints[i].point[1] - y);
            let nearest = class.iter().copied().min_by(|&a, &b| dist(a).total_cmp(&dist(b)));
            match nearest {
                Some(i) if dist(i) <= STATION_TOLERANCE * wing.spacing => Ok(vec![i]),
                Some(i) => Err(empty(
                    wing,
                    s,
                    format!(
                        "the nearest {name} joint is at sp = {} m, y = {} m; stations lie on the lattice (spacing {} m)",
                        metres(joints[i].point[0]),
                        metres(joints[i].point[1]),
                        wing.spacing
                    ),
                )),
                None => Err(empty(wing, s, format!("wing `{}` has no {name} joints", wing.name))),
            }
        }
    }
}

/// A coordinate for a message: metres, rounded to a nanometre.
pub(super) fn metres(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

fn empty(wing: &Wing, s: &Selector, help: String) -> Diagnostic {
    Diagnostic::new(
        format!("this actuator selection of wing `{}` selects no joint", wing.name),
        s.span,
        "selects nothing",
    )
    .with_note(format!("help: {help}"))
}
