//! What every stencil shares: the coefficients as expressions, the centre of
//! mass, and the velocity columns of `zeta`, the angles and the body axes.

use super::assemble::Dims;
use super::kinematics::{self, slot, var, JVec};
use super::param_expr;
use crate::ir::{BodyCoefficients, WingCoefficients};
use crate::lattice::Lattice;
use crate::symbolic::jet::Jet;
use crate::symbolic::{Arena, ExprId};
use wing_dsl::model::Model;

/// The shared part of the derivation.
pub(super) struct Frame {
    /// Per-wing coefficients.
    pub(super) wings: Vec<WingCoefficients>,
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
        let com = centre_of_mass(ar, lattice, &wings, &body, dims);
        let (base_cols, omega_cols) = shared_columns(ar, dims, com.c0);
        Frame { wings, body, m_t: com.m_t, mu: com.mu, base_cols, omega_cols }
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
) -> CentreOfMass {
    let mut m_t = body.mass;
    let mut sum_px = ar.num(0.0);
    let mut sum_py = ar.num(0.0);
    for (w, (_, count)) in lattice.wing_ranges.iter().enumerate() {
        let wm = ar.scale(*count as f64, wings[w].mass);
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
    let mut mu: Vec<ExprId> = lattice.masses.iter().map(|m| mu_wing[m.wing]).collect();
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
