//! The basic gait (8), paper section 3.2, on the shape coordinates only (docs/model.md#the-basic-gait):
//! the shape maximizing the thrust-to-curvature ratio, `(j S) th = lambda Y_c th`.

use super::linalg::{cdot, cnorm, gen_herm_eigen};
use super::result::phase_reference;
use super::system::{DenseMatrices, GaitError, GaitSystem};
use faer::{c64, Mat};
use serde::{Deserialize, Serialize};

/// The basic gait: the top eigenpair of `(j S_zz) th = lambda Y_c th`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BasicGait {
    /// `lambda_o`, the largest eigenvalue; the ratio at frequency `w` is `w lambda_o`.
    pub lambda_o: f64,
    /// The shape `th_o` over the masses, largest entry exactly 1 (global phase of docs/model.md#reporting-conventions).
    pub shape: Vec<c64>,
    /// `th_o^H Y_c th_o` (curvature form of the normalized shape).
    pub curvature_form: f64,
    /// `th_o^H Q_y th_o` over the masses (the speed-dependent drag of the shape).
    pub drag_form: f64,
    /// Frequency below which `th_o^H (S(w) - v_y Q_y) th_o <= 0`, so that no amplitude of this
    /// shape reaches `v_y` (0 when every `w > 0` works).
    pub min_omega: f64,
    /// `||j S th - lambda Y_c th|| / (|lambda| ||Y_c th||)`.
    pub eigen_residual: f64,
}

impl BasicGait {
    /// Thrust-to-curvature ratio `w lambda_o` at frequency `w`.
    pub fn ratio(&self, w: f64) -> f64 {
        w * self.lambda_o
    }

    /// The amplitude scale `s` with `s^2 = 2 a_y v_y / th_o^H (S(w) - v_y Q_y) th_o`;
    /// `None` when the denominator is not positive (w at or below [`BasicGait::min_omega`]).
    pub fn scale_at(&self, sys: &GaitSystem, w: f64) -> Option<f64> {
        let den = w * self.lambda_o * self.curvature_form - sys.v_y * self.drag_form;
        if den > 0.0 {
            Some((2.0 * sys.a_y * sys.v_y / den).sqrt())
        } else {
            None
        }
    }

    /// `s th_o` padded with zero orientation angles (length `n_theta`): the gait swimming at `v_y`.
    pub fn theta_at(&self, sys: &GaitSystem, w: f64) -> Option<Vec<c64>> {
        let s = self.scale_at(sys, w)?;
        let mut th: Vec<c64> = self.shape.iter().map(|x| x * s).collect();
        th.resize(sys.n_theta, c64::new(0.0, 0.0));
        Some(th)
    }
}

/// Computes the basic gait of `sys`: `Y_c` is reduced by its Cholesky factor. Errors when
/// `Y_c` is singular (a lattice where some shape has no curvature at any joint) or when no
/// shape produces thrust (`S_zz = 0`).
pub fn basic_gait(sys: &GaitSystem) -> Result<BasicGait, GaitError> {
    let n = sys.n_masses;
    if n == 0 {
        return Err(GaitError::InvalidArgument("the model has no masses".into()));
    }
    let m = sys.dense("the basic gait")?;
    let js = Mat::from_fn(n, n, |i, j| c64::new(0.0, m.s[(i, j)]));
    let yc = Mat::from_fn(n, n, |i, j| c64::new(m.y_c[(i, j)], 0.0));
    let e = gen_herm_eigen(&js, &yc, "Y_c").map_err(|_| {
        GaitError::NotPositiveDefinite(
            "the curvature matrix Y_c = T_c^T T_c (some shape bends no joint, so the ratio is unbounded)".into(),
        )
    })?;
    let lambda_o = e.values[n - 1];
    if lambda_o.is_nan() || lambda_o <= 0.0 {
        return Err(GaitError::InvalidArgument(
            "no shape produces thrust: S = (Lambda - Lambda^T)/2 vanishes on the shape coordinates".into(),
        ));
    }
    let raw: Vec<c64> = (0..n).map(|i| e.vectors[(i, n - 1)]).collect();
    Ok(BasicGait::with_ratio(sys, m, &raw, lambda_o))
}

impl BasicGait {
    /// A shape over the masses of `sys` that was not solved on `sys` (for example one lifted
    /// from a reduced model) as a basic gait: normalized as [`basic_gait`] normalizes, with
    /// `lambda_o` its Rayleigh quotient `th^H (j S) th / th^H Y_c th` on `sys` and
    /// `eigen_residual` how far it is from the eigenvector of `sys`. `None` when the shape
    /// has the wrong length, bends no joint or makes no thrust, or `sys` has no dense matrices.
    pub fn from_shape(sys: &GaitSystem, shape: &[c64]) -> Option<BasicGait> {
        let n = sys.n_masses;
        if shape.len() != n || n == 0 {
            return None;
        }
        let m = sys.dense.as_ref()?;
        let y = |i: usize, j: usize| c64::new(m.y_c[(i, j)], 0.0);
        let js = |i: usize, j: usize| c64::new(0.0, m.s[(i, j)]);
        let form = |m: &dyn Fn(usize, usize) -> c64| -> f64 {
            (0..n).map(|i| shape[i].conj() * (0..n).map(|j| m(i, j) * shape[j]).sum::<c64>()).sum::<c64>().re
        };
        let (curvature, thrust) = (form(&y), form(&js));
        let lambda = thrust / curvature;
        (curvature > 0.0 && lambda.is_finite() && lambda > 0.0).then(|| BasicGait::with_ratio(sys, m, shape, lambda))
    }

    /// The normalized gait of the shape `raw` whose thrust-to-curvature ratio is `lambda_o`.
    fn with_ratio(sys: &GaitSystem, m: &DenseMatrices, raw: &[c64], lambda_o: f64) -> BasicGait {
        let n = sys.n_masses;
        let js = Mat::from_fn(n, n, |i, j| c64::new(0.0, m.s[(i, j)]));
        let yc = Mat::from_fn(n, n, |i, j| c64::new(m.y_c[(i, j)], 0.0));
        let (r, amax) = phase_reference(raw, n);
        let shape: Vec<c64> = raw.iter().map(|x| x / (r * amax)).collect();
        let mv =
            |m: &Mat<c64>, x: &[c64]| -> Vec<c64> { (0..n).map(|i| (0..n).map(|j| m[(i, j)] * x[j]).sum()).collect() };
        let ys = mv(&yc, &shape);
        let ss = mv(&js, &shape);
        let curvature_form = cdot(&shape, &ys).re;
        let qz = Mat::from_fn(n, n, |i, j| c64::new(m.q_y[(i, j)], 0.0));
        let drag_form = cdot(&shape, &mv(&qz, &shape)).re;
        let res: Vec<c64> = ss.iter().zip(&ys).map(|(a, b)| a - b * lambda_o).collect();
        let eigen_residual = cnorm(&res) / (lambda_o * cnorm(&ys));
        let min_omega = (sys.v_y * drag_form / (lambda_o * curvature_form)).max(0.0);
        BasicGait { lambda_o, shape, curvature_form, drag_form, min_omega, eigen_residual }
    }
}
