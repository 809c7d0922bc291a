//! The symbolic bilinear model: the compiler's output IR.
//!
//! Every stored entry is an expression over the tunable parameters (a number
//! when none is involved). The code generators write this IR out; the
//! in-process path evaluates it with [`SymbolicBilinear::evaluate`]. Both give
//! the same [`wing_model::BilinearModel`].

use crate::lattice::Lattice;
use crate::symbolic::tape::Tape;
use crate::symbolic::{Arena, ExprId};
use wing_dsl::model::{Model, Tunable};
use wing_model::bilinear::{BilinearModel, BilinearParts, ModelError};
use wing_model::geometry::{BodyInfo, Geometry, JointInfo, MassInfo, WingInfo};
use wing_model::sparse::{ComMatrix, ComRows, Csc};

/// A sparse matrix (CSC) whose values are expressions.
#[derive(Clone, Debug, PartialEq)]
pub struct SymbolicMatrix {
    /// Rows.
    pub nrows: usize,
    /// Columns.
    pub ncols: usize,
    /// Column pointers (length `ncols + 1`).
    pub col_ptr: Vec<usize>,
    /// Row index per entry (sorted within a column).
    pub row_idx: Vec<usize>,
    /// Value per entry.
    pub values: Vec<ExprId>,
}

impl SymbolicMatrix {
    /// Builds from `(row, col) -> value` entries (already merged, any order).
    pub fn from_entries(nrows: usize, ncols: usize, mut entries: Vec<((usize, usize), ExprId)>) -> Self {
        entries.sort_unstable_by_key(|((r, c), _)| (*c, *r));
        let mut col_ptr = vec![0usize; ncols + 1];
        let mut row_idx = Vec::with_capacity(entries.len());
        let mut values = Vec::with_capacity(entries.len());
        for ((r, c), v) in entries {
            col_ptr[c + 1] += 1;
            row_idx.push(r);
            values.push(v);
        }
        for j in 0..ncols {
            col_ptr[j + 1] += col_ptr[j];
        }
        SymbolicMatrix { nrows, ncols, col_ptr, row_idx, values }
    }

    /// Stored entries.
    pub fn nnz(&self) -> usize {
        self.values.len()
    }

    fn with_values(&self, values: Vec<f64>) -> Csc {
        Csc {
            nrows: self.nrows,
            ncols: self.ncols,
            col_ptr: self.col_ptr.clone(),
            row_idx: self.row_idx.clone(),
            values,
        }
    }
}

/// Per-wing coefficients as expressions over the tunables.
#[derive(Clone, Debug, PartialEq)]
pub struct WingCoefficients {
    /// Point mass `m_i`.
    pub mass: ExprId,
    /// Normal drag `c_n`.
    pub c_n: ExprId,
    /// Tangential drag `c_t`.
    pub c_t: ExprId,
    /// Spanwise joint stiffness.
    pub k_span: ExprId,
    /// Chordwise joint stiffness.
    pub k_chord: ExprId,
}

/// Coefficients per mass and per joint, for models whose properties vary over a wing (or
/// whose root stiffness differs from the spanwise one); uniform models have none and keep
/// the per-wing table (docs/model.md#fields-over-the-planform).
#[derive(Clone, Debug, PartialEq)]
pub struct PointCoefficients {
    /// Per mass in theta order: `[m_i, c_n, c_t]`.
    pub masses: Vec<[ExprId; 3]>,
    /// Per joint in joint order: the stiffness `k_j`.
    pub joints: Vec<ExprId>,
}

/// The body's coefficients as expressions.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyCoefficients {
    /// `m_b`.
    pub mass: ExprId,
    /// `J_b` diagonal.
    pub inertia: [ExprId; 3],
    /// `(a_bx, a_by, a_bz)`.
    pub drag: [ExprId; 3],
}

/// The bilinear model (7) with symbolic values: what code generation emits.
///
/// Structured matrices are cores over the extended coordinates `(theta, zeta)`
/// (see `wing_model::sparse`); `mu` gives the extra row `zeta = mu^T theta`.
#[derive(Clone, Debug)]
pub struct SymbolicBilinear {
    /// The checked model it was compiled from.
    pub model: Model,
    /// The expression arena owning every value.
    pub arena: Arena,
    /// Tunable parameters: symbol `k` of the arena is tunable `k`.
    pub tunables: Vec<Tunable>,
    /// The lattice (geometry tables).
    pub lattice: Lattice,
    /// Per-wing coefficients (what every mass and joint of a uniform wing has).
    pub wings: Vec<WingCoefficients>,
    /// Per mass and per joint, when some property varies (then they replace `wings`).
    pub points: Option<PointCoefficients>,
    /// Body coefficients.
    pub body: BodyCoefficients,
    /// `mu` over theta (length n_theta).
    pub mu: Vec<ExprId>,
    /// `m_t`.
    pub m_t: ExprId,
    /// The target speed `v_y`.
    pub v_y: ExprId,
    /// Core of `J0`.
    pub j0: SymbolicMatrix,
    /// Core of `K`.
    pub k: SymbolicMatrix,
    /// Core of `D`.
    pub d: SymbolicMatrix,
    /// `B`, n_theta x l.
    pub b: SymbolicMatrix,
    /// Core of `R_theta,r(0)`, (n_theta + 1) x n_r.
    pub l0: SymbolicMatrix,
    /// Cores of the linear part of `L` per free axis.
    pub l1: Vec<SymbolicMatrix>,
    /// `R_rr(0)`, n_r x n_r row-major.
    pub r0: Vec<ExprId>,
    /// Gradients of `R_rr` entries over the extended coordinates (length n_theta + 1 each).
    pub r_grad: Vec<Vec<ExprId>>,
    /// Cores of the Hessians of `R_rr` entries.
    pub r_hess: Vec<SymbolicMatrix>,
    /// Core of the theta-r block of the mass matrix at 0 (zero by construction; kept as a check).
    pub kinetic_cross: SymbolicMatrix,
    /// The r-r block of the mass matrix at 0 (`m_t I` by construction; kept as a check).
    pub kinetic_rr: Vec<ExprId>,
    /// The torque limit of each actuator (entries of `u`), NaN where its wing sets none;
    /// `None` when no actuator has one. The emitters carry it; [`SymbolicBilinear::evaluate`]
    /// evaluates the same limits from the lattice ([`SymbolicBilinear::torque_limits`]).
    pub torque_limits: Option<Vec<ExprId>>,
}

/// Every expression of a [`SymbolicBilinear`] in one fixed order, for one-pass evaluation.
fn all_values(s: &SymbolicBilinear) -> Vec<ExprId> {
    let mut v = Vec::new();
    for w in &s.wings {
        v.extend([w.mass, w.c_n, w.c_t, w.k_span, w.k_chord]);
    }
    v.push(s.body.mass);
    v.extend(s.body.inertia);
    v.extend(s.body.drag);
    v.extend(&s.mu);
    v.push(s.m_t);
    v.push(s.v_y);
    for m in [&s.j0, &s.k, &s.d, &s.b, &s.l0] {
        v.extend(&m.values);
    }
    for m in &s.l1 {
        v.extend(&m.values);
    }
    v.extend(&s.r0);
    for g in &s.r_grad {
        v.extend(g);
    }
    for m in &s.r_hess {
        v.extend(&m.values);
    }
    v
}

/// The values behind the geometry tables: per mass `[m, c_n, c_t]` and per joint `k_j`, at `params`.
fn point_values(s: &SymbolicBilinear, params: &[f64]) -> (Vec<[f64; 3]>, Vec<f64>) {
    let ev = |e: ExprId| s.arena.eval(e, params);
    if let Some(p) = &s.points {
        let masses = p.masses.iter().map(|m| m.map(ev)).collect();
        return (masses, p.joints.iter().map(|&k| ev(k)).collect());
    }
    let wing_vals: Vec<[f64; 5]> =
        s.wings.iter().map(|c| [ev(c.mass), ev(c.c_n), ev(c.c_t), ev(c.k_span), ev(c.k_chord)]).collect();
    let masses = s.lattice.masses.iter().map(|m| [0, 1, 2].map(|k| wing_vals[m.wing][k])).collect();
    let joints =
        s.lattice
            .joints
            .iter()
            .map(|j| {
                if j.kind == wing_model::geometry::JointKind::Chord {
                    wing_vals[j.wing][4]
                } else {
                    wing_vals[j.wing][3]
                }
            })
            .collect();
    (masses, joints)
}

impl SymbolicBilinear {
    /// Number of masses.
    pub fn n_masses(&self) -> usize {
        self.lattice.masses.len()
    }

    /// Number of theta coordinates.
    pub fn n_theta(&self) -> usize {
        self.mu.len()
    }

    /// Default values of the tunables.
    pub fn default_params(&self) -> Vec<f64> {
        self.tunables.iter().map(|t| t.default).collect()
    }

    /// The values of the expressions `ids` (of this model's arena) at the given tunable
    /// values; for checks of parts [`SymbolicBilinear::evaluate`] does not return, such as
    /// [`SymbolicBilinear::kinetic_cross`].
    pub fn evaluate_exprs(&self, ids: &[ExprId], params: &[f64]) -> Vec<f64> {
        let tape = Tape::compile(&self.arena, ids);
        let (mut scratch, mut out) = (Vec::new(), Vec::new());
        tape.eval_f64(params, &mut scratch, &mut out);
        out
    }

    /// The numeric geometry tables at the given tunable values.
    pub fn geometry(&self, params: &[f64]) -> Geometry {
        let ev = |e: ExprId| self.arena.eval(e, params);
        let model = &self.model;
        let wings = model
            .wings
            .iter()
            .enumerate()
            .map(|(w, wing)| WingInfo {
                name: wing.name.clone(),
                side: wing.side.sign(),
                spacing: wing.spacing,
                first_mass: self.lattice.wing_ranges[w].0,
                n_masses: self.lattice.wing_ranges[w].1,
                planform: wing.planform.clone(),
                mirror_of: wing.mirror_of.clone(),
            })
            .collect();
        let (mass_vals, joint_k) = point_values(self, params);
        let masses = self
            .lattice
            .masses
            .iter()
            .zip(&mass_vals)
            .map(|(m, v)| MassInfo {
                wing: m.wing,
                row: m.row,
                span_index: m.span_index,
                position: m.position,
                root_point: m.root_point,
                mass: v[0],
                c_n: v[1],
                c_t: v[2],
                span_in: m.span_in,
                span_out: m.span_out,
                chord_prev: m.chord_prev,
                chord_next: m.chord_next,
            })
            .collect();
        let joints = self
            .lattice
            .joints
            .iter()
            .zip(joint_k)
            .map(|(j, stiffness)| JointInfo {
                kind: j.kind,
                wing: j.wing,
                mass: j.mass,
                stencil: j.stencil.clone(),
                stiffness,
                actuated: j.actuated,
            })
            .collect();
        let body = BodyInfo {
            size: model.body.size,
            mass: ev(self.body.mass),
            inertia: self.body.inertia.map(ev),
            drag: self.body.drag.map(ev),
        };
        Geometry {
            wings,
            masses,
            joints,
            body,
            rotation_free: model.body.rotation_free,
            free_axes: model.body.free_axes,
        }
    }

    /// The numeric bilinear model at the given tunable values (in [`SymbolicBilinear::tunables`] order).
    pub fn evaluate(&self, params: &[f64]) -> Result<BilinearModel, ModelError> {
        let values = all_values(self);
        let tape = Tape::compile(&self.arena, &values);
        let mut scratch = Vec::new();
        let mut out = Vec::new();
        tape.eval_f64(params, &mut scratch, &mut out);
        // skip the leading scalars that `geometry` recomputes
        let mut cursor = self.wings.len() * 5 + 7;
        let mut take = |n: usize| {
            let s = out[cursor..cursor + n].to_vec();
            cursor += n;
            s
        };
        let mu = take(self.mu.len());
        let m_t = take(1)[0];
        let v_y = take(1)[0];
        let j0 = self.j0.with_values(take(self.j0.nnz()));
        let k = self.k.with_values(take(self.k.nnz()));
        let d = self.d.with_values(take(self.d.nnz()));
        let b = self.b.with_values(take(self.b.nnz()));
        let l0 = self.l0.with_values(take(self.l0.nnz()));
        let l1: Vec<Csc> = self.l1.iter().map(|m| m.with_values(take(m.nnz()))).collect();
        let r0 = take(self.r0.len());
        let r_grad_ext: Vec<Vec<f64>> = self.r_grad.iter().map(|g| take(g.len())).collect();
        let r_hess: Vec<Csc> = self.r_hess.iter().map(|m| m.with_values(take(m.nnz()))).collect();
        let r_grad = r_grad_ext.iter().map(|g| wing_model::sparse::expand_vector(&mu, g)).collect();
        let parts = BilinearParts {
            name: self.model.name.clone(),
            geometry: self.geometry(params),
            mu,
            m_t,
            v_y,
            j0: ComMatrix { core: j0 },
            k: ComMatrix { core: k },
            d: ComMatrix { core: d },
            b,
            l0: ComRows { core: l0 },
            l1: l1.into_iter().map(|core| ComMatrix { core }).collect(),
            r0,
            r_grad,
            r_hess: r_hess.into_iter().map(|core| ComMatrix { core }).collect(),
        };
        let limits = self.torque_limits(params);
        BilinearModel::new(parts).map(|m| m.with_model_hash(self.model_hash()).with_torque_limits(limits))
    }

    /// The torque limit of each actuator (entries of `u`, in joint order) at `params`, N m;
    /// `None` where its wing gives no `torque_limit`.
    pub fn torque_limits(&self, params: &[f64]) -> Vec<Option<f64>> {
        self.lattice
            .joints
            .iter()
            .filter(|j| j.actuated)
            .map(|j| j.torque_limit.as_ref().map(|e| e.eval(params)))
            .collect()
    }

    /// The model hash (FNV-1a 64 over the canonical model and its parameter defaults, see
    /// [`crate::emit::hash`]); the generated code carries the same value as `MODEL_HASH`.
    pub fn model_hash(&self) -> u64 {
        crate::emit::hash::model_hash(self)
    }
}
