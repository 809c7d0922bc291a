//! Assembly: template values placed into the global matrices by `(matrix, row, col)`,
//! then collected into the sparse cores of the symbolic bilinear model.

use super::kinematics::{slot, var};
use super::template::Target;
use crate::ir::SymbolicMatrix;
use crate::lattice::LatticeMass;
use crate::symbolic::{Arena, ExprId};
use rustc_hash::FxHashMap as HashMap;

/// Sizes and index maps of the extended coordinates `(theta, zeta)` and the free axes.
#[derive(Clone, Copy, Debug)]
pub(super) struct Dims {
    /// Number of point masses `n`.
    pub(super) n: usize,
    /// Whether the body may rotate (three angles follow the masses in theta).
    pub(super) rot: bool,
    /// `n` plus the angles.
    pub(super) n_theta: usize,
    /// Extended index of `zeta` (right after theta).
    pub(super) zeta_ext: usize,
    /// Which body translation axes are free.
    pub(super) free_axes: [bool; 3],
    /// Index in `r` of each free axis.
    pub(super) free_index: [Option<usize>; 3],
    /// Number of free translation axes.
    pub(super) n_r: usize,
    /// Number of tunable parameters.
    pub(super) n_tun: usize,
}

impl Dims {
    /// The sizes for `n` masses.
    pub(super) fn new(n: usize, rot: bool, free_axes: [bool; 3], n_tun: usize) -> Self {
        let n_theta = n + if rot { ANGLES } else { 0 };
        let mut free_index = [None; 3];
        let mut n_r = 0;
        for a in 0..3 {
            if free_axes[a] {
                free_index[a] = Some(n_r);
                n_r += 1;
            }
        }
        Dims { n, rot, n_theta, zeta_ext: n_theta, free_axes, free_index, n_r, n_tun }
    }
}

/// Body orientation angles in theta when rotation is free (yaw, roll, pitch).
const ANGLES: usize = 3;

/// Accumulates contributions per `(matrix, row, col)`: numbers, and the rare
/// symbolic parts apart (keeps the common numeric entry at 12 + 8 bytes).
#[derive(Default)]
pub(super) struct Accumulator {
    nums: HashMap<(u32, u32, u32), f64>,
    syms: HashMap<(u32, u32, u32), Vec<ExprId>>,
}

impl Accumulator {
    fn key(key: (u32, usize, usize)) -> (u32, u32, u32) {
        (key.0, key.1 as u32, key.2 as u32)
    }
    /// Adds a number to an entry.
    pub(super) fn add_num(&mut self, key: (u32, usize, usize), x: f64) {
        *self.nums.entry(Self::key(key)).or_default() += x;
    }
    /// Adds a symbolic term to an entry.
    pub(super) fn add_sym(&mut self, key: (u32, usize, usize), e: ExprId) {
        self.syms.entry(Self::key(key)).or_default().push(e);
    }
}

// matrix ids in the accumulator (the L1 / RGRAD / RHESS families add an axis or pair index)
const M_J0: u32 = 0;
const M_D: u32 = 1;
const M_L0: u32 = 2;
const M_KCROSS: u32 = 3;
const M_KRR: u32 = 4;
const M_R0: u32 = 5;
pub(super) const M_K: u32 = 6;
pub(super) const M_B: u32 = 7;
const M_L1: u32 = 100; // + axis
const M_RGRAD: u32 = 200; // + pair
const M_RHESS: u32 = 300; // + pair

/// Maps a stencil's local slots and variables to extended global indices.
pub(super) struct Placement {
    /// Extended index per local variable (None when absent).
    var_ext: [Option<usize>; var::COUNT],
    /// Extended index per theta slot.
    slot_ext: [Option<usize>; slot::R0],
}

impl Placement {
    /// The body stencil: `zeta` and the angles.
    pub(super) fn body(dims: &Dims) -> Self {
        let mut slot_ext = [None; slot::R0];
        slot_ext[slot::ZETA] = Some(dims.zeta_ext);
        let mut var_ext = [None; var::COUNT];
        var_ext[var::ZETA as usize] = Some(dims.zeta_ext);
        if dims.rot {
            for k in 0..ANGLES {
                slot_ext[slot::ANGLE0 + k] = Some(dims.n + k);
                var_ext[var::ANGLE0 as usize + k] = Some(dims.n + k);
            }
        }
        Placement { var_ext, slot_ext }
    }

    /// The stencil of mass `i`: the body's plus the mass and its neighbours.
    pub(super) fn mass(dims: &Dims, i: usize, m: &LatticeMass) -> Self {
        let mut p = Self::body(dims);
        p.var_ext[var::Z_SELF as usize] = Some(i);
        p.var_ext[var::Z_IN as usize] = m.span_in;
        p.var_ext[var::Z_OUT as usize] = m.span_out;
        p.var_ext[var::Z_PREV as usize] = m.chord_prev;
        p.var_ext[var::Z_NEXT as usize] = m.chord_next;
        p.slot_ext[slot::Z] = Some(i);
        p
    }
}

/// Adds one template value at its global position(s), mirrored for symmetric matrices.
pub(super) fn place(acc: &mut Accumulator, t: Target, p: &Placement, dims: &Dims, value: Val) {
    let (free_index, n_r) = (&dims.free_index, dims.n_r);
    let mut put = |key: (u32, usize, usize)| match value {
        Val::Num(x) => acc.add_num(key, x),
        Val::Sym(e) => acc.add_sym(key, e),
    };
    match t {
        Target::Kin(s, u) | Target::D(s, u) => {
            let m = if matches!(t, Target::Kin(..)) { M_J0 } else { M_D };
            let (Some(a), Some(b)) = (p.slot_ext[s], p.slot_ext[u]) else { return };
            put((m, a, b));
            if a != b {
                put((m, b, a));
            }
        }
        Target::KinCross(s, axis) | Target::L0(s, axis) => {
            let m = if matches!(t, Target::KinCross(..)) { M_KCROSS } else { M_L0 };
            let (Some(a), Some(c)) = (p.slot_ext[s], free_index[axis]) else { return };
            put((m, a, c));
        }
        Target::L1(s, axis, x) => {
            let (Some(a), Some(c), Some(b)) = (p.slot_ext[s], free_index[axis], p.var_ext[x as usize]) else { return };
            put((M_L1 + c as u32, a, b));
        }
        Target::KinRR(a, b) | Target::R0(a, b) => {
            let m = if matches!(t, Target::KinRR(..)) { M_KRR } else { M_R0 };
            let (Some(i), Some(j)) = (free_index[a], free_index[b]) else { return };
            put((m, i, j));
            if i != j {
                put((m, j, i));
            }
        }
        Target::RGrad(a, b, x) => {
            let (Some(i), Some(j), Some(e)) = (free_index[a], free_index[b], p.var_ext[x as usize]) else { return };
            put((M_RGRAD + (i * n_r + j) as u32, e, 0));
            if i != j {
                put((M_RGRAD + (j * n_r + i) as u32, e, 0));
            }
        }
        Target::RHess(a, b, x, y) => {
            let (Some(i), Some(j), Some(ex), Some(ey)) =
                (free_index[a], free_index[b], p.var_ext[x as usize], p.var_ext[y as usize])
            else {
                return;
            };
            let pairs: &[(usize, usize)] = if i == j { &[(i, j)] } else { &[(i, j), (j, i)] };
            for &pair in pairs {
                let m = M_RHESS + (pair.0 * n_r + pair.1) as u32;
                put((m, ex, ey));
                if ex != ey {
                    put((m, ey, ex));
                }
            }
        }
    }
}

/// One stored entry of a matrix: `(row, col)` and its value.
type Entry = ((usize, usize), ExprId);

/// A template value: a number, or an expression that depends on a tunable.
#[derive(Clone, Copy)]
pub(super) enum Val {
    /// A number.
    Num(f64),
    /// An expression.
    Sym(ExprId),
}

impl Val {
    /// A number when the expression is one, else the expression.
    pub(super) fn of(ar: &Arena, e: ExprId) -> Self {
        match ar.as_num(e) {
            Some(x) => Val::Num(x),
            None => Val::Sym(e),
        }
    }
}

/// The collected matrices of the bilinear model (cores over the extended coordinates).
pub(super) struct Matrices {
    /// Core of the mass matrix `J0`.
    pub(super) j0: SymbolicMatrix,
    /// Core of the dissipation `D = R_theta,theta(0)`.
    pub(super) d: SymbolicMatrix,
    /// Core of `R_theta,r(0)`.
    pub(super) l0: SymbolicMatrix,
    /// Core of the theta-r block of the mass matrix (zero by construction).
    pub(super) kinetic_cross: SymbolicMatrix,
    /// The r-r block of the mass matrix, row-major.
    pub(super) kinetic_rr: Vec<ExprId>,
    /// `R_rr(0)`, row-major.
    pub(super) r0: Vec<ExprId>,
    /// Core of the stiffness `K`.
    pub(super) k: SymbolicMatrix,
    /// The actuator map `B`.
    pub(super) b: SymbolicMatrix,
    /// Cores of the linear part of `L`, per free axis.
    pub(super) l1: Vec<SymbolicMatrix>,
    /// Gradients of the `R_rr` entries.
    pub(super) r_grad: Vec<Vec<ExprId>>,
    /// Cores of the Hessians of the `R_rr` entries.
    pub(super) r_hess: Vec<SymbolicMatrix>,
}

/// Sums every entry's contributions into one expression and builds the matrices.
pub(super) fn collect(ar: &mut Arena, acc: Accumulator, dims: &Dims, n_act: usize) -> Matrices {
    let mut by_matrix: HashMap<u32, Vec<Entry>> = HashMap::default();
    // FxHashMap iterates in a deterministic order for the same insertions, so the
    // arena (and the emitted code) stays byte-identical run to run
    let Accumulator { nums, mut syms } = acc;
    let mut push = |ar: &mut Arena, (m, r, c): (u32, u32, u32), x: f64, extra: Vec<ExprId>| {
        let mut items = extra;
        items.push(ar.num(x));
        let v = ar.add_many(&items);
        by_matrix.entry(m).or_default().push(((r as usize, c as usize), v));
    };
    for (key, x) in nums {
        let extra = syms.remove(&key).unwrap_or_default();
        push(ar, key, x, extra);
    }
    let mut rest: Vec<_> = syms.into_iter().collect();
    rest.sort_unstable_by_key(|(k, _)| *k);
    for (key, extra) in rest {
        push(ar, key, 0.0, extra);
    }
    let mut take =
        |id: u32, nr: usize, nc: usize| SymbolicMatrix::from_entries(nr, nc, by_matrix.remove(&id).unwrap_or_default());
    let (n_theta, n_r) = (dims.n_theta, dims.n_r);
    let ext = n_theta + 1;
    let j0 = take(M_J0, ext, ext);
    let d = take(M_D, ext, ext);
    let l0 = take(M_L0, ext, n_r);
    let kinetic_cross = take(M_KCROSS, ext, n_r);
    let krr = take(M_KRR, n_r, n_r);
    let r0m = take(M_R0, n_r, n_r);
    let k = take(M_K, ext, ext);
    let b = take(M_B, n_theta, n_act);
    let l1: Vec<SymbolicMatrix> = (0..n_r).map(|c| take(M_L1 + c as u32, ext, ext)).collect();
    let r_grad_m: Vec<SymbolicMatrix> = (0..n_r * n_r).map(|p| take(M_RGRAD + p as u32, ext, 1)).collect();
    let r_hess: Vec<SymbolicMatrix> = (0..n_r * n_r).map(|p| take(M_RHESS + p as u32, ext, ext)).collect();
    let r0 = dense_small(&r0m, ar);
    let kinetic_rr = dense_small(&krr, ar);
    let r_grad = r_grad_m.iter().map(|m| dense_small(m, ar)).collect();
    Matrices { j0, d, l0, kinetic_cross, kinetic_rr, r0, k, b, l1, r_grad, r_hess }
}

/// A small matrix as a dense row-major vector (zeros filled in).
fn dense_small(m: &SymbolicMatrix, ar: &mut Arena) -> Vec<ExprId> {
    let mut out = vec![ar.num(0.0); m.nrows * m.ncols];
    for c in 0..m.ncols {
        for k in m.col_ptr[c]..m.col_ptr[c + 1] {
            out[m.row_idx[k] * m.ncols + c] = m.values[k];
        }
    }
    out
}
