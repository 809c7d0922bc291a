//! What every stencil shares: the coefficients as expressions, the centre of
//! mass, and the velocity columns of `zeta`, the angles and the body axes.

use super::assemble::Dims;
use super::kinematics::{self, slot, var, JVec};
use super::param_expr;
use crate::ir::{BodyCoefficients, PointCoefficients, WingCoefficients};
use crate::lattice::Lattice;
use crate::symbolic::jet::Jet;
use crate::symbolic::{Arena, ExprId};
use wing_dsl::model::Model;

/// The shared part of the derivation.
pub(super) struct Frame {
    /// Per-wing coefficients.
    pub(super) wings: Vec<WingCoefficients>,
    /// Per mass and per joint (always filled; kept in the IR only when some wing is not uniform).
    pub(super) points: PointCoefficients,
    /// Per wing: every mass has the wing's `[m, c_n, c_t]` (then one template serves the wing as before).
    pub(super) uniform: Vec<bool>,
    /// Whether every mass and joint has its wing's coefficients (the per-wing table says everything).
    pub(super) all_uniform: bool,
    /// Body coefficients.
    pub(super) body: BodyCoefficients,
    /// Total mass `m_t`.
    pub(super) m_t: ExprId,
    /// `mu` over theta: each mass's share of the total mass (0 for the angles).
    pub(super) mu: Vec<ExprId>,
    /// Velocity columns shared by every stencil, per slot (`None` when absent).
    pub(super) base_cols: Vec<Option<JVec>>,
    /// Body angular velocity columns (empty when rotation is fixed).
    pub(super) omega_cols: Vec<JVec>,
}

impl Frame {
    /// Builds the shared part for a model on its lattice.
    pub(super) fn new(ar: &mut Arena, model: &Model, lattice: &Lattice, dims: &Dims) -> Self {
        let (wings, body) = coefficients(ar, model);
        let points = point_coefficients(ar, lattice);
        let uniform: Vec<bool> = (0..wings.len())
            .map(|w| {
                let c = &wings[w];
                let own = [c.mass, c.c_n, c.c_t];
                lattice.masses.iter().zip(&points.masses).filter(|(m, _)| m.wing == w).all(|(_, p)| *p == own)
            })
            .collect();
        let joints_uniform = lattice.joints.iter().zip(&points.joints).all(|(j, &k)| {
            let c = &wings[j.wing];
            k == if j.kind == wing_model::geometry::JointKind::Chord { c.k_chord } else { c.k_span }
        });
        let all_uniform = joints_uniform && uniform.iter().all(|&u| u);
        let com = centre_of_mass(ar, lattice, &wings, &body, dims, (&points, &uniform));
        let (base_cols, omega_cols) = shared_columns(ar, dims, com.c0);
        Frame { wings, points, uniform, all_uniform, body, m_t: com.m_t, mu: com.mu, base_cols, omega_cols }
    }
}

/// The coefficients of every wing and of the body as expressions in the tunables.
fn coefficients(ar: &mut Arena, model: &Model) -> (Vec<WingCoefficients>, BodyCoefficients) {
    let wings = model
        .wings
        .iter()
        .map(|w| WingCoefficients {
            mass: param_expr(ar, &w.point_mass.expr),
            c_n: param_expr(ar, &w.drag_normal.expr),
            c_t: param_expr(ar, &w.drag_tangential.expr),
            k_span: param_expr(ar, &w.stiffness_span.expr),
            k_chord: param_expr(ar, &w.stiffness_chord.expr),
        })
        .collect();
    let body = BodyCoefficients {
        mass: param_expr(ar, &model.body.mass.expr),
        inertia: [0, 1, 2].map(|a| param_expr(ar, &model.body.inertia[a].expr)),
        drag: [0, 1, 2].map(|a| param_expr(ar, &model.body.drag[a].expr)),
    };
    (wings, body)
}

/// The coefficients of every mass and joint, from the lattice's per-point expressions
/// (the same ids as the wing's for a property without coordinates: the arena hash-conses).
fn point_coefficients(ar: &mut Arena, lattice: &Lattice) -> PointCoefficients {
    let masses = lattice
        .masses
        .iter()
        .map(|m| [param_expr(ar, &m.props.mass), param_expr(ar, &m.props.c_n), param_expr(ar, &m.props.c_t)])
        .collect();
    let joints = lattice.joints.iter().map(|j| param_expr(ar, &j.stiffness)).collect();
    PointCoefficients { masses, joints }
}

/// Total mass, the nominal centre of mass `(c0x, c0y)` and `mu`.
struct CentreOfMass {
    m_t: ExprId,
    c0: [ExprId; 2],
    mu: Vec<ExprId>,
}

fn centre_of_mass(
    ar: &mut Arena,
    lattice: &Lattice,
    wings: &[WingCoefficients],
    body: &BodyCoefficients,
    dims: &Dims,
    (points, uniform): (&PointCoefficients, &[bool]),
) -> CentreOfMass {
    let mut m_t = body.mass;
    let mut sum_px = ar.num(0.0);
    let mut sum_py = ar.num(0.0);
    for (w, &(first, count)) in lattice.wing_ranges.iter().enumerate() {
        if !uniform[w] {
            // a field over the planform: every mass its own
            let range = first..first + count;
            let ms: Vec<ExprId> = points.masses[range.clone()].iter().map(|p| p[0]).collect();
            let xs: Vec<ExprId> =
                range.clone().map(|i| ar.scale(lattice.masses[i].position[0], ms[i - first])).collect();
            let ys: Vec<ExprId> = range.map(|i| ar.scale(lattice.masses[i].position[1], ms[i - first])).collect();
            let (wm, tx, ty) = (ar.add_many(&ms), ar.add_many(&xs), ar.add_many(&ys));
            m_t = ar.add(m_t, wm);
            sum_px = ar.add(sum_px, tx);
            sum_py = ar.add(sum_py, ty);
            continue;
        }
        let wm = ar.scale(count as f64, wings[w].mass);
        m_t = ar.add(m_t, wm);
        let (sx, sy) = lattice
            .masses
            .iter()
            .filter(|m| m.wing == w)
            .fold((0.0, 0.0), |acc, m| (acc.0 + m.position[0], acc.1 + m.position[1]));
        let tx = ar.scale(sx, wings[w].mass);
        let ty = ar.scale(sy, wings[w].mass);
        sum_px = ar.add(sum_px, tx);
        sum_py = ar.add(sum_py, ty);
    }
    let c0x = ar.div(sum_px, m_t);
    let c0y = ar.div(sum_py, m_t);
    let mu_wing: Vec<ExprId> = wings.iter().map(|w| ar.div(w.mass, m_t)).collect();
    let mut mu: Vec<ExprId> = Vec::with_capacity(dims.n_theta);
    for (m, p) in lattice.masses.iter().zip(&points.masses) {
        mu.push(if uniform[m.wing] { mu_wing[m.wing] } else { ar.div(p[0], m_t) });
    }
    let zero = ar.num(0.0);
    mu.resize(dims.n_theta, zero);
    CentreOfMass { m_t, c0: [c0x, c0y], mu }
}

/// The velocity columns every stencil shares: `zeta' -> -G e_z`, angle `k` ->
/// `-G (E_k x c)`, free axis `a` -> `R^T e_a`; and the angular velocity columns.
fn shared_columns(ar: &mut Arena, dims: &Dims, c0: [ExprId; 2]) -> (Vec<Option<JVec>>, Vec<JVec>) {
    let zero = ar.num(0.0);
    let orient = kinematics::orientation(ar, dims.rot, dims.free_axes);
    let zeta_jet = Jet::variable(ar, zero, var::ZETA);
    let c_vec: JVec = [Jet::constant(c0[0]), Jet::constant(c0[1]), zeta_jet];
    let nil = Jet::num(ar, 0.0);
    let one = Jet::num(ar, 1.0);
    let e_z: JVec = [nil.clone(), nil, one];
    let g_ez = kinematics::mat_vec(ar, &orient.g, &e_z);
    let zeta_col = kinematics::neg_vec(ar, &g_ez);
    let com_angle_cols: Vec<JVec> = orient
        .omega_cols
        .iter()
        .map(|e| {
            let ec = kinematics::cross(ar, e, &c_vec);
            let gec = kinematics::mat_vec(ar, &orient.g, &ec);
            kinematics::neg_vec(ar, &gec)
        })
        .collect();
    let mut base_cols: Vec<Option<JVec>> = vec![None; slot::COUNT];
    base_cols[slot::ZETA] = Some(zeta_col);
    for (k, c) in com_angle_cols.into_iter().enumerate() {
        base_cols[slot::ANGLE0 + k] = Some(c);
    }
    for a in 0..3 {
        if dims.free_axes[a] {
            base_cols[slot::R0 + a] = Some(orient.rt_axes[a].clone());
        }
    }
    (base_cols, orient.omega_cols)
}
