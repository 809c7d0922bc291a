//! Symbolic derivation of the bilinear model (7) (docs/model.md#the-bilinear-model).
//!
//! The kinetic energy and the Rayleigh dissipation function are sums of
//! per-mass terms, and each mass sees only its *stencil*: its own `z`, its
//! neighbours' `z` (through the normal), the angles, and the centre-of-mass
//! coordinate `zeta = mu^T z`. So the derivation works per stencil shape
//! (spanwise position x chordwise position x wing): the body-frame velocity map
//! and the normal are built as order-2 Taylor jets with the mass position
//! `(px, py)` as symbols, the needed Taylor coefficients are extracted once, and
//! the resulting template is compiled to a tape and instantiated per mass.
//! Compile time is linear in the number of masses and every result keeps the
//! `E^T C E` structure (O(n) stored entries).
//!
//! The sections, in order: `frame` (coefficients, centre of mass, shared
//! velocity columns), `stencils` (the body, the masses by template, the
//! joints), `assemble` (placing values and collecting the matrices);
//! `template` derives one stencil shape.

mod assemble;
mod frame;
pub mod kinematics;
mod stencils;
mod template;

use crate::ir::SymbolicBilinear;
use crate::lattice::Lattice;
use crate::symbolic::{Arena, ExprId};
use assemble::{Accumulator, Dims};
use frame::Frame;
use stencils::Stencils;
use wing_dsl::model::{Model, ParamExpr};

/// Converts a front-end expression into the arena (tunable `i` is symbol `i`).
pub fn param_expr(ar: &mut Arena, e: &ParamExpr) -> ExprId {
    match e {
        ParamExpr::Num(x) => ar.num(*x),
        ParamExpr::Tunable(i) => ExprId(*i as u32),
        ParamExpr::Add(a, b) => {
            let (a, b) = (param_expr(ar, a), param_expr(ar, b));
            ar.add(a, b)
        }
        ParamExpr::Sub(a, b) => {
            let (a, b) = (param_expr(ar, a), param_expr(ar, b));
            ar.sub(a, b)
        }
        ParamExpr::Mul(a, b) => {
            let (a, b) = (param_expr(ar, a), param_expr(ar, b));
            ar.mul(a, b)
        }
        ParamExpr::Div(a, b) => {
            let (a, b) = (param_expr(ar, a), param_expr(ar, b));
            ar.div(a, b)
        }
        ParamExpr::Pow(a, b) => {
            let (a, b) = (param_expr(ar, a), param_expr(ar, b));
            ar.pow(a, b)
        }
        ParamExpr::Neg(a) => {
            let a = param_expr(ar, a);
            ar.neg(a)
        }
        ParamExpr::Func(f, a) => {
            let a = param_expr(ar, a);
            ar.func(*f, a)
        }
        // Folded per point by the lattice (`ParamExpr::at`); the front end keeps tunables out
        // of these, so what reaches here is a number (NaN for a bare coordinate).
        ParamExpr::Coord(_) | ParamExpr::Min(..) | ParamExpr::Max(..) | ParamExpr::Select(_) => {
            ar.num(if e.is_constant() { e.eval(&[]) } else { f64::NAN })
        }
    }
}

/// Derives the symbolic bilinear model of a checked model on its lattice.
pub fn derive(model: &Model, lattice: Lattice) -> SymbolicBilinear {
    let mut ar = Arena::new();
    // tunable `k` is symbol `k`; the mass position symbols follow
    for t in &model.tunables {
        ar.symbol(&t.name);
    }
    let px = ar.symbol("px");
    let py = ar.symbol("py");
    let dims = Dims::new(lattice.masses.len(), model.body.rotation_free, model.body.free_axes, model.tunables.len());
    let frame = Frame::new(&mut ar, model, &lattice, &dims);
    let mut acc = Accumulator::default();
    let stencils = Stencils { model, lattice: &lattice, frame: &frame, dims: &dims, px, py };
    stencils.body(&mut ar, &mut acc);
    stencils.masses(&mut ar, &mut acc);
    let n_act = stencils::joints(&mut ar, &mut acc, &lattice, &frame.points.joints);
    let m = assemble::collect(&mut ar, acc, &dims, n_act);
    let v_y = velocity_expr(model, &mut ar);
    let torque_limits = torque_limit_exprs(&lattice, &mut ar);
    let Frame { wings, points, all_uniform, body, m_t, mu, .. } = frame;
    SymbolicBilinear {
        model: model.clone(),
        arena: ar,
        tunables: model.tunables.clone(),
        lattice,
        wings,
        points: if all_uniform { None } else { Some(points) },
        body,
        mu,
        m_t,
        v_y,
        j0: m.j0,
        k: m.k,
        d: m.d,
        b: m.b,
        l0: m.l0,
        l1: m.l1,
        r0: m.r0,
        r_grad: m.r_grad,
        r_hess: m.r_hess,
        kinetic_cross: m.kinetic_cross,
        kinetic_rr: m.kinetic_rr,
        torque_limits,
    }
}

/// Each actuator's torque limit in the arena (NaN where its wing sets none), or `None` when
/// the model sets no limit at all, so that models without limits emit exactly as before.
fn torque_limit_exprs(lattice: &Lattice, ar: &mut Arena) -> Option<Vec<ExprId>> {
    let actuated = || lattice.joints.iter().filter(|j| j.actuated);
    if actuated().all(|j| j.torque_limit.is_none()) {
        return None;
    }
    Some(
        actuated()
            .map(|j| match &j.torque_limit {
                Some(e) => param_expr(ar, e),
                None => ar.num(f64::NAN),
            })
            .collect(),
    )
}

/// The target speed: the gait block's velocity, else a parameter named `v_y`,
/// else two body lengths per second (the paper's choice).
fn velocity_expr(model: &Model, ar: &mut Arena) -> ExprId {
    if let Some(v) = &model.gait.velocity {
        return param_expr(ar, &v.expr);
    }
    if let Some(i) = model.tunables.iter().position(|t| t.name == "v_y") {
        return ExprId(i as u32);
    }
    if let Some(p) = model.params.iter().find(|p| p.name == "v_y") {
        return ar.num(p.value);
    }
    ar.num(2.0 * model.body.size[1])
}
