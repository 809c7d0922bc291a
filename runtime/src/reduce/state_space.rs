//! The reduced model (10) linearized at the design speed as a discrete-time state-space
//! model `x_{k+1} = A x_k + B u_k`, `y_k = C x_k (+ D u_k, D = 0)` for a sample time `dt`,
//! by zero-order hold (docs/controllers.md#state-space-export).
//!
//! State `x = (th_R, th_R', v - v0)` (`2R + 1`). At `th = 0`, `v = v0` the shape equation
//! is `J0 th'' + D th' + (K + v0 Lambda) th = B u` to first order, and the speed equation
//! `m_t (v - v0)' = -a_y (v - v0)`: the thrust `th^T Lambda^T th'` is quadratic in the
//! shape, so the speed does not depend on the input at first order. The constant term
//! `-a_y v0` is dropped: it is what the mean thrust of the steady gait balances.
//!
//! Zero-order hold: `A = e^{Ac dt}`, `B = (int_0^dt e^{Ac s} ds) Bc`, both read off the
//! exponential of the augmented matrix `[[Ac, I], [0, 0]] dt` (scaling and squaring with a
//! Pade approximant, nalgebra); exact for inputs held constant over each sample, which is
//! what a controller's DAC does.

use super::ReducedModel;
use crate::bilinear::BilinearModel;
use crate::simulate::default_recorded_masses;
use nalgebra::DMatrix;

/// What an output row of `C` measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputKind {
    /// Body forward velocity minus `v0`, m/s (add `v0` for the velocity).
    ForwardVelocity,
    /// Angle of the actuated joint of input `j` (the row of `T_a`, so `B_R^T th_R`), rad.
    JointAngle(usize),
    /// Body-frame displacement `z` of mass `i` (the basis row `V_i th_R`), m.
    Deflection(usize),
}

/// A discrete-time linear model of a reduced plant.
#[derive(Clone, Debug)]
pub struct StateSpace {
    /// Sample time, s.
    pub dt: f64,
    /// The speed linearized at, m/s.
    pub v0: f64,
    /// Number of reduced coordinates `R` (the state has `2R + 1` entries).
    pub r: usize,
    /// `A`, `(2R+1) x (2R+1)`.
    pub a: DMatrix<f64>,
    /// `B`, `(2R+1) x l`.
    pub b: DMatrix<f64>,
    /// `C`, one row per output.
    pub c: DMatrix<f64>,
    /// `D` (zero), outputs x inputs.
    pub d: DMatrix<f64>,
    /// What each row of `C` measures.
    pub outputs: Vec<OutputKind>,
    /// The continuous-time `Ac`.
    pub a_continuous: DMatrix<f64>,
    /// The continuous-time `Bc`.
    pub b_continuous: DMatrix<f64>,
}

/// The entries of `m` in row-major (C) order, for NPY files and C arrays.
pub fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect()
}

fn dmat(m: &faer::Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// The continuous `(Ac, Bc)` of the linearized reduced model at speed `v0`.
fn continuous(red: &ReducedModel, m_t: f64, a_y: f64, v0: f64) -> Result<(DMatrix<f64>, DMatrix<f64>), String> {
    let mm = &red.matrices;
    let r = red.r();
    let n = 2 * r + 1;
    let j0 = dmat(&mm.j0);
    let lu = j0.clone().lu();
    let stiff = dmat(&mm.k) + dmat(&mm.lambda) * v0;
    let (Some(jk), Some(jd), Some(jb)) = (lu.solve(&stiff), lu.solve(&dmat(&mm.d)), lu.solve(&dmat(&mm.b))) else {
        return Err("the projected inertia V^T J0 V is singular".into());
    };
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, jb.ncols());
    for i in 0..r {
        a[(i, r + i)] = 1.0;
        for j in 0..r {
            a[(r + i, j)] = -jk[(i, j)];
            a[(r + i, r + j)] = -jd[(i, j)];
        }
        for j in 0..jb.ncols() {
            b[(r + i, j)] = jb[(i, j)];
        }
    }
    a[(2 * r, 2 * r)] = -a_y / m_t;
    Ok((a, b))
}

/// The output matrix: forward velocity, the actuated joint angles, the recorded masses'
/// deflections (the simulator's default few: root and tip of each wing's middle row).
fn outputs(red: &ReducedModel, model: &BilinearModel) -> (DMatrix<f64>, Vec<OutputKind>) {
    let r = red.r();
    let mm = &red.matrices;
    let mut kinds = vec![OutputKind::ForwardVelocity];
    kinds.extend((0..mm.b.ncols()).map(OutputKind::JointAngle));
    kinds.extend(default_recorded_masses(&model.parts.geometry).into_iter().map(OutputKind::Deflection));
    let v = &red.basis.vectors;
    let c = DMatrix::from_fn(kinds.len(), 2 * r + 1, |row, col| match kinds[row] {
        OutputKind::ForwardVelocity => f64::from(u8::from(col == 2 * r)),
        OutputKind::JointAngle(j) if col < r => mm.b[(col, j)],
        OutputKind::Deflection(i) if col < r => v[(i, col)],
        _ => 0.0,
    });
    (c, kinds)
}

/// The zero-order-hold discretization of the reduced model `red` of `model`, linearized at
/// `v0`, for the sample time `dt` (> 0).
pub fn state_space(red: &ReducedModel, model: &BilinearModel, v0: f64, dt: f64) -> Result<StateSpace, String> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(format!("the sample time must be positive, got {dt} s"));
    }
    if !v0.is_finite() {
        return Err(format!("the linearization speed must be finite, got {v0}"));
    }
    let (ac, bc) = continuous(red, model.parts.m_t, model.a_y, v0)?;
    let n = ac.nrows();
    let mut aug = DMatrix::zeros(2 * n, 2 * n);
    aug.view_mut((0, 0), (n, n)).copy_from(&(&ac * dt));
    for i in 0..n {
        aug[(i, n + i)] = dt;
    }
    let e = aug.exp();
    let a = e.view((0, 0), (n, n)).into_owned();
    let psi = e.view((0, n), (n, n)).into_owned();
    let b = &psi * &bc;
    if a.iter().chain(b.iter()).any(|x| !x.is_finite()) {
        return Err(format!("the matrix exponential over dt = {dt} s is not finite (dt too long for the stiff modes?)"));
    }
    let (c, kinds) = outputs(red, model);
    let d = DMatrix::zeros(c.nrows(), bc.ncols());
    Ok(StateSpace { dt, v0, r: red.r(), a, b, c, d, outputs: kinds, a_continuous: ac, b_continuous: bc })
}
