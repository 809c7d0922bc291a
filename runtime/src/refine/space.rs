//! The reduced parameter space of a refinement: real coefficients `p` of a few fixed input
//! harmonics, `u(t) = sum_k p_k Re[b_k e^{j h_k w t}]` (docs/refinement.md#the-parameter-space).
//!
//! The first direction is the start input `z_s` (the Theorem-1 gait, or a given gait), with a
//! real coefficient only: a common phase of the first harmonic is a shift in time, so its
//! imaginary partner is left out. Then come the next generalized eigenvectors of the
//! Theorem-1 problem `Y z = lambda X z` at `w` (the directions of most bilinear thrust per
//! effort after the optimum), each with a complex coefficient (two real parameters), and for
//! every odd higher harmonic `h = 3, 5, .. <= H` the leading eigenvectors of the same problem
//! at `h w`. Even harmonics are left out: a first-harmonic input has the half-wave symmetry
//! `u(t + T/2) = -u(t)`, which with the up-down mirror of a planar swimmer keeps its mean
//! pitching moment zero; an even harmonic breaks it, the free body then pitches steadily
//! (it swims in loops) and no periodic state exists (the shooting stalls at a residual
//! proportional to the even harmonic's amplitude, measured on the coarse triangular model).
//! Every direction is orthogonal to the others of its harmonic and has the norm of `z_s`, so
//! the effort `mean(u^T u) = 1/2 sum_h |z_h|^2` is exactly `g0/2 |p|^2` with `g0 = |z_s|^2`.

use super::RefineError;
use crate::gait::linalg::herm_eigen;
use crate::gait::system::dense_basis;
use crate::gait::{Branch, Factored, GaitSystem};
use crate::periodic::{Forcing, Harmonic};
use faer::{c64, Mat};

/// A direction whose Rayleigh quotient has less than this share of its norm left after
/// orthogonalization is dependent on the earlier ones and dropped.
const DEPENDENT: f64 = 1e-8;

/// How the reduced space is built (the command line's `--basis`, `--harmonics`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BasisSpec {
    /// Generalized eigenvectors of the first harmonic beyond the start input.
    pub first_harmonic: usize,
    /// Highest harmonic order `H` (1: the first harmonic only; only odd orders are used).
    pub harmonics: usize,
    /// Eigenvectors per higher harmonic.
    pub per_higher_harmonic: usize,
}

impl Default for BasisSpec {
    fn default() -> Self {
        BasisSpec { first_harmonic: 3, harmonics: 1, per_higher_harmonic: 1 }
    }
}

/// One real parameter: the coefficient of `Re[b e^{j order w t}]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Direction {
    /// Harmonic order `h >= 1`.
    pub order: usize,
    /// The complex input amplitudes `b` (one per actuator).
    pub b: Vec<c64>,
    /// The bilinear thrust per unit coefficient squared, `Re[b^H Y(h w) b]` (the start
    /// direction has 1 when it is the Theorem-1 gait): the curvature estimate of the speed.
    pub thrust: f64,
}

/// The parameter space: directions, their common norm and the frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamSpace {
    /// Fundamental frequency `w`, rad/s.
    pub omega: f64,
    /// The directions, the start input first.
    pub directions: Vec<Direction>,
    /// `g0 = |z_s|^2`: the effort of `p` is `g0/2 |p|^2`.
    pub g0: f64,
}

impl ParamSpace {
    /// The space for the start input `z_start` at `w` on `branch` (the branch of the
    /// start gait, so that a mirror-symmetric start keeps every direction symmetric).
    pub fn new(
        sys: &GaitSystem,
        omega: f64,
        z_start: &[c64],
        branch: Branch,
        spec: &BasisSpec,
    ) -> Result<ParamSpace, RefineError> {
        let g0: f64 = z_start.iter().map(|z| z.norm_sqr()).sum();
        if !(g0.is_finite() && g0 > 0.0) || z_start.len() != sys.n_inputs {
            return Err(RefineError::Invalid(format!(
                "the start input has {} amplitudes for {} actuators, or zero norm",
                z_start.len(),
                sys.n_inputs
            )));
        }
        if spec.harmonics == 0 {
            return Err(RefineError::Invalid("--harmonics must be at least 1".into()));
        }
        let first = eigen_directions(sys, omega, branch)?;
        let mut kept: Vec<Vec<c64>> = vec![z_start.to_vec()];
        let mut dirs =
            vec![Direction { order: 1, b: z_start.to_vec(), thrust: rayleigh(first.0.as_ref(), &first.1, z_start) }];
        push_orthogonal(&mut dirs, &mut kept, &first, 1, spec.first_harmonic, g0);
        // odd orders only: they keep the half-wave symmetry u(t + T/2) = -u(t) (see above)
        for h in (3..=spec.harmonics).step_by(2) {
            let eig = eigen_directions(sys, h as f64 * omega, branch)?;
            let mut kept_h = Vec::new();
            push_orthogonal(&mut dirs, &mut kept_h, &eig, h, spec.per_higher_harmonic, g0);
        }
        Ok(ParamSpace { omega, directions: dirs, g0 })
    }

    /// Number of real parameters (the start direction has one, the others two each).
    pub fn dim(&self) -> usize {
        1 + 2 * (self.directions.len() - 1)
    }

    /// The complex coefficient of each direction from `p`.
    fn coefficients<'a>(&'a self, p: &'a [f64]) -> impl Iterator<Item = (&'a Direction, c64)> + 'a {
        self.directions.iter().enumerate().map(move |(k, d)| {
            let c = if k == 0 { c64::new(p[0], 0.0) } else { c64::new(p[2 * k - 1], p[2 * k]) };
            (d, c)
        })
    }

    /// The input harmonics of `p`, one per order present, ascending.
    pub fn harmonics(&self, p: &[f64]) -> Vec<Harmonic> {
        let mut out: Vec<Harmonic> = Vec::new();
        for (d, c) in self.coefficients(p) {
            let slot = match out.iter().position(|h| h.order == d.order) {
                Some(i) => i,
                None => {
                    out.push(Harmonic { order: d.order, z: vec![c64::new(0.0, 0.0); d.b.len()] });
                    out.len() - 1
                }
            };
            for (z, b) in out[slot].z.iter_mut().zip(&d.b) {
                *z += c * b;
            }
        }
        out.sort_by_key(|h| h.order);
        out
    }

    /// The periodic forcing of `p` (scale 1).
    pub fn forcing(&self, p: &[f64]) -> Forcing {
        Forcing { omega: self.omega, amplitude_scale: 1.0, harmonics: self.harmonics(p) }
    }

    /// The effort `mean(u^T u) = g0/2 |p|^2`.
    pub fn effort(&self, p: &[f64]) -> f64 {
        0.5 * self.g0 * p.iter().map(|x| x * x).sum::<f64>()
    }

    /// The start point: the start input at scale `s`.
    pub fn start(&self, s: f64) -> Vec<f64> {
        let mut p = vec![0.0; self.dim()];
        p[0] = s;
        p
    }

    /// The bilinear thrust estimate per parameter (the curvature of the speed in `p`).
    pub fn thrust_per_parameter(&self) -> Vec<f64> {
        let mut out = vec![self.directions[0].thrust];
        for d in &self.directions[1..] {
            out.push(d.thrust);
            out.push(d.thrust);
        }
        out
    }
}

/// `Re[z^H Y z]` with `Y_U = U^T Y U` on the branch basis `U` (None: all inputs).
fn rayleigh(u: Option<&Mat<f64>>, yu: &Mat<c64>, z: &[c64]) -> f64 {
    let a = restrict(u, z);
    let mut s = c64::new(0.0, 0.0);
    for i in 0..a.len() {
        for j in 0..a.len() {
            s += a[i].conj() * yu[(i, j)] * a[j];
        }
    }
    s.re
}

fn restrict(u: Option<&Mat<f64>>, z: &[c64]) -> Vec<c64> {
    match u {
        None => z.to_vec(),
        Some(u) => (0..u.ncols()).map(|j| (0..u.nrows()).map(|i| z[i] * u[(i, j)]).sum()).collect(),
    }
}

/// The branch basis `U` (None: all inputs), `Y_U = U^T Y(w) U`, and the eigenvectors of
/// `Y_U` (columns, in input coordinates) by descending eigenvalue.
type EigenDirections = (Option<Mat<f64>>, Mat<c64>, Vec<Vec<c64>>);

fn eigen_directions(sys: &GaitSystem, w: f64, branch: Branch) -> Result<EigenDirections, RefineError> {
    // `Y(w)` is formed densely here (`l x l`, from `P = A^{-1} B`, `n_theta x l`)
    sys.dense("the refinement's parameter space").map_err(RefineError::Gait)?;
    let mut fac = Factored::new(sys, w).map_err(RefineError::Gait)?;
    let y = fac.y_matrix(sys);
    let u = match branch {
        Branch::Full => None,
        Branch::Symmetric => {
            Some(dense_basis(sys.n_inputs, &sys.require_symmetry().map_err(RefineError::Gait)?.input_sym_cols))
        }
        Branch::Antisymmetric => {
            Some(dense_basis(sys.n_inputs, &sys.require_symmetry().map_err(RefineError::Gait)?.input_anti_cols))
        }
    };
    let yu = match &u {
        None => y,
        Some(u) => {
            let uc = Mat::from_fn(u.nrows(), u.ncols(), |i, j| c64::new(u[(i, j)], 0.0));
            uc.adjoint() * &y * &uc
        }
    };
    let eig = herm_eigen(&yu).map_err(|e| RefineError::Invalid(format!("the Theorem-1 eigenproblem: {e}")))?;
    let m = yu.nrows();
    let l = sys.n_inputs;
    let vectors = (0..m)
        .rev()
        .map(|c| {
            let a: Vec<c64> = (0..m).map(|i| eig.vectors[(i, c)]).collect();
            match &u {
                None => a,
                Some(u) => (0..l).map(|i| (0..m).map(|j| a[j] * u[(i, j)]).sum()).collect(),
            }
        })
        .collect();
    Ok((u, yu, vectors))
}

/// Adds up to `count` eigen-directions of `eig`, Gram-Schmidt orthogonalized against `kept`
/// (complex inner product) and scaled to the norm `sqrt(g0)`.
fn push_orthogonal(
    dirs: &mut Vec<Direction>,
    kept: &mut Vec<Vec<c64>>,
    eig: &EigenDirections,
    order: usize,
    count: usize,
    g0: f64,
) {
    let mut added = 0;
    for v in &eig.2 {
        if added == count {
            break;
        }
        let mut w = v.clone();
        for k in kept.iter() {
            let kk: f64 = k.iter().map(|x| x.norm_sqr()).sum();
            let c: c64 = k.iter().zip(&w).map(|(a, b)| a.conj() * b).sum::<c64>() / kk;
            for (wi, ki) in w.iter_mut().zip(k) {
                *wi -= c * ki;
            }
        }
        let n2: f64 = w.iter().map(|x| x.norm_sqr()).sum();
        if n2 <= DEPENDENT {
            continue;
        }
        let s = (g0 / n2).sqrt();
        let b: Vec<c64> = w.iter().map(|x| x * s).collect();
        let thrust = rayleigh(eig.0.as_ref(), &eig.1, &b);
        kept.push(b.clone());
        dirs.push(Direction { order, b, thrust });
        added += 1;
    }
}
