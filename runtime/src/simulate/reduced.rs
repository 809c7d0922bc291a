//! The reduced model (10) with `v_y` a state, in midpoint form.

use super::linsolve::{structured_sum, Column, LowRankSystem, SparseFactor};
use super::{Dynamics, SimError};
use crate::bilinear::BilinearModel;
use crate::factor::mass_points;
use crate::sparse::{dot, ComMatrix, Csc};

/// `J0 theta'' + D theta' + (K + v Lambda) theta = B u`,
/// `m_t v' + (a_y + theta^T Q_y theta) v + theta^T Lambda^T theta' = 0`.
pub(crate) struct Reduced {
    mu: Vec<f64>,
    nt: usize,
    j0: ComMatrix,
    d: ComMatrix,
    k: ComMatrix,
    lambda: ComMatrix,
    lambda_t: ComMatrix,
    q_y: ComMatrix,
    a_y: f64,
    m_t: f64,
    b: Csc,
    axes: [usize; 1],
    sys: LowRankSystem,
    /// Rank-one terms of the structured matrices (`zeta` and angle rows/columns): (fixed column, v).
    zeta_terms: Vec<(usize, Vec<f64>)>,
}

pub(crate) fn transpose(m: &ComMatrix) -> ComMatrix {
    ComMatrix { core: m.core.transpose() }
}

impl Reduced {
    /// Whether the step matrix's sparse part was factored by Cholesky, stored column by column.
    #[cfg(test)]
    pub(super) fn is_simplicial_cholesky(&self) -> bool {
        self.sys.is_simplicial_cholesky()
    }

    /// Factors `J0 + h/2 D + h^2/4 K` (plus 1 for the `v` unknown) once. The advection
    /// `v Lambda` is left to the iteration (see [`super::bilinear::Bilinear::new`]).
    pub(crate) fn new(model: &BilinearModel, h: f64) -> Result<Self, SimError> {
        let p = &model.parts;
        if p.geometry.y_index().is_none() {
            return Err(SimError::ForwardAxisFixed);
        }
        let nt = model.n_theta();
        let nx = nt + 1;
        let parts = [(1.0, &p.j0), (0.5 * h, &p.d), (0.25 * h * h, &p.k)];
        let (mut trip, zeta) = structured_sum(&parts, &p.mu, p.geometry.n_masses(), nx);
        trip.push((nt, nt, 1.0));
        let base = SparseFactor::new(nx, &trip, &mass_points(&p.geometry))?;
        let mut fixed: Vec<Vec<f64>> = zeta.iter().map(|(u, _)| u.clone()).collect();
        let zeta_terms = zeta.into_iter().enumerate().map(|(i, (_, v))| (i, v)).collect();
        let mut e_last = vec![0.0; nx];
        e_last[nt] = 1.0;
        fixed.push(e_last);
        Ok(Reduced {
            mu: p.mu.clone(),
            nt,
            j0: p.j0.clone(),
            d: p.d.clone(),
            k: p.k.clone(),
            lambda: model.lambda.clone(),
            lambda_t: transpose(&model.lambda),
            q_y: model.q_y.clone(),
            a_y: model.a_y,
            m_t: p.m_t,
            b: p.b.clone(),
            axes: [1],
            sys: LowRankSystem::new(base, &fixed),
            zeta_terms,
        })
    }
}

impl Dynamics for Reduced {
    fn n_theta(&self) -> usize {
        self.nt
    }

    fn v_axes(&self) -> &[usize] {
        &self.axes
    }

    fn prepare(&mut self, theta_m: &[f64], x_m: &[f64], h: f64) -> Result<(), SimError> {
        let nt = self.nt;
        let w = &x_m[..nt];
        let v = x_m[nt];
        let lam_th = self.lambda.mul_vec(&self.mu, theta_m);
        let lt_w = self.lambda_t.mul_vec(&self.mu, w);
        let q_th = self.q_y.mul_vec(&self.mu, theta_m);
        let mut terms: Vec<(Column, Vec<f64>)> =
            self.zeta_terms.iter().map(|(i, v)| (Column::Fixed(*i), v.clone())).collect();
        // d F_theta / d dv = h/2 Lambda theta_m
        let mut col: Vec<f64> = lam_th.iter().map(|x| 0.5 * h * x).collect();
        col.push(0.0);
        let mut e_last = vec![0.0; nt + 1];
        e_last[nt] = 1.0;
        terms.push((Column::Dynamic(col), e_last));
        // d F_v / d(delta, dv), minus the 1 already in the sparse part
        let mut row: Vec<f64> =
            (0..nt).map(|i| h * (0.5 * h * v * q_th[i] + 0.25 * h * lt_w[i] + 0.5 * lam_th[i])).collect();
        row.push(self.m_t + 0.5 * h * (self.a_y + dot(theta_m, &q_th)) - 1.0);
        terms.push((Column::Fixed(self.zeta_terms.len()), row));
        self.sys.set_terms(terms)
    }

    fn solve(&self, r: &mut [f64]) {
        self.sys.solve_in_place(r);
    }

    fn residual(&self, theta_m: &[f64], x_m: &[f64], delta: &[f64], bu: &[f64], h: f64) -> Vec<f64> {
        let nt = self.nt;
        let w = &x_m[..nt];
        let v = x_m[nt];
        let j_d = self.j0.mul_vec(&self.mu, &delta[..nt]);
        let d_w = self.d.mul_vec(&self.mu, w);
        let k_th = self.k.mul_vec(&self.mu, theta_m);
        let lam_th = self.lambda.mul_vec(&self.mu, theta_m);
        let q_th = self.q_y.mul_vec(&self.mu, theta_m);
        let mut r: Vec<f64> = (0..nt).map(|i| j_d[i] + h * (d_w[i] + k_th[i] + v * lam_th[i] - bu[i])).collect();
        r.push(self.m_t * delta[nt] + h * ((self.a_y + dot(theta_m, &q_th)) * v + dot(w, &lam_th)));
        r
    }

    fn input_force(&self, u: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.nt];
        self.b.mul_vec_add(1.0, u, &mut out);
        out
    }

    fn stored_energy(&self, theta: &[f64], x: &[f64]) -> f64 {
        let w = &x[..self.nt];
        0.5 * dot(w, &self.j0.mul_vec(&self.mu, w))
            + 0.5 * dot(theta, &self.k.mul_vec(&self.mu, theta))
            + 0.5 * self.m_t * x[self.nt] * x[self.nt]
    }

    fn dissipation(&self, theta: &[f64], x: &[f64]) -> f64 {
        let w = &x[..self.nt];
        let v = x[self.nt];
        let q = dot(theta, &self.q_y.mul_vec(&self.mu, theta));
        dot(w, &self.d.mul_vec(&self.mu, w))
            + 2.0 * v * dot(w, &self.lambda.mul_vec(&self.mu, theta))
            + (self.a_y + q) * v * v
    }
}
