//! The reduced equations (10) on a reduced plant's `R` coordinates (dense matrices), in
//! midpoint form: the period map of a reduced model (`crate::periodic::periodic_plant_state`)
//! steps these with the simulator's own Newton loop.
//!
//! The equations are those of [`super::reduced`] with the projected dense matrices of a
//! plant file (docs/controllers.md#reduced-plant), and no centre-of-mass structure:
//! `J0 th'' + D th' + (K + v Lambda) th = B u`,
//! `m_t v' + (a_y + th^T Q_y th) v + th^T Lambda^T th' = 0`. The Newton matrix is dense,
//! `(R + 1) x (R + 1)`, factored by partial-pivoting LU whenever it is prepared.

use super::{Dynamics, SimError};
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::Mat;
use wing_model::ReducedPlant;

/// The dense reduced equations of one plant.
pub(crate) struct PlantDynamics {
    r: usize,
    j0: Mat<f64>,
    d: Mat<f64>,
    k: Mat<f64>,
    lambda: Mat<f64>,
    q_y: Mat<f64>,
    b: Mat<f64>,
    m_t: f64,
    a_y: f64,
    axes: [usize; 1],
    lu: Option<PartialPivLu<f64>>,
}

fn square(r: usize, v: &[f64]) -> Mat<f64> {
    Mat::from_fn(r, r, |i, j| v[i * r + j])
}

fn mat_vec(m: &Mat<f64>, x: &[f64]) -> Vec<f64> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)] * x[j]).sum()).collect()
}

fn mat_t_vec(m: &Mat<f64>, x: &[f64]) -> Vec<f64> {
    (0..m.ncols()).map(|j| (0..m.nrows()).map(|i| m[(i, j)] * x[i]).sum()).collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl PlantDynamics {
    /// The equations of a checked plant file.
    pub(crate) fn new(p: &ReducedPlant) -> Result<Self, SimError> {
        p.check().map_err(SimError::Invalid)?;
        let r = p.r;
        let l = p.n_inputs;
        Ok(PlantDynamics {
            r,
            j0: square(r, &p.j0),
            d: square(r, &p.d),
            k: square(r, &p.k),
            lambda: square(r, &p.lambda),
            q_y: square(r, &p.q_y),
            b: Mat::from_fn(r, l, |i, j| p.b[i * l + j]),
            m_t: p.m_t,
            a_y: p.a_y,
            axes: [1],
            lu: None,
        })
    }
}

impl Dynamics for PlantDynamics {
    fn n_theta(&self) -> usize {
        self.r
    }

    fn v_axes(&self) -> &[usize] {
        &self.axes
    }

    fn prepare(&mut self, theta_m: &[f64], x_m: &[f64], h: f64) -> Result<(), SimError> {
        let r = self.r;
        let (w, v) = (&x_m[..r], x_m[r]);
        let lam_th = mat_vec(&self.lambda, theta_m);
        let lt_w = mat_t_vec(&self.lambda, w);
        let q_th = mat_vec(&self.q_y, theta_m);
        let (c1, c2) = (0.5 * h, 0.25 * h * h);
        let a = Mat::from_fn(r + 1, r + 1, |i, j| match (i < r, j < r) {
            // d F_theta / d delta_theta
            (true, true) => self.j0[(i, j)] + c1 * self.d[(i, j)] + c2 * (self.k[(i, j)] + v * self.lambda[(i, j)]),
            // d F_theta / d delta_v
            (true, false) => c1 * lam_th[i],
            // d F_v / d delta_theta
            (false, true) => h * (c1 * v * q_th[j] + 0.25 * h * lt_w[j] + 0.5 * lam_th[j]),
            (false, false) => self.m_t + c1 * (self.a_y + dot(theta_m, &q_th)),
        });
        if !a.norm_max().is_finite() {
            return Err(SimError::Linear("the reduced plant's Newton matrix is not finite".into()));
        }
        self.lu = Some(a.partial_piv_lu());
        Ok(())
    }

    fn solve(&self, r: &mut [f64]) {
        if let Some(lu) = &self.lu {
            let mut col = Mat::from_fn(r.len(), 1, |i, _| r[i]);
            lu.solve_in_place(col.as_mut());
            for (i, x) in r.iter_mut().enumerate() {
                *x = col[(i, 0)];
            }
        }
    }

    fn residual(&self, theta_m: &[f64], x_m: &[f64], delta: &[f64], bu: &[f64], h: f64) -> Vec<f64> {
        let r = self.r;
        let (w, v) = (&x_m[..r], x_m[r]);
        let j_d = mat_vec(&self.j0, &delta[..r]);
        let d_w = mat_vec(&self.d, w);
        let k_th = mat_vec(&self.k, theta_m);
        let lam_th = mat_vec(&self.lambda, theta_m);
        let q_th = mat_vec(&self.q_y, theta_m);
        let mut out: Vec<f64> = (0..r).map(|i| j_d[i] + h * (d_w[i] + k_th[i] + v * lam_th[i] - bu[i])).collect();
        out.push(self.m_t * delta[r] + h * ((self.a_y + dot(theta_m, &q_th)) * v + dot(w, &lam_th)));
        out
    }

    fn input_force(&self, u: &[f64]) -> Vec<f64> {
        mat_vec(&self.b, u)
    }

    fn stored_energy(&self, theta: &[f64], x: &[f64]) -> f64 {
        let w = &x[..self.r];
        0.5 * dot(w, &mat_vec(&self.j0, w))
            + 0.5 * dot(theta, &mat_vec(&self.k, theta))
            + 0.5 * self.m_t * x[self.r] * x[self.r]
    }

    fn dissipation(&self, theta: &[f64], x: &[f64]) -> f64 {
        let w = &x[..self.r];
        let v = x[self.r];
        let q = dot(theta, &mat_vec(&self.q_y, theta));
        dot(w, &mat_vec(&self.d, w)) + 2.0 * v * dot(w, &mat_vec(&self.lambda, theta)) + (self.a_y + q) * v * v
    }
}
