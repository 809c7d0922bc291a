//! Kinematics of one stencil as jets: rotation, angular velocity, the columns of
//! the body-frame velocity map, and the surface normal (docs/model.md#generalized-coordinates,
//! docs/model.md#fluid-and-body-drag).

use crate::symbolic::jet::{self, Jet};
use crate::symbolic::{Arena, ExprId};

/// Local position variables of a stencil (jet variable numbers).
pub mod var {
    /// `z` of the mass itself.
    pub const Z_SELF: u8 = 0;
    /// `z` of the inner spanwise neighbour.
    pub const Z_IN: u8 = 1;
    /// `z` of the outer spanwise neighbour.
    pub const Z_OUT: u8 = 2;
    /// `z` of the chordwise neighbour at smaller y.
    pub const Z_PREV: u8 = 3;
    /// `z` of the chordwise neighbour at larger y.
    pub const Z_NEXT: u8 = 4;
    /// `zeta = mu^T z`, the centre-of-mass heave of the wings.
    pub const ZETA: u8 = 5;
    /// yaw, roll, pitch: `ANGLE0 + k`.
    pub const ANGLE0: u8 = 6;
    /// Number of local position variables.
    pub const COUNT: usize = 9;
}

/// Local velocity slots of a stencil.
pub mod slot {
    /// `z'` of the mass itself.
    pub const Z: usize = 0;
    /// `zeta'`.
    pub const ZETA: usize = 1;
    /// yaw', roll', pitch': `ANGLE0 + k`.
    pub const ANGLE0: usize = 2;
    /// `r_t'` along x, y, z: `R0 + axis`.
    pub const R0: usize = 5;
    /// Number of slots.
    pub const COUNT: usize = 8;
    /// True for slots that belong to theta' (not to r_t').
    pub fn is_theta(s: usize) -> bool {
        s < R0
    }
}

/// A 3-vector of jets.
pub type JVec = [Jet; 3];
/// A 3x3 matrix of jets, row-major.
pub type JMat = [[Jet; 3]; 3];

/// The zero jet vector.
pub fn zero_vec(ar: &mut Arena) -> JVec {
    [Jet::num(ar, 0.0), Jet::num(ar, 0.0), Jet::num(ar, 0.0)]
}

/// `a . b`.
pub fn dot(ar: &mut Arena, a: &JVec, b: &JVec) -> Jet {
    let mut s = jet::mul(ar, &a[0], &b[0]);
    for k in 1..3 {
        let p = jet::mul(ar, &a[k], &b[k]);
        s = jet::add(ar, &s, &p);
    }
    s
}

/// `a x b`.
pub fn cross(ar: &mut Arena, a: &JVec, b: &JVec) -> JVec {
    let c = |ar: &mut Arena, i: usize, j: usize| {
        let p = jet::mul(ar, &a[i], &b[j]);
        let q = jet::mul(ar, &a[j], &b[i]);
        jet::sub(ar, &p, &q)
    };
    [c(ar, 1, 2), c(ar, 2, 0), c(ar, 0, 1)]
}

/// `a + b`.
pub fn add_vec(ar: &mut Arena, a: &JVec, b: &JVec) -> JVec {
    [jet::add(ar, &a[0], &b[0]), jet::add(ar, &a[1], &b[1]), jet::add(ar, &a[2], &b[2])]
}

/// `-a`.
pub fn neg_vec(ar: &mut Arena, a: &JVec) -> JVec {
    let m = ar.num(-1.0);
    scale_vec(ar, m, a)
}

/// `c a` for an expression `c`.
pub fn scale_vec(ar: &mut Arena, c: ExprId, a: &JVec) -> JVec {
    [jet::scale(ar, c, &a[0]), jet::scale(ar, c, &a[1]), jet::scale(ar, c, &a[2])]
}

/// `M v`.
pub fn mat_vec(ar: &mut Arena, m: &JMat, v: &JVec) -> JVec {
    let row = |ar: &mut Arena, r: usize| {
        let rv: JVec = m[r].clone();
        dot(ar, &rv, v)
    };
    [row(ar, 0), row(ar, 1), row(ar, 2)]
}

/// `A B`.
pub fn mat_mul(ar: &mut Arena, a: &JMat, b: &JMat) -> JMat {
    let bt = transpose(b);
    let mut out: Vec<Vec<Jet>> = Vec::new();
    for a_row in a {
        out.push(bt.iter().map(|col| dot(ar, a_row, col)).collect());
    }
    to_mat(out)
}

/// `A^T`.
pub fn transpose(a: &JMat) -> JMat {
    to_mat((0..3).map(|r| (0..3).map(|c| a[c][r].clone()).collect()).collect())
}

fn to_mat(rows: Vec<Vec<Jet>>) -> JMat {
    let mut it = rows.into_iter().map(|r| {
        let mut c = r.into_iter();
        [c.next().expect("3"), c.next().expect("3"), c.next().expect("3")]
    });
    [it.next().expect("3"), it.next().expect("3"), it.next().expect("3")]
}

/// The orientation part of a stencil: the columns `E_k` of the body-frame
/// angular velocity `w = sum_k E_k phi_k'`, `G = R^T F R` for the free-axis
/// projector `F`, and `R^T e_a` for each axis.
pub struct Orientation {
    /// Body angular velocity columns for yaw', roll', pitch' (empty when rotation is fixed).
    pub omega_cols: Vec<JVec>,
    /// `R^T F R`.
    pub g: JMat,
    /// `R^T e_a` (row a of `R`) for a = x, y, z.
    pub rt_axes: [JVec; 3],
}

/// Builds [`Orientation`] with the angles as jet variables (or fixed at 0).
pub fn orientation(ar: &mut Arena, rotation_free: bool, free_axes: [bool; 3]) -> Orientation {
    let zero = ar.num(0.0);
    let one = Jet::num(ar, 1.0);
    let nil = Jet::num(ar, 0.0);
    let (rot, omega_cols) = if rotation_free {
        let a = Jet::variable(ar, zero, var::ANGLE0);
        let b = Jet::variable(ar, zero, var::ANGLE0 + 1);
        let g = Jet::variable(ar, zero, var::ANGLE0 + 2);
        let (ca, sa) = (jet::cos(ar, &a), jet::sin(ar, &a));
        let (cb, sb) = (jet::cos(ar, &b), jet::sin(ar, &b));
        let (cg, sg) = (jet::cos(ar, &g), jet::sin(ar, &g));
        let m1 = ar.num(-1.0);
        let msa = jet::scale(ar, m1, &sa);
        let msb = jet::scale(ar, m1, &sb);
        let msg = jet::scale(ar, m1, &sg);
        let rz: JMat = [[ca.clone(), msa, nil.clone()], [sa, ca, nil.clone()], [nil.clone(), nil.clone(), one.clone()]];
        let ry: JMat =
            [[cb.clone(), nil.clone(), sb.clone()], [nil.clone(), one.clone(), nil.clone()], [msb, nil.clone(), cb]];
        let rx: JMat = [[one.clone(), nil.clone(), nil.clone()], [nil.clone(), cg.clone(), msg], [nil.clone(), sg, cg]];
        let rzy = mat_mul(ar, &rz, &ry);
        let rot = mat_mul(ar, &rzy, &rx);
        // w = Rx^T Ry^T e_z yaw' + Rx^T e_y roll' + e_x pitch'
        let rxt = transpose(&rx);
        let ryt = transpose(&ry);
        let ez: JVec = [nil.clone(), nil.clone(), one.clone()];
        let ey: JVec = [nil.clone(), one.clone(), nil.clone()];
        let ex: JVec = [one.clone(), nil.clone(), nil.clone()];
        let t = mat_vec(ar, &ryt, &ez);
        let w_yaw = mat_vec(ar, &rxt, &t);
        let w_roll = mat_vec(ar, &rxt, &ey);
        (rot, vec![w_yaw, w_roll, ex])
    } else {
        let id: JMat = [
            [one.clone(), nil.clone(), nil.clone()],
            [nil.clone(), one.clone(), nil.clone()],
            [nil.clone(), nil.clone(), one.clone()],
        ];
        (id, Vec::new())
    };
    let rt = transpose(&rot);
    // F R: row a of R scaled by F_a
    let mut fr = rot.clone();
    for (a, row) in fr.iter_mut().enumerate() {
        let f = ar.num(if free_axes[a] { 1.0 } else { 0.0 });
        for e in row.iter_mut() {
            *e = jet::scale(ar, f, e);
        }
    }
    let g = mat_mul(ar, &rt, &fr);
    let rt_axes = [rot[0].clone(), rot[1].clone(), rot[2].clone()];
    Orientation { omega_cols, g, rt_axes }
}
