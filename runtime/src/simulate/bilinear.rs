//! The bilinear model (7) with every free translation velocity a state, in midpoint form.

use super::linsolve::{structured_sum, Column, LowRankSystem, SparseFactor};
use super::reduced::transpose;
use super::{Dynamics, SimError};
use crate::bilinear::BilinearModel;
use crate::factor::mass_points;
use crate::sparse::{dot, ComMatrix, Csc};

/// `J0 theta'' + K theta + D theta' + L(theta) v = B u`, `m_t v' + L(theta)^T theta' + Q(theta) v = 0`,
/// `L(theta) e_c = L0 e_c + l1_c theta`, `Q_pq(theta) = r0 + r_grad . theta + 1/2 theta^T r_hess theta`.
pub(crate) struct Bilinear {
    mu: Vec<f64>,
    nt: usize,
    nr: usize,
    j0: ComMatrix,
    d: ComMatrix,
    k: ComMatrix,
    /// Columns of `L(0)`, dense over theta.
    l0: Vec<Vec<f64>>,
    l1: Vec<ComMatrix>,
    l1_t: Vec<ComMatrix>,
    r0: Vec<f64>,
    r_grad: Vec<Vec<f64>>,
    r_hess: Vec<ComMatrix>,
    m_t: f64,
    b: Csc,
    axes: Vec<usize>,
    sys: LowRankSystem,
    zeta_terms: Vec<(usize, Vec<f64>)>,
}

impl Bilinear {
    /// Whether the step matrix's sparse part was factored by Cholesky, stored column by column.
    #[cfg(test)]
    pub(super) fn is_simplicial_cholesky(&self) -> bool {
        self.sys.is_simplicial_cholesky()
    }

    /// Factors `J0 + h/2 D + h^2/4 K` (plus `I` for the velocity unknowns) once. The
    /// advection `sum_c v_c l1_c` of `L(theta) v` is left to the iteration, as the nonlinear
    /// model leaves its own: with it the matrix would be unsymmetric and need an LU, which
    /// made a period at 25,600 masses 1.4 to 1.6 times as long, for about the same iterations
    /// (docs/simulate.md#time-stepping).
    pub(crate) fn new(model: &BilinearModel, h: f64) -> Result<Self, SimError> {
        let p = &model.parts;
        let nt = model.n_theta();
        let axes = p.geometry.free_axis_list();
        let nr = axes.len();
        let nx = nt + nr;
        let parts = [(1.0, &p.j0), (0.5 * h, &p.d), (0.25 * h * h, &p.k)];
        let (mut trip, zeta) = structured_sum(&parts, &p.mu, p.geometry.n_masses(), nx);
        for c in 0..nr {
            trip.push((nt + c, nt + c, 1.0));
        }
        let base = SparseFactor::new(nx, &trip, &mass_points(&p.geometry))?;
        let mut fixed: Vec<Vec<f64>> = zeta.iter().map(|(u, _)| u.clone()).collect();
        let zeta_terms = zeta.into_iter().enumerate().map(|(i, (_, v))| (i, v)).collect();
        for c in 0..nr {
            let mut e = vec![0.0; nx];
            e[nt + c] = 1.0;
            fixed.push(e);
        }
        let l0_dense = p.l0.to_dense(&p.mu);
        let l0 = (0..nr).map(|c| (0..nt).map(|a| l0_dense[a * nr + c]).collect()).collect();
        Ok(Bilinear {
            mu: p.mu.clone(),
            nt,
            nr,
            j0: p.j0.clone(),
            d: p.d.clone(),
            k: p.k.clone(),
            l0,
            l1: p.l1.clone(),
            l1_t: p.l1.iter().map(transpose).collect(),
            r0: p.r0.clone(),
            r_grad: p.r_grad.clone(),
            r_hess: p.r_hess.clone(),
            m_t: p.m_t,
            b: p.b.clone(),
            axes,
            sys: LowRankSystem::new(base, &fixed),
            zeta_terms,
        })
    }

    /// The columns `L(theta) e_c`.
    fn l_cols(&self, theta: &[f64]) -> Vec<Vec<f64>> {
        (0..self.nr)
            .map(|c| {
                let lin = self.l1[c].mul_vec(&self.mu, theta);
                self.l0[c].iter().zip(&lin).map(|(a, b)| a + b).collect()
            })
            .collect()
    }

    /// `Q(theta)` (n_r x n_r, row-major) and, per entry, `r_hess theta`.
    fn q_of(&self, theta: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>) {
        let mut q = Vec::with_capacity(self.nr * self.nr);
        let mut ht = Vec::with_capacity(self.nr * self.nr);
        for ((hess, grad), r0) in self.r_hess.iter().zip(&self.r_grad).zip(&self.r0) {
            let hth = hess.mul_vec(&self.mu, theta);
            q.push(r0 + dot(grad, theta) + 0.5 * dot(theta, &hth));
            ht.push(hth);
        }
        (q, ht)
    }
}

impl Dynamics for Bilinear {
    fn n_theta(&self) -> usize {
        self.nt
    }

    fn v_axes(&self) -> &[usize] {
        &self.axes
    }

    fn prepare(&mut self, theta_m: &[f64], x_m: &[f64], h: f64) -> Result<(), SimError> {
        let (nt, nr) = (self.nt, self.nr);
        let w = &x_m[..nt];
        let v = &x_m[nt..];
        let l = self.l_cols(theta_m);
        let (q, ht) = self.q_of(theta_m);
        let mut terms: Vec<(Column, Vec<f64>)> =
            self.zeta_terms.iter().map(|(i, v)| (Column::Fixed(*i), v.clone())).collect();
        for c in 0..nr {
            let mut col: Vec<f64> = l[c].iter().map(|x| 0.5 * h * x).collect();
            col.resize(nt + nr, 0.0);
            let mut e = vec![0.0; nt + nr];
            e[nt + c] = 1.0;
            terms.push((Column::Dynamic(col), e));
            // row c of d F_v / d(delta, dv)
            let lt_w = self.l1_t[c].mul_vec(&self.mu, w);
            let mut row: Vec<f64> = (0..nt).map(|i| h * (0.25 * h * lt_w[i] + 0.5 * l[c][i])).collect();
            for (s, vs) in v.iter().enumerate() {
                let e_cs = c * nr + s;
                for i in 0..nt {
                    row[i] += h * 0.25 * h * vs * (self.r_grad[e_cs][i] + ht[e_cs][i]);
                }
            }
            for s in 0..nr {
                let id = if s == c { 1.0 } else { 0.0 };
                row.push(self.m_t * id + 0.5 * h * q[c * nr + s] - id);
            }
            terms.push((Column::Fixed(self.zeta_terms.len() + c), row));
        }
        self.sys.set_terms(terms)
    }

    fn solve(&self, r: &mut [f64]) {
        self.sys.solve_in_place(r);
    }

    fn residual(&self, theta_m: &[f64], x_m: &[f64], delta: &[f64], bu: &[f64], h: f64) -> Vec<f64> {
        let (nt, nr) = (self.nt, self.nr);
        let w = &x_m[..nt];
        let v = &x_m[nt..];
        let j_d = self.j0.mul_vec(&self.mu, &delta[..nt]);
        let d_w = self.d.mul_vec(&self.mu, w);
        let k_th = self.k.mul_vec(&self.mu, theta_m);
        let l = self.l_cols(theta_m);
        let (q, _) = self.q_of(theta_m);
        let mut r: Vec<f64> = (0..nt)
            .map(|i| j_d[i] + h * (d_w[i] + k_th[i] + (0..nr).map(|c| l[c][i] * v[c]).sum::<f64>() - bu[i]))
            .collect();
        for c in 0..nr {
            let qv: f64 = (0..nr).map(|s| q[c * nr + s] * v[s]).sum();
            r.push(self.m_t * delta[nt + c] + h * (dot(&l[c], w) + qv));
        }
        r
    }

    fn input_force(&self, u: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.nt];
        self.b.mul_vec_add(1.0, u, &mut out);
        out
    }

    fn stored_energy(&self, theta: &[f64], x: &[f64]) -> f64 {
        let w = &x[..self.nt];
        let v = &x[self.nt..];
        0.5 * dot(w, &self.j0.mul_vec(&self.mu, w))
            + 0.5 * dot(theta, &self.k.mul_vec(&self.mu, theta))
            + 0.5 * self.m_t * dot(v, v)
    }

    fn dissipation(&self, theta: &[f64], x: &[f64]) -> f64 {
        let (nt, nr) = (self.nt, self.nr);
        let w = &x[..nt];
        let v = &x[nt..];
        let l = self.l_cols(theta);
        let (q, _) = self.q_of(theta);
        let cross: f64 = (0..nr).map(|c| v[c] * dot(&l[c], w)).sum();
        let qvv: f64 = (0..nr).map(|c| (0..nr).map(|s| v[c] * q[c * nr + s] * v[s]).sum::<f64>()).sum();
        dot(w, &self.d.mul_vec(&self.mu, w)) + 2.0 * cross + qvv
    }
}
