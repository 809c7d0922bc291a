//! Stencil templates: the kinetic-energy and dissipation terms of one stencil
//! shape, derived once as Taylor jets and compiled to a tape that every mass of
//! that shape instantiates (see docs/model.md#the-bilinear-model).

use super::kinematics::{self, slot, var, JVec};
use crate::ir::WingCoefficients;
use crate::lattice::LatticeMass;
use crate::symbolic::jet::{self, Jet};
use crate::symbolic::tape::Tape;
use crate::symbolic::{Arena, ExprId};

/// Where a mass sits along its spanwise row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum SpanKind {
    /// Inner and outer neighbour are masses.
    Interior,
    /// `i = 1` with an outer neighbour (the inner one is the root point).
    First,
    /// The tip, with an inner mass.
    Tip,
    /// `i = 1` and also the tip.
    Single,
}

/// Where a mass sits along its chordwise line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum ChordKind {
    /// Both chordwise neighbours are masses.
    Both,
    /// Only the next one (`k + 1`).
    NextOnly,
    /// Only the previous one (`k - 1`).
    PrevOnly,
    /// A single mass on its chordwise line.
    Alone,
}

impl SpanKind {
    /// The span kind of a lattice mass.
    pub(super) fn of(m: &LatticeMass) -> Self {
        match (m.span_in.is_some() || m.span_index > 1, m.span_out.is_some()) {
            (true, true) => SpanKind::Interior,
            (false, true) => SpanKind::First,
            (true, false) => SpanKind::Tip,
            (false, false) => SpanKind::Single,
        }
    }
}

impl ChordKind {
    /// The chord kind of a lattice mass.
    pub(super) fn of(m: &LatticeMass) -> Self {
        match (m.chord_prev.is_some(), m.chord_next.is_some()) {
            (true, true) => ChordKind::Both,
            (false, true) => ChordKind::NextOnly,
            (true, false) => ChordKind::PrevOnly,
            (false, false) => ChordKind::Alone,
        }
    }
}

/// What a template entry contributes to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum Target {
    /// Kinetic energy Hessian, theta slots (s, t).
    Kin(usize, usize),
    /// Kinetic, theta slot s, translation axis a.
    KinCross(usize, usize),
    /// Kinetic, translation axes (a, b).
    KinRR(usize, usize),
    /// `R_theta,theta(0)`, slots (s, t).
    D(usize, usize),
    /// `R_theta,r(0)`, slot s, axis a.
    L0(usize, usize),
    /// `d R_{theta_s, r_a} / d x`: slot s, axis a, local var x.
    L1(usize, usize, u8),
    /// `R_rr(0)`, axes (a, b).
    R0(usize, usize),
    /// `d R_ab / d x`.
    RGrad(usize, usize, u8),
    /// `d^2 R_ab / d x d y`, `x <= y`.
    RHess(usize, usize, u8, u8),
}

/// A derived stencil: targets and the tape computing their values from
/// `(tunables..., px, py)`.
pub(super) struct Template {
    /// What each tape output contributes to.
    pub(super) targets: Vec<Target>,
    /// Computes the target values.
    pub(super) tape: Tape,
    /// Whether some value depends on a tunable (then it is evaluated symbolically).
    pub(super) symbolic: bool,
}

/// The columns `A_s` of the body-frame velocity (one per slot, `None` when absent)
/// and the damping matrix of a stencil, to derive a [`Template`] from.
pub(super) struct StencilPhysics {
    /// `A_s` per slot.
    pub(super) columns: Vec<Option<JVec>>,
    /// `C`: 3x3 jets, body frame.
    pub(super) damping: [[Jet; 3]; 3],
    /// Mass for the translational kinetic energy.
    pub(super) mass: ExprId,
    /// Extra angular kinetic energy `1/2 w^T diag(J) w` (body only).
    pub(super) rot_inertia: Option<[ExprId; 3]>,
    /// Angular velocity columns (for `rot_inertia`).
    pub(super) omega_cols: Vec<JVec>,
}

/// Derives the template of a stencil: every non-zero kinetic and dissipation term per target.
pub(super) fn derive_template(ar: &mut Arena, phys: &StencilPhysics, n_tunables: usize) -> Template {
    let mut out: Vec<(Target, ExprId)> = Vec::new();
    let cols = &phys.columns;
    // C A_t for every present slot
    let mut c_cols: Vec<Option<JVec>> = Vec::new();
    for c in cols {
        c_cols.push(c.as_ref().map(|a| kinematics::mat_vec(ar, &phys.damping, a)));
    }
    let vars: Vec<u8> = (0..var::COUNT as u8).collect();
    for s in 0..slot::COUNT {
        let Some(a_s) = &cols[s] else { continue };
        for t in s..slot::COUNT {
            let (Some(a_t), Some(ca_t)) = (&cols[t], &c_cols[t]) else { continue };
            let r = kinematics::dot(ar, a_s, ca_t);
            let kin = kinematics::dot(ar, a_s, a_t);
            let mut kin0 = ar.mul(phys.mass, kin.c0);
            if let Some(j) = phys.rot_inertia {
                let ang = |x: usize| x.checked_sub(slot::ANGLE0).filter(|k| *k < 3);
                if let (Some(p), Some(q)) = (ang(s), ang(t)) {
                    let (wp, wq) = (&phys.omega_cols[p], &phys.omega_cols[q]);
                    let mut acc = ar.num(0.0);
                    for axis in 0..3 {
                        let prod = jet::mul(ar, &wp[axis], &wq[axis]);
                        let term = ar.mul(j[axis], prod.c0);
                        acc = ar.add(acc, term);
                    }
                    kin0 = ar.add(kin0, acc);
                }
            }
            let theta_s = slot::is_theta(s);
            let theta_t = slot::is_theta(t);
            match (theta_s, theta_t) {
                (true, true) => {
                    out.push((Target::D(s, t), r.c0));
                    out.push((Target::Kin(s, t), kin0));
                }
                (true, false) => {
                    let axis = t - slot::R0;
                    out.push((Target::L0(s, axis), r.c0));
                    out.push((Target::KinCross(s, axis), kin0));
                    for &x in &vars {
                        let d = r.d1(ar, x);
                        out.push((Target::L1(s, axis, x), d));
                    }
                }
                (false, true) => unreachable!("slots are ordered theta first"),
                (false, false) => {
                    let (a, b) = (s - slot::R0, t - slot::R0);
                    out.push((Target::R0(a, b), r.c0));
                    out.push((Target::KinRR(a, b), kin0));
                    for &x in &vars {
                        let d = r.d1(ar, x);
                        out.push((Target::RGrad(a, b, x), d));
                        for &y in &vars[x as usize..] {
                            let h = r.d2(ar, x, y);
                            out.push((Target::RHess(a, b, x, y), h));
                        }
                    }
                }
            }
        }
    }
    out.retain(|(_, e)| !ar.is_zero(*e));
    let symbolic = out.iter().any(|(_, e)| ar.free_symbols(*e).iter().any(|&k| (k as usize) < n_tunables));
    let exprs: Vec<ExprId> = out.iter().map(|p| p.1).collect();
    Template { targets: out.into_iter().map(|p| p.0).collect(), tape: Tape::compile(ar, &exprs), symbolic }
}

/// The shape of a mass stencil.
pub(super) struct MassShape {
    /// Position along the spanwise row.
    pub(super) span: SpanKind,
    /// Position along the chordwise line.
    pub(super) chord: ChordKind,
    /// Side of the body: +1 right, -1 left.
    pub(super) side: f64,
    /// Lattice spacing `d`.
    pub(super) d: f64,
}

/// What every mass template shares.
pub(super) struct MassContext<'a> {
    /// The position symbols.
    pub(super) px: ExprId,
    /// See `px`.
    pub(super) py: ExprId,
    /// The wing's coefficients.
    pub(super) coeffs: &'a WingCoefficients,
    /// Velocity columns shared by every stencil.
    pub(super) base_cols: &'a [Option<JVec>],
    /// Body angular velocity columns.
    pub(super) omega_cols: &'a [JVec],
    /// Number of tunable parameters.
    pub(super) n_tunables: usize,
}

/// The template of one mass stencil shape (see docs/model.md#generalized-coordinates and
/// docs/model.md#fluid-and-body-drag).
pub(super) fn mass_template(ar: &mut Arena, shape: MassShape, cx: &MassContext) -> Template {
    let zero = ar.num(0.0);
    let zv = |ar: &mut Arena, v: u8| Jet::variable(ar, zero, v);
    let num = |ar: &mut Arena, x: f64| Jet::num(ar, x);
    let (s, d) = (shape.side, shape.d);
    let z_self = zv(ar, var::Z_SELF);
    // spanwise tangent t_s = P(i+1) - P(i-1) (root point z = 0; one-sided at the tip)
    let ts_x = match shape.span {
        SpanKind::Interior | SpanKind::First => 2.0 * s * d,
        SpanKind::Tip | SpanKind::Single => s * d,
    };
    let ts_z = match shape.span {
        SpanKind::Interior => {
            let (o, i) = (zv(ar, var::Z_OUT), zv(ar, var::Z_IN));
            jet::sub(ar, &o, &i)
        }
        SpanKind::First => zv(ar, var::Z_OUT),
        SpanKind::Tip => {
            let i = zv(ar, var::Z_IN);
            jet::sub(ar, &z_self, &i)
        }
        SpanKind::Single => z_self.clone(),
    };
    let t_s: JVec = [num(ar, ts_x), num(ar, 0.0), ts_z];
    let t_c: JVec = match shape.chord {
        ChordKind::Both => {
            let (nx, pv) = (zv(ar, var::Z_NEXT), zv(ar, var::Z_PREV));
            [num(ar, 0.0), num(ar, 2.0 * d), jet::sub(ar, &nx, &pv)]
        }
        ChordKind::NextOnly => {
            let nx = zv(ar, var::Z_NEXT);
            [num(ar, 0.0), num(ar, d), jet::sub(ar, &nx, &z_self)]
        }
        ChordKind::PrevOnly => {
            let pv = zv(ar, var::Z_PREV);
            [num(ar, 0.0), num(ar, d), jet::sub(ar, &z_self, &pv)]
        }
        ChordKind::Alone => [num(ar, 0.0), num(ar, 1.0), num(ar, 0.0)],
    };
    let cr = kinematics::cross(ar, &t_s, &t_c);
    let norm2 = kinematics::dot(ar, &cr, &cr);
    let inv = jet::rsqrt(ar, &norm2);
    let sign = ar.num(s);
    let cr = kinematics::scale_vec(ar, sign, &cr);
    let normal: JVec = [jet::mul(ar, &cr[0], &inv), jet::mul(ar, &cr[1], &inv), jet::mul(ar, &cr[2], &inv)];
    // C = c_t I + (c_n - c_t) n n^T
    let dc = ar.sub(cx.coeffs.c_n, cx.coeffs.c_t);
    let damping: [[Jet; 3]; 3] = std::array::from_fn(|r| {
        std::array::from_fn(|c| {
            let nn = jet::mul(ar, &normal[r], &normal[c]);
            let mut e = jet::scale(ar, dc, &nn);
            if r == c {
                let ct = Jet::constant(cx.coeffs.c_t);
                e = jet::add(ar, &e, &ct);
            }
            e
        })
    });
    // velocity columns: z' -> e_z; angles -> E_k x (p + z e_z) - G (E_k x c); the rest shared
    let mut columns = cx.base_cols.to_vec();
    let e_z: JVec = [num(ar, 0.0), num(ar, 0.0), num(ar, 1.0)];
    columns[slot::Z] = Some(e_z);
    let pos: JVec = [Jet::constant(cx.px), Jet::constant(cx.py), z_self];
    for (k, e) in cx.omega_cols.iter().enumerate() {
        let own = kinematics::cross(ar, e, &pos);
        let com = columns[slot::ANGLE0 + k].clone().expect("angle column present when rotation is free");
        columns[slot::ANGLE0 + k] = Some(kinematics::add_vec(ar, &own, &com));
    }
    let phys = StencilPhysics { columns, damping, mass: cx.coeffs.mass, rot_inertia: None, omega_cols: Vec::new() };
    derive_template(ar, &phys, cx.n_tunables)
}
