//! Dense linear algebra shared by the gait solvers and the modes: conversions from the
//! structured model matrices, generalized symmetric/Hermitian eigenproblems reduced by a
//! Cholesky factor, and a Lanczos iteration for the largest eigenpair of a Hermitian operator.

use crate::bilinear::BilinearModel;
use crate::sparse::{ComMatrix, Csc};
use faer::linalg::solvers::{Llt, SelfAdjointEigen};
use faer::{c64, Mat, Side};

/// Dense real copy of a structured matrix of `model` (multiplies out `E^T C E`).
pub fn dense_real(model: &BilinearModel, m: &ComMatrix) -> Mat<f64> {
    let n = m.dim();
    let rm = model.dense(m);
    Mat::from_fn(n, n, |i, j| rm[i * n + j])
}

/// Dense real copy of a sparse matrix.
pub fn dense_csc(a: &Csc) -> Mat<f64> {
    let mut out = Mat::zeros(a.nrows, a.ncols);
    for (r, c, v) in a.iter() {
        out[(r, c)] += v;
    }
    out
}

/// Largest absolute entry of a real matrix.
pub fn max_abs(a: &Mat<f64>) -> f64 {
    let mut m: f64 = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max(a[(i, j)].abs());
        }
    }
    m
}

/// Largest absolute entry of a complex matrix.
pub fn max_abs_c(a: &Mat<c64>) -> f64 {
    let mut m: f64 = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max(a[(i, j)].norm());
        }
    }
    m
}

/// Why a dense factorization failed.
#[derive(Clone, Debug, PartialEq)]
pub enum LinalgError {
    /// The matrix that must be positive definite (named) is not.
    NotPositiveDefinite(&'static str),
    /// The eigenvalue iteration did not converge.
    EigenFailed,
}

impl std::fmt::Display for LinalgError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LinalgError::NotPositiveDefinite(what) => write!(f, "{what} is not positive definite"),
            LinalgError::EigenFailed => write!(f, "the eigenvalue iteration did not converge"),
        }
    }
}

impl std::error::Error for LinalgError {}

/// Solution of a generalized symmetric-definite eigenproblem `A x = lambda B x`,
/// eigenvalues ascending, eigenvectors B-orthonormal (columns).
pub struct GenEigen<T> {
    /// Eigenvalues, ascending.
    pub values: Vec<f64>,
    /// Eigenvectors as columns, `x_i^H B x_j = delta_ij`.
    pub vectors: Mat<T>,
}

/// Real `A x = lambda B x` with `A` symmetric and `B` symmetric positive definite:
/// `B = L L^T`, then the standard problem `L^{-1} A L^{-T}` (never `B^{-1}` explicitly).
pub fn gen_sym_eigen_real(a: &Mat<f64>, b: &Mat<f64>, b_name: &'static str) -> Result<GenEigen<f64>, LinalgError> {
    let llt = Llt::new(b.as_ref(), Side::Lower).map_err(|_| LinalgError::NotPositiveDefinite(b_name))?;
    let l = llt.L();
    // W = L^{-1} A, then C = L^{-1} W^T = L^{-1} A L^{-T} (A symmetric)
    let mut w = a.clone();
    l.solve_lower_triangular_in_place(w.as_mut());
    let mut c = w.transpose().to_owned();
    l.solve_lower_triangular_in_place(c.as_mut());
    let n = c.nrows();
    let cs = Mat::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let eig = SelfAdjointEigen::new(cs.as_ref(), Side::Lower).map_err(|_| LinalgError::EigenFailed)?;
    let values: Vec<f64> = (0..n).map(|i| eig.S().column_vector()[i]).collect();
    let mut vectors = eig.U().to_owned();
    l.transpose().solve_upper_triangular_in_place(vectors.as_mut());
    Ok(GenEigen { values, vectors })
}

/// Complex Hermitian `A x = lambda B x` with `B` Hermitian positive definite, reduced
/// by `B = L L^H` to `L^{-1} A L^{-H}`.
pub fn gen_herm_eigen(a: &Mat<c64>, b: &Mat<c64>, b_name: &'static str) -> Result<GenEigen<c64>, LinalgError> {
    let llt = Llt::new(b.as_ref(), Side::Lower).map_err(|_| LinalgError::NotPositiveDefinite(b_name))?;
    let l = llt.L();
    let mut w = a.clone();
    l.solve_lower_triangular_in_place(w.as_mut());
    let mut c = w.adjoint().to_owned();
    l.solve_lower_triangular_in_place(c.as_mut());
    let n = c.nrows();
    let cs = hermitian_part(&c);
    let eig = SelfAdjointEigen::new(cs.as_ref(), Side::Lower).map_err(|_| LinalgError::EigenFailed)?;
    let values: Vec<f64> = (0..n).map(|i| eig.S().column_vector()[i].re).collect();
    let mut vectors = eig.U().to_owned();
    l.adjoint().solve_upper_triangular_in_place(vectors.as_mut());
    debug_assert_eq!(values.len(), n);
    Ok(GenEigen { values, vectors })
}

/// `(C + C^H) / 2`.
pub fn hermitian_part(c: &Mat<c64>) -> Mat<c64> {
    let n = c.nrows();
    Mat::from_fn(n, n, |i, j| (c[(i, j)] + c[(j, i)].conj()) * 0.5)
}

/// Standard Hermitian eigendecomposition, eigenvalues ascending.
pub fn herm_eigen(a: &Mat<c64>) -> Result<GenEigen<c64>, LinalgError> {
    let n = a.nrows();
    let eig = SelfAdjointEigen::new(hermitian_part(a).as_ref(), Side::Lower).map_err(|_| LinalgError::EigenFailed)?;
    let values: Vec<f64> = (0..n).map(|i| eig.S().column_vector()[i].re).collect();
    Ok(GenEigen { values, vectors: eig.U().to_owned() })
}

/// `x^H y`.
pub fn cdot(x: &[c64], y: &[c64]) -> c64 {
    x.iter().zip(y).map(|(a, b)| a.conj() * b).sum()
}

/// Euclidean norm of a complex vector.
pub fn cnorm(x: &[c64]) -> f64 {
    x.iter().map(|a| a.norm_sqr()).sum::<f64>().sqrt()
}

/// A deterministic pseudo-random complex vector (xorshift), entries in the unit square.
/// Used as the Lanczos start so that no eigenvector is systematically missed.
pub fn pseudo_random_vector(m: usize, seed: u64) -> Vec<c64> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    (0..m).map(|_| c64::new(next(), next())).collect()
}

/// Largest eigenpair of a Hermitian operator found by [`lanczos_max`].
#[derive(Clone, Debug)]
pub struct TopEigen {
    /// The Rayleigh quotient of `vector` (the eigenvalue estimate).
    pub value: f64,
    /// Unit eigenvector.
    pub vector: Vec<c64>,
    /// `||op(v) - value v||` for the returned unit vector.
    pub residual: f64,
    /// Largest |Ritz value| seen: an estimate of the operator norm.
    pub norm_estimate: f64,
    /// Operator applications used.
    pub matvecs: usize,
}

/// The residual of [`lanczos_max`] is measured against at least this fraction of `||op||`.
const EIGEN_FLOOR: f64 = 1e-3;
/// Ritz values are checked every this many Lanczos steps.
const RITZ_CHECK_EVERY: usize = 4;
/// A new Lanczos vector this small relative to `||op||` means an invariant subspace was found.
const INVARIANT_SUBSPACE: f64 = 1e-14;
/// The returned eigenpair's residual may be this many times `tol` (relative) ...
const ACCEPT_FACTOR: f64 = 10.0;
/// ... or this many times at an invariant subspace.
const FINAL_ACCEPT_FACTOR: f64 = 1e3;
/// A restart that leaves the eigenvalue unchanged to this relative amount ...
const STAGNANT_VALUE: f64 = 1e-10;
/// ... and the residual above this fraction of the previous restart's has reached the
/// operator's rounding floor (the sparse solves of a badly conditioned `A(w)` on a fine
/// lattice: about 2e-9 at 25,600 masses and low frequency; a slowly converging run still
/// gains more than a tenth per restart), accepted up to ...
const STAGNANT_RESIDUAL: f64 = 0.9;
/// ... this residual relative to the eigenvalue, which the result reports.
const FLOOR_ACCEPT: f64 = 1e-7;

/// Largest (algebraic) eigenpair of the Hermitian operator `op` on `C^m` by Lanczos
/// with full reorthogonalization and explicit restarts from the best Ritz vector.
///
/// Converged when the residual is at most `tol * max(|lambda_max|, EIGEN_FLOOR ||op||)`:
/// relative to the wanted eigenvalue, so that `1/lambda_max` (the gait cost) is accurate
/// even when the operator has much larger negative eigenvalues. An operator applied with
/// rounding errors above that (sparse solves of a badly conditioned matrix) has a residual
/// floor: a restart that changes neither the value (to 1e-10) nor the residual (by a
/// tenth) has reached it, and is accepted when the residual is at most 1e-7 of the
/// eigenvalue; the residual is returned, and reported by the callers. Returns `None` when it does not converge;
/// callers then fall back to a dense eigendecomposition.
pub fn lanczos_max(
    m: usize,
    op: &mut dyn FnMut(&[c64], &mut [c64]),
    start: &[c64],
    tol: f64,
    max_dim: usize,
    max_restarts: usize,
) -> Option<TopEigen> {
    if m == 0 {
        return None;
    }
    let kmax = max_dim.min(m).max(1);
    let mut v0 = start.to_vec();
    let mut matvecs = 0usize;
    let mut norm_est: f64 = 0.0;
    // (value, relative residual) of the previous restart
    let mut previous: Option<(f64, f64)> = None;
    for _restart in 0..=max_restarts {
        let nv = cnorm(&v0);
        if !(nv > 0.0 && nv.is_finite()) {
            return None;
        }
        let mut basis: Vec<Vec<c64>> = Vec::with_capacity(kmax);
        basis.push(v0.iter().map(|x| x / nv).collect());
        let mut alpha: Vec<f64> = Vec::with_capacity(kmax);
        let mut beta: Vec<f64> = Vec::with_capacity(kmax);
        let mut w = vec![c64::new(0.0, 0.0); m];
        let mut best: Option<(f64, Vec<f64>)> = None;
        let mut done = false;
        for j in 0..kmax {
            op(&basis[j], &mut w);
            matvecs += 1;
            let a = cdot(&basis[j], &w).re;
            alpha.push(a);
            // full reorthogonalization, twice (classical Gram-Schmidt is not enough alone)
            for _ in 0..2 {
                for q in basis.iter() {
                    let h = cdot(q, &w);
                    for (wi, qi) in w.iter_mut().zip(q) {
                        *wi -= h * qi;
                    }
                }
            }
            let b = cnorm(&w);
            let k = j + 1;
            let check = k == kmax || k % RITZ_CHECK_EVERY == 0 || b == 0.0 || k == m;
            if check {
                let (theta, s) = tridiag_max(&alpha, &beta);
                norm_est = norm_est.max(tridiag_norm_estimate(&alpha, &beta));
                let res_est = b * s[k - 1].abs();
                let scale = theta.abs().max(EIGEN_FLOOR * norm_est);
                best = Some((theta, s));
                if res_est <= tol * scale || b <= INVARIANT_SUBSPACE * norm_est.max(f64::MIN_POSITIVE) || k == m {
                    done = true;
                }
            }
            if done || k == kmax {
                break;
            }
            beta.push(b);
            basis.push(w.iter().map(|x| x / b).collect());
        }
        let (_, s) = best?;
        let mut x = vec![c64::new(0.0, 0.0); m];
        for (q, sj) in basis.iter().zip(&s) {
            for (xi, qi) in x.iter_mut().zip(q) {
                *xi += qi * *sj;
            }
        }
        let nx = cnorm(&x);
        for xi in x.iter_mut() {
            *xi /= nx;
        }
        op(&x, &mut w);
        matvecs += 1;
        let value = cdot(&x, &w).re;
        let residual = w.iter().zip(&x).map(|(wi, xi)| (wi - xi * value).norm_sqr()).sum::<f64>().sqrt();
        let scale = value.abs().max(EIGEN_FLOOR * norm_est);
        // the true residual may exceed the Ritz estimate a little; at an invariant subspace
        // (done) nothing better will come, so a looser bound is accepted there
        let relative = residual / scale;
        // a restart that changed neither the value nor (much) the residual: the floor;
        // accepted on the residual the callers report (relative to the eigenvalue)
        let stagnant = previous.is_some_and(|(v, r): (f64, f64)| {
            (value - v).abs() <= STAGNANT_VALUE * value.abs() && relative >= STAGNANT_RESIDUAL * r
        });
        if residual <= ACCEPT_FACTOR * tol * scale
            || (done && residual <= FINAL_ACCEPT_FACTOR * tol * scale)
            || (stagnant && residual <= FLOOR_ACCEPT * value.abs())
        {
            return Some(TopEigen { value, vector: x, residual, norm_estimate: norm_est, matvecs });
        }
        previous = Some((value, relative));
        v0 = x;
    }
    None
}

/// Largest eigenvalue and its unit eigenvector of the symmetric tridiagonal matrix
/// with diagonal `alpha` and off-diagonal `beta` (length `alpha.len() - 1`): Sturm-sequence
/// bisection for the value, then inverse iteration for the vector, both O(k) per step
/// (a full eigendecomposition at every convergence check would cost O(k^3)).
fn tridiag_max(alpha: &[f64], beta: &[f64]) -> (f64, Vec<f64>) {
    let k = alpha.len();
    if k == 1 {
        return (alpha[0], vec![1.0]);
    }
    let bound = tridiag_norm_estimate(alpha, beta).max(f64::MIN_POSITIVE);
    // number of eigenvalues below x (Sturm count of the LDL^T pivots)
    let below = |x: f64| -> usize {
        let mut count = 0;
        let mut q = alpha[0] - x;
        if q < 0.0 {
            count += 1;
        }
        for i in 1..k {
            let qp = if q == 0.0 { f64::EPSILON * bound } else { q };
            q = alpha[i] - x - beta[i - 1] * beta[i - 1] / qp;
            if q < 0.0 {
                count += 1;
            }
        }
        count
    };
    let (mut lo, mut hi) = (-bound, bound);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if below(mid) == k {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let theta = 0.5 * (lo + hi);
    // inverse iteration with a shift a hair above the eigenvalue
    let shift = theta + 4.0 * f64::EPSILON * bound;
    let mut s = vec![1.0; k];
    for _ in 0..3 {
        s = tridiag_solve(alpha, beta, shift, &s);
        let nrm = s.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(nrm > 0.0 && nrm.is_finite()) {
            return (f64::NAN, vec![0.0; k]);
        }
        s.iter_mut().for_each(|v| *v /= nrm);
    }
    (theta, s)
}

/// Solves `(T - shift I) x = rhs` for the symmetric tridiagonal `T` by Gaussian elimination
/// with partial pivoting (LAPACK `gttrf`/`gttrs`); zero pivots are replaced by a tiny one.
fn tridiag_solve(alpha: &[f64], beta: &[f64], shift: f64, rhs: &[f64]) -> Vec<f64> {
    let n = alpha.len();
    let tiny = f64::EPSILON * tridiag_norm_estimate(alpha, beta).max(f64::MIN_POSITIVE);
    let mut d: Vec<f64> = alpha.iter().map(|a| a - shift).collect();
    let mut dl: Vec<f64> = beta.to_vec();
    let mut du: Vec<f64> = beta.to_vec();
    let mut du2 = vec![0.0; n.saturating_sub(2)];
    let mut swap = vec![false; n.saturating_sub(1)];
    for i in 0..n - 1 {
        if d[i].abs() >= dl[i].abs() {
            if d[i] == 0.0 {
                d[i] = tiny;
            }
            let fact = dl[i] / d[i];
            dl[i] = fact;
            d[i + 1] -= fact * du[i];
        } else {
            let fact = d[i] / dl[i];
            d[i] = dl[i];
            dl[i] = fact;
            let temp = du[i];
            du[i] = d[i + 1];
            d[i + 1] = temp - fact * d[i + 1];
            if i + 2 < n {
                du2[i] = du[i + 1];
                du[i + 1] *= -fact;
            }
            swap[i] = true;
        }
    }
    if d[n - 1] == 0.0 {
        d[n - 1] = tiny;
    }
    let mut x = rhs.to_vec();
    for i in 0..n - 1 {
        if swap[i] {
            x.swap(i, i + 1);
        }
        x[i + 1] -= dl[i] * x[i];
    }
    for i in (0..n).rev() {
        let mut v = x[i];
        if i + 1 < n {
            v -= du[i] * x[i + 1];
        }
        if i + 2 < n {
            v -= du2[i] * x[i + 2];
        }
        x[i] = v / d[i];
    }
    x
}

/// Gershgorin bound of the tridiagonal matrix: an upper estimate of the operator norm seen so far.
fn tridiag_norm_estimate(alpha: &[f64], beta: &[f64]) -> f64 {
    let k = alpha.len();
    (0..k)
        .map(|i| {
            let left = if i > 0 { beta[i - 1].abs() } else { 0.0 };
            let right = if i < beta.len() { beta[i].abs() } else { 0.0 };
            alpha[i].abs() + left + right
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_herm(n: usize, seed: u64) -> Mat<c64> {
        let v = pseudo_random_vector(n * n, seed);
        let a = Mat::from_fn(n, n, |i, j| v[i * n + j]);
        hermitian_part(&a)
    }

    #[test]
    fn lanczos_matches_dense_largest_eigenvalue() {
        for (n, seed) in [(5usize, 1u64), (40, 2), (150, 3)] {
            let a = random_herm(n, seed);
            let dense = herm_eigen(&a).expect("eigen");
            let mut op = |x: &[c64], y: &mut [c64]| {
                for (i, yi) in y.iter_mut().enumerate() {
                    *yi = (0..n).map(|j| a[(i, j)] * x[j]).sum();
                }
            };
            let start = pseudo_random_vector(n, 99);
            let top = lanczos_max(n, &mut op, &start, 1e-12, 80, 20).expect("converged");
            let want = dense.values[n - 1];
            assert!((top.value - want).abs() <= 1e-9 * want.abs().max(1.0), "n={n}: {} vs {want}", top.value);
            assert!(top.residual <= 1e-8 * want.abs().max(1.0));
        }
    }

    /// An operator with rounding noise above the tolerance: the restarts stagnate at the
    /// noise floor, which is accepted (and reported) when small, refused when not.
    #[test]
    fn lanczos_accepts_a_small_rounding_floor_and_refuses_a_large_one() {
        let n = 60;
        let a = random_herm(n, 7);
        let want = herm_eigen(&a).expect("eigen").values[n - 1];
        for (noise, accepted) in [(1e-9, true), (1e-4, false)] {
            let mut calls = 0u64;
            let mut op = |x: &[c64], y: &mut [c64]| {
                calls += 1;
                let e = pseudo_random_vector(n, 1000 + calls);
                let nx = cnorm(x);
                for (i, yi) in y.iter_mut().enumerate() {
                    *yi = (0..n).map(|j| a[(i, j)] * x[j]).sum::<c64>() + e[i] * (noise * nx);
                }
            };
            let start = pseudo_random_vector(n, 99);
            let top = lanczos_max(n, &mut op, &start, 1e-12, 80, 6);
            assert_eq!(top.is_some(), accepted, "noise {noise}");
            if let Some(top) = top {
                assert!((top.value - want).abs() <= 1e-7 * want.abs(), "{} vs {want}", top.value);
                let relative = top.residual / top.value.abs();
                assert!(relative > 1e-11 && relative <= 1e-7, "the floor is reported: {relative:e}");
            }
        }
    }

    #[test]
    fn tridiagonal_top_eigenpair_matches_dense() {
        for (k, seed) in [(1usize, 1u64), (2, 2), (7, 3), (40, 4), (90, 5)] {
            let v = pseudo_random_vector(2 * k, seed);
            let alpha: Vec<f64> = (0..k).map(|i| v[i].re * 3.0).collect();
            let beta: Vec<f64> = (0..k.saturating_sub(1)).map(|i| v[k + i].im + 0.6).collect();
            let (theta, s) = tridiag_max(&alpha, &beta);
            let t = Mat::from_fn(k, k, |i, j| {
                if i == j {
                    alpha[i]
                } else if i == j + 1 {
                    beta[j]
                } else if j == i + 1 {
                    beta[i]
                } else {
                    0.0
                }
            });
            let e = SelfAdjointEigen::new(t.as_ref(), Side::Lower).expect("eigen");
            let want = e.S().column_vector()[k - 1];
            assert!((theta - want).abs() < 1e-12 * want.abs().max(1.0), "k={k}: {theta} vs {want}");
            let x = Mat::from_fn(k, 1, |i, _| s[i]);
            let r = (&t * &x - &x * faer::Scale(theta)).norm_max();
            assert!(r < 1e-10, "k={k}: residual {r}");
        }
    }

    #[test]
    fn generalized_reduction_satisfies_the_equation() {
        let n = 12;
        let a = random_herm(n, 5);
        let g = random_herm(n, 6);
        // B = G^H G + I is Hermitian positive definite
        let b = g.adjoint() * &g + Mat::<c64>::identity(n, n);
        let e = gen_herm_eigen(&a, &b, "B").expect("eigen");
        for k in 0..n {
            let x = e.vectors.col(k).to_owned();
            let ax = &a * &x;
            let bx = &b * &x;
            let mut r: f64 = 0.0;
            for i in 0..n {
                r = r.max((ax[i] - bx[i] * e.values[k]).norm());
            }
            assert!(r < 1e-10, "residual {r}");
        }
        let real_a = Mat::from_fn(n, n, |i, j| a[(i, j)].re);
        let real_b = Mat::from_fn(n, n, |i, j| b[(i, j)].re);
        let er = gen_sym_eigen_real(&real_a, &real_b, "B").expect("eigen");
        for k in 0..n {
            let x = er.vectors.col(k).to_owned();
            let r = (&real_a * &x - (&real_b * &x) * er.values[k]).norm_max();
            assert!(r < 1e-10);
        }
    }
}
