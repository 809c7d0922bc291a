//! Generalized Lanczos with full reorthogonalization, for a self-adjoint operator
//! `B^{-1} A` in the `B` inner product (`B` positive definite), real or complex: the shared
//! loop of the sparse natural modes (`A = J0`, shift-invert of `K + s J0`, real) and the
//! sparse basic gait (`A = j S`, `B = Y_c`, complex). The callers pick their Ritz pairs from
//! the projected matrix and check the true residuals themselves.

use faer::c64;

/// A field the Lanczos vectors live in: `f64` or `c64`.
pub trait Scalar:
    Copy + std::ops::Add<Output = Self> + std::ops::Sub<Output = Self> + std::ops::Mul<Output = Self>
{
    /// `x^H y` (conjugate-linear in `x`).
    fn dot(x: &[Self], y: &[Self]) -> Self;
    /// The real part.
    fn re(self) -> f64;
    /// The modulus.
    fn modulus(self) -> f64;
    /// The real number `v`.
    fn real(v: f64) -> Self;
    /// The complex conjugate.
    fn conj(self) -> Self;
    /// `self / s` for a real `s` (component-wise, as the hand-written loops divided).
    fn div_real(self, s: f64) -> Self;
}

impl Scalar for f64 {
    fn dot(x: &[f64], y: &[f64]) -> f64 {
        x.iter().zip(y).map(|(a, b)| a * b).sum()
    }
    fn re(self) -> f64 {
        self
    }
    fn modulus(self) -> f64 {
        self.abs()
    }
    fn real(v: f64) -> f64 {
        v
    }
    fn conj(self) -> f64 {
        self
    }
    fn div_real(self, s: f64) -> f64 {
        self / s
    }
}

impl Scalar for c64 {
    fn dot(x: &[c64], y: &[c64]) -> c64 {
        x.iter().zip(y).map(|(a, b)| a.conj() * b).sum()
    }
    fn re(self) -> f64 {
        self.re
    }
    fn modulus(self) -> f64 {
        self.norm()
    }
    fn real(v: f64) -> c64 {
        c64::new(v, 0.0)
    }
    fn conj(self) -> c64 {
        c64::new(self.re, -self.im)
    }
    fn div_real(self, s: f64) -> c64 {
        self / s
    }
}

/// A finished Lanczos run: the `B`-orthonormal vectors `q` and the projected matrix
/// `T = Q^H A Q` (Hermitian, `steps x steps`, from the Gram-Schmidt coefficients and
/// symmetrized).
pub struct Krylov<T> {
    /// The Lanczos vectors.
    pub q: Vec<Vec<T>>,
    /// `T[i][j]`, row-major.
    pub t: Vec<Vec<T>>,
    /// Steps taken: `m`, or fewer when an invariant subspace was found.
    pub steps: usize,
}

/// Outcome of [`lanczos`] before any step.
pub enum Start {
    /// The start vector has a zero `B` norm (nothing in the subspace).
    Zero,
    /// The `B` norm is not a finite number (`B` is not positive definite there).
    NotANumber,
}

impl<T: Scalar> Krylov<T> {
    /// `sum_i y_i q_i` for coefficients `y` over the basis.
    pub fn combine(&self, y: impl Fn(usize) -> T) -> Vec<T> {
        let n = self.q.first().map_or(0, Vec::len);
        let mut x = vec![T::real(0.0); n];
        for (i, qi) in self.q.iter().enumerate().take(self.steps) {
            let c = y(i);
            for (a, b) in x.iter_mut().zip(qi) {
                *a = *a + c * *b;
            }
        }
        x
    }
}

/// The operator of a run: `(q, B q) -> B^{-1} A q`.
pub type Operator<'a, T> = dyn Fn(&[T], &[T]) -> Vec<T> + 'a;

/// `m` steps of Lanczos from `start` (projected by `project`): `op(q, B q)` returns
/// `B^{-1} A q`, `b(x)` returns `B x`. Every new vector is `B`-orthogonalized twice against
/// the whole basis; a new vector whose `B` norm falls below `1e-13` of the diagonal entry
/// ends the run early (an invariant subspace).
pub fn lanczos<T: Scalar>(
    m: usize,
    mut start: Vec<T>,
    op: &Operator<'_, T>,
    b: &dyn Fn(&[T]) -> Vec<T>,
    project: &dyn Fn(&mut [T]),
) -> Result<Krylov<T>, Start> {
    project(&mut start);
    let bs = b(&start);
    let norm = T::dot(&start, &bs).re().sqrt();
    if !norm.is_finite() {
        return Err(Start::NotANumber);
    }
    if norm <= 0.0 {
        return Err(Start::Zero);
    }
    let scale = |v: &[T], s: f64| -> Vec<T> { v.iter().map(|x| x.div_real(s)).collect() };
    let mut q = vec![scale(&start, norm)];
    let mut bq = vec![scale(&bs, norm)];
    let mut h = vec![vec![T::real(0.0); m]; m];
    let mut steps = m;
    for j in 0..m {
        let mut r = op(&q[j], &bq[j]);
        project(&mut r);
        for _ in 0..2 {
            for i in 0..=j {
                let c = T::dot(&bq[i], &r);
                h[i][j] = h[i][j] + c;
                for (a, x) in r.iter_mut().zip(&q[i]) {
                    *a = *a - c * *x;
                }
            }
        }
        if j + 1 == m {
            break;
        }
        let br = b(&r);
        let beta = T::dot(&r, &br).re().max(0.0).sqrt();
        if beta.is_nan() || beta <= 1e-13 * h[j][j].modulus().max(f64::MIN_POSITIVE) {
            steps = j + 1;
            break;
        }
        h[j + 1][j] = T::real(beta);
        q.push(scale(&r, beta));
        bq.push(scale(&br, beta));
    }
    let t = (0..steps).map(|i| (0..steps).map(|j| (h[i][j] + h[j][i].conj()) * T::real(0.5)).collect()).collect();
    q.truncate(steps);
    Ok(Krylov { q, t, steps })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::linalg::pseudo_random_vector;

    /// The generalized eigenvalues of a small symmetric pencil, real and complex, against a
    /// dense solve: `A x = lambda B x` with `B` diagonal positive.
    #[test]
    fn ritz_values_of_a_full_run_are_the_generalized_eigenvalues() {
        let n = 12;
        let v = pseudo_random_vector(n * n, 5);
        // a Hermitian A and a positive diagonal B
        let a = |i: usize, j: usize| -> c64 {
            let x = v[i * n + j] + v[j * n + i].conj();
            if i == j {
                c64::new(x.re, 0.0)
            } else {
                x
            }
        };
        let bd: Vec<f64> = (0..n).map(|i| 1.0 + 0.3 * i as f64).collect();
        let op = |x: &[c64], _bx: &[c64]| -> Vec<c64> {
            (0..n).map(|i| (0..n).map(|j| a(i, j) * x[j]).sum::<c64>() / bd[i]).collect()
        };
        let b = |x: &[c64]| -> Vec<c64> { x.iter().zip(&bd).map(|(x, d)| x * d).collect() };
        let k = lanczos(n, pseudo_random_vector(n, 9), &op, &b, &|_| {}).ok().expect("a run");
        let t = faer::Mat::from_fn(k.steps, k.steps, |i, j| k.t[i][j]);
        let ritz = t.self_adjoint_eigen(faer::Side::Lower).expect("eigen");
        // dense: B^{-1/2} A B^{-1/2}
        let s = faer::Mat::from_fn(n, n, |i, j| a(i, j) / (bd[i] * bd[j]).sqrt());
        let dense = s.self_adjoint_eigen(faer::Side::Lower).expect("eigen");
        assert_eq!(k.steps, n);
        for i in 0..n {
            assert!((ritz.S()[i].re - dense.S()[i].re).abs() < 1e-10, "{i}");
        }
        // the real field: the real part of the same pencil
        let opr = |x: &[f64], _bx: &[f64]| -> Vec<f64> {
            (0..n).map(|i| (0..n).map(|j| a(i, j).re * x[j]).sum::<f64>() / bd[i]).collect()
        };
        let br = |x: &[f64]| -> Vec<f64> { x.iter().zip(&bd).map(|(x, d)| x * d).collect() };
        let start: Vec<f64> = pseudo_random_vector(n, 9).iter().map(|z| z.re).collect();
        let k = lanczos(n, start, &opr, &br, &|_| {}).ok().expect("a run");
        let t = faer::Mat::from_fn(k.steps, k.steps, |i, j| k.t[i][j]);
        let ritz = t.self_adjoint_eigen(faer::Side::Lower).expect("eigen");
        let s = faer::Mat::from_fn(n, n, |i, j| a(i, j).re / (bd[i] * bd[j]).sqrt());
        let dense = s.self_adjoint_eigen(faer::Side::Lower).expect("eigen");
        for i in 0..n {
            assert!((ritz.S()[i] - dense.S()[i]).abs() < 1e-10, "{i}");
        }
        // a zero start is refused
        assert!(matches!(lanczos(n, vec![0.0; n], &opr, &br, &|_| {}), Err(Start::Zero)));
    }
}
