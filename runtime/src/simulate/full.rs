//! The full nonlinear equations (6) in midpoint form, O(n) per Newton iteration.

use super::linsolve::{Column, LowRankSystem, SparseFactor};
use super::{Dynamics, SimError};
use crate::nonlinear::NonlinearModel;

/// `M(theta) q'' + h(theta, q') + K theta + R(theta) q' = B u` over `q' = (theta', r_t')`.
///
/// Newton matrix `M(theta_m) + h/2 R(theta_m) + h^2/4 K` in the structured form of
/// [`crate::nonlinear::StructuredMatrix`]: its sparse part (mass and normal-drag diagonal at
/// the nominal shape, stiffness stencils, 1 on the angle and translation rows) is factored
/// once; the `H` and `C_g` terms are refreshed every step. Only the drift of the diagonal
/// drag with the normals is left out of the matrix (the residual is exact).
pub(crate) struct Full {
    nl: NonlinearModel,
    n: usize,
    nt: usize,
    nq: usize,
    k: usize,
    axes: Vec<usize>,
    sys: LowRankSystem,
    /// `Pi^T e_j` as vectors over q (fixed columns 0..k).
    pi_cols: Vec<Vec<f64>>,
}

impl Full {
    /// Whether the step matrix's sparse part was factored by Cholesky, stored column by column.
    #[cfg(test)]
    pub(super) fn is_simplicial_cholesky(&self) -> bool {
        self.sys.is_simplicial_cholesky()
    }

    /// Factors the constant sparse part of the Newton matrix for step `h`.
    pub(crate) fn new(nl: NonlinearModel, h: f64) -> Result<Self, SimError> {
        let n = nl.n_masses();
        let nt = nl.n_theta();
        let nq = nl.n_q();
        let k = nl.n_global();
        let base = SparseFactor::new(nq, &step_triplets(&nl, h), &nl.plane_points())?;
        let mut pi_cols = Vec::with_capacity(k);
        let mut p0 = vec![0.0; nq];
        p0[..n].copy_from_slice(nl.mu());
        pi_cols.push(p0);
        for j in 1..k {
            let mut e = vec![0.0; nq];
            e[n + j - 1] = 1.0;
            pi_cols.push(e);
        }
        let axes = nl.free_axes().to_vec();
        let sys = LowRankSystem::new(base, &pi_cols);
        Ok(Full { nl, n, nt, nq, k, axes, sys, pi_cols })
    }
}

/// The constant sparse part of the nonlinear simulator's Newton matrix, the matrix it
/// factors once (docs/scale.md#simulation); the reduced and bilinear step matrices have the
/// same pattern. Exposed for measurements of its solves (`examples/solve_cost.rs`).
#[derive(Clone, Debug, PartialEq)]
pub struct StepMatrix {
    /// Unknowns: the generalized coordinates `q` (the masses' `theta`, then the body's).
    pub size: usize,
    /// `(row, column, value)`, both triangles; repeated positions add up.
    pub triplets: Vec<(usize, usize, f64)>,
    /// The masses' nominal `(x, y)`, one per mass unknown (the body's unknowns have none):
    /// what the fill-reducing orderings place them by.
    pub points: Vec<[f64; 2]>,
}

/// The [`StepMatrix`] of the model with this geometry for a time step `h` (the midpoint
/// rule's step; for `sdirk2`, [`super::Scheme::stage_step`] of it).
pub fn step_matrix(geometry: &crate::Geometry, h: f64) -> StepMatrix {
    let nl = NonlinearModel::new(geometry);
    StepMatrix { size: nl.n_q(), triplets: step_triplets(&nl, h), points: nl.plane_points() }
}

/// The constant sparse part of the Newton matrix for step `h` (see [`Full`]) as triplets
/// over `q`.
pub(crate) fn step_triplets(nl: &NonlinearModel, h: f64) -> Vec<(usize, usize, f64)> {
    let (n, nq) = (nl.n_masses(), nl.n_q());
    let s0 = nl.structured(&vec![0.0; nl.n_theta()], 1.0, 0.5 * h);
    let mut trip: Vec<(usize, usize, f64)> = Vec::new();
    for (i, d) in s0.diag.iter().enumerate().take(n) {
        trip.push((i, i, *d));
    }
    for i in n..nq {
        trip.push((i, i, 1.0));
    }
    let w = 0.25 * h * h;
    for (stencil, kj) in nl.joint_stencils() {
        for &(a, ca) in stencil {
            for &(b, cb) in stencil {
                trip.push((a, b, w * kj * ca * cb));
            }
        }
    }
    trip
}

impl Dynamics for Full {
    fn n_theta(&self) -> usize {
        self.nt
    }

    fn v_axes(&self) -> &[usize] {
        &self.axes
    }

    fn prepare(&mut self, theta_m: &[f64], _x_m: &[f64], h: f64) -> Result<(), SimError> {
        let (n, k, nq) = (self.n, self.k, self.nq);
        let s = self.nl.structured(theta_m, 1.0, 0.5 * h);
        let mut terms = Vec::with_capacity(2 * k);
        for j in 0..k {
            let mut hj = vec![0.0; nq];
            for (i, hi) in hj.iter_mut().enumerate().take(n) {
                *hi = s.h[i * k + j];
            }
            // Pi^T (C_g - P) Pi, P = 1 on the rows the sparse part already holds as identity
            let mut v = hj.clone();
            for l in 0..k {
                let c = s.cg[j * k + l] - if j == l && j > 0 { 1.0 } else { 0.0 };
                if c != 0.0 {
                    for (vi, pi) in v.iter_mut().zip(&self.pi_cols[l]) {
                        *vi += c * pi;
                    }
                }
            }
            terms.push((Column::Dynamic(hj), self.pi_cols[j].clone()));
            terms.push((Column::Fixed(j), v));
        }
        self.sys.set_terms(terms)
    }

    fn solve(&self, r: &mut [f64]) {
        self.sys.solve_in_place(r);
    }

    fn residual(&self, theta_m: &[f64], x_m: &[f64], delta: &[f64], bu: &[f64], h: f64) -> Vec<f64> {
        // M delta + h (h(theta, x) + R x), then the stiffness and the input
        let mut r = self.nl.step_force(theta_m, x_m, delta, h);
        let kt = self.nl.stiffness_mul(theta_m);
        for i in 0..self.nt {
            r[i] += h * (kt[i] - bu[i]);
        }
        r
    }

    fn input_force(&self, u: &[f64]) -> Vec<f64> {
        self.nl.input_mul(u)
    }

    fn stored_energy(&self, theta: &[f64], x: &[f64]) -> f64 {
        self.nl.kinetic_energy(theta, x) + self.nl.potential_energy(theta)
    }

    fn dissipation(&self, theta: &[f64], x: &[f64]) -> f64 {
        self.nl.dissipation_rate(theta, x)
    }
}
