//! `Y(w)` over all candidate joints at one frequency, and the exact value of a set of them.
//!
//! `P_c = A(w)^{-1} B_c` for the candidates' columns `B_c` (one solve each with the factors
//! of `A(w)`), then `Y_c = P_c^H H(w) P_c / (2 a_y v_y)` with `H(w)` applied in structured
//! form. The `Y(w)` of any actuator set `S` is the principal submatrix `Y_c[S, S]`, and with
//! the effort cost (`X = I/2`) `lambda_max(Y, X) = 2 lambda_max(Y_c[S, S])`.

use super::candidates::joint_column;
use crate::gait::linalg::{herm_eigen, hermitian_part, max_abs_c};
use crate::gait::{Factored, GaitError, GaitSystem};
use faer::{c64, Mat};

/// Thrust below this fraction of the scale of `Y` counts as none (as in Theorem 1).
pub const NO_THRUST: f64 = 1e-12;

/// `Y(w)` over the candidates (Hermitian, in the candidates' order).
#[derive(Clone, Debug)]
pub struct ThrustGram {
    /// Frequency, rad/s.
    pub omega: f64,
    /// `Y_c(w)`, `C x C`.
    pub y: Mat<c64>,
}

impl ThrustGram {
    /// `Y_c(w)` for the candidate joints `joints` of `sys`'s model.
    pub fn new(sys: &GaitSystem, joints: &[usize], w: f64) -> Result<ThrustGram, GaitError> {
        // `P` and `H P` over the candidates are dense `n_theta x C`
        sys.dense("actuator placement")?;
        let fac = Factored::new(sys, w)?;
        let n = sys.n_theta;
        let c = joints.len();
        let mut p = Mat::<c64>::zeros(n, c);
        let mut hp = Mat::<c64>::zeros(n, c);
        let mut col = vec![c64::new(0.0, 0.0); n];
        let mut h = vec![c64::new(0.0, 0.0); n];
        for (k, &j) in joints.iter().enumerate() {
            col.iter_mut().for_each(|v| *v = c64::new(0.0, 0.0));
            for &(r, v) in joint_column(&sys.geometry, j) {
                col[r] += c64::new(v, 0.0);
            }
            fac.solve_in_place(&mut col);
            sys.thrust.apply(w, &col, &mut h);
            for i in 0..n {
                p[(i, k)] = col[i];
                hp[(i, k)] = h[i];
            }
        }
        let scale = faer::Scale(c64::new(1.0 / (2.0 * sys.a_y * sys.v_y), 0.0));
        let y = hermitian_part(&(p.adjoint() * hp * scale));
        Ok(ThrustGram { omega: w, y })
    }

    /// `Y_c[S, S]` for candidate positions `s`.
    pub fn sub(&self, s: &[usize]) -> Mat<c64> {
        Mat::from_fn(s.len(), s.len(), |a, b| self.y[(s[a], s[b])])
    }

    /// `lambda_max(Y_S, X)` with `X = I/2` for the candidate positions `s`, from a full
    /// Hermitian eigendecomposition (the exact value of a set).
    pub fn lambda_of(&self, s: &[usize]) -> Result<f64, GaitError> {
        if s.is_empty() {
            return Ok(0.0);
        }
        let e = herm_eigen(&self.sub(s)).map_err(|_| GaitError::EigenFailed)?;
        Ok(2.0 * e.values.last().copied().unwrap_or(0.0))
    }
}

/// `gamma = 1 / lambda` when a set's `lambda = lambda_max(Y, X)` means thrust (positive and
/// above the noise of `Y_S`); `None` when no gait of the set reaches `v_y`.
pub fn gamma_of(lambda: f64, y_scale: f64) -> Option<f64> {
    (lambda.is_finite() && lambda > 0.0 && 0.5 * lambda > NO_THRUST * y_scale).then(|| 1.0 / lambda)
}

/// The largest magnitude of `Y_c[S, S]` (the scale the no-thrust test is relative to).
pub fn scale_of(y: &Mat<c64>, s: &[usize]) -> f64 {
    let mut m: f64 = 0.0;
    for &a in s {
        for &b in s {
            m = m.max(y[(a, b)].norm());
        }
    }
    m
}

/// `lambda_max(Y, X)` of the actuator set at joint indices `joints` at `w`, solved directly
/// (`|S|` solves with the factors of `A(w)`): the refinement of a searched frequency.
pub fn set_lambda_at(sys: &GaitSystem, joints: &[usize], w: f64) -> Result<(f64, f64), GaitError> {
    let g = ThrustGram::new(sys, joints, w)?;
    let all: Vec<usize> = (0..joints.len()).collect();
    Ok((g.lambda_of(&all)?, max_abs_c(&g.y)))
}
