//! Matrix-free Krylov tools on a linear operator given by its action: GMRES for the Newton
//! steps and Arnoldi Ritz values for the Floquet multipliers.

use nalgebra::DMatrix;
use num_complex::Complex64;

/// A linear operator given by its action, which may fail with `E`.
pub(crate) type Operator<'a, E> = dyn FnMut(&[f64]) -> Result<Vec<f64>, E> + 'a;

/// The eigenvalues of the square matrix `m` by faer's dense eigenvalue solver, which caps its
/// QR iterations and says when they fail (`None` then, or when `m` is not square or has a
/// non-finite entry).
/// nalgebra's `complex_eigenvalues` iterates without a cap: on a stiff monodromy matrix of
/// the tests it never returned.
pub fn eigenvalues(m: &DMatrix<f64>) -> Option<Vec<Complex64>> {
    if m.nrows() != m.ncols() || m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let a = faer::Mat::<f64>::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)]);
    a.eigenvalues().ok().map(|v| v.into_iter().map(|z| Complex64::new(z.re, z.im)).collect())
}

/// The eigenvalue iteration of [`eigenvalues`] failed at an Arnoldi run's last step and at
/// every step before it that was tried.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct EigenvaluesFailed;

/// `sqrt(sum v_i^2)`.
pub(crate) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A Krylov basis built by the Arnoldi process with modified Gram-Schmidt.
struct Arnoldi {
    /// Orthonormal basis vectors.
    v: Vec<Vec<f64>>,
    /// Hessenberg entries by column: `h[j]` has `j + 2` entries.
    h: Vec<Vec<f64>>,
}

impl Arnoldi {
    fn new(start: &[f64]) -> Option<Self> {
        let b = norm(start);
        if !(b.is_finite() && b > 0.0) {
            return None;
        }
        Some(Arnoldi { v: vec![start.iter().map(|x| x / b).collect()], h: Vec::new() })
    }

    /// Extends the basis by `op` of the last vector; returns the new subdiagonal entry.
    fn extend<E>(&mut self, op: &mut Operator<'_, E>) -> Result<f64, E> {
        let last = self.v.len() - 1;
        let mut w = op(&self.v[last])?;
        let mut col = Vec::with_capacity(last + 2);
        for vi in &self.v {
            let c = dot(&w, vi);
            for (wk, vk) in w.iter_mut().zip(vi) {
                *wk -= c * vk;
            }
            col.push(c);
        }
        let beta = norm(&w);
        col.push(beta);
        self.h.push(col);
        if beta > 0.0 && beta.is_finite() {
            self.v.push(w.iter().map(|x| x / beta).collect());
        }
        Ok(beta)
    }
}

/// The outcome of [`gmres`] (the residual it reached is below its tolerance unless the
/// dimension ran out).
pub(crate) struct GmresResult {
    /// The approximate solution.
    pub x: Vec<f64>,
    /// Operator applications.
    pub applications: usize,
}

/// Solves `A x = b` by GMRES from `x = 0` with at most `max_dim` operator applications,
/// stopping at the relative residual `tol`.
pub(crate) fn gmres<E>(op: &mut Operator<'_, E>, b: &[f64], max_dim: usize, tol: f64) -> Result<GmresResult, E> {
    let bnorm = norm(b);
    let Some(mut arn) = Arnoldi::new(b) else {
        return Ok(GmresResult { x: vec![0.0; b.len()], applications: 0 });
    };
    // Givens rotations reduce the Hessenberg matrix to R; g is the rotated right-hand side
    let (mut cs, mut sn, mut r): (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) = (Vec::new(), Vec::new(), Vec::new());
    let mut g = vec![bnorm];
    for j in 0..max_dim.max(1) {
        let beta = arn.extend(op)?;
        let mut col = arn.h[j].clone();
        for i in 0..j {
            let (a, b2) = (col[i], col[i + 1]);
            col[i] = cs[i] * a + sn[i] * b2;
            col[i + 1] = -sn[i] * a + cs[i] * b2;
        }
        let d = col[j].hypot(col[j + 1]);
        let (c, s) = if d > 0.0 { (col[j] / d, col[j + 1] / d) } else { (1.0, 0.0) };
        col[j] = d;
        col.truncate(j + 1);
        cs.push(c);
        sn.push(s);
        g.push(-s * g[j]);
        g[j] *= c;
        r.push(col);
        if g[j + 1].abs() <= tol * bnorm || !(beta > 0.0 && beta.is_finite()) {
            break;
        }
    }
    let k = r.len();
    let mut y = vec![0.0; k];
    for i in (0..k).rev() {
        let s: f64 = (i + 1..k).map(|l| r[l][i] * y[l]).sum();
        y[i] = if r[i][i] != 0.0 { (g[i] - s) / r[i][i] } else { 0.0 };
    }
    let mut x = vec![0.0; b.len()];
    for (yi, vi) in y.iter().zip(&arn.v) {
        for (xk, vk) in x.iter_mut().zip(vi) {
            *xk += yi * vk;
        }
    }
    Ok(GmresResult { x, applications: k })
}

/// The Ritz values of an Arnoldi run on the period map's Jacobian.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Ritz {
    /// Their moduli, largest first (approximations of those of the dominant eigenvalues).
    pub moduli: Vec<f64>,
    /// Whether the leading [`RITZ_CONVERGED`] Ritz pairs converged: each residual
    /// `|h_{m+1,m} y_m|` (`y` the unit eigenvector of the Hessenberg matrix) fell below the
    /// tolerance times its modulus, or the Krylov space became invariant.
    pub converged: bool,
}

/// The Ritz values of `op` from Arnoldi steps started at `start`: `min_steps` at least,
/// then until each of the leading [`RITZ_CONVERGED`] Ritz pairs has a residual of at most
/// `tol` times its modulus, and at most `max_steps`. On the non-normal period maps of a damped lattice a fixed handful of
/// steps is not enough: the dominant Ritz value climbs for tens of steps before it settles
/// (docs/simulate.md#periodic-steady-states).
pub(crate) fn ritz_values<E: From<EigenvaluesFailed>>(
    op: &mut Operator<'_, E>,
    start: &[f64],
    (min_steps, max_steps): (usize, usize),
    tol: f64,
) -> Result<Ritz, E> {
    let Some(mut arn) = Arnoldi::new(start) else { return Ok(Ritz { moduli: Vec::new(), converged: true }) };
    let max_steps = max_steps.max(1);
    // the moduli of the last step whose eigenvalues were found
    let mut last: Option<Vec<f64>> = None;
    loop {
        let beta = arn.extend(op)?;
        let k = arn.h.len();
        // a zero new vector: the space is invariant and its Ritz values are eigenvalues
        let invariant = beta == 0.0;
        if !beta.is_finite() {
            // a non-finite new column ends the run, unconverged, with the steps before it
            let moduli = last.or_else(|| {
                eigenvalues(&hessenberg(&arn.h, k - 1)).map(|e| by_modulus(e).iter().map(|z| z.norm()).collect())
            });
            return Ok(Ritz { moduli: moduli.unwrap_or_default(), converged: false });
        }
        let final_step = invariant || k >= max_steps;
        if !(final_step || k >= min_steps) {
            continue;
        }
        let hm = hessenberg(&arn.h, k);
        let Some(eig) = eigenvalues(&hm) else {
            // the eigenvalue iteration failed on this Hessenberg matrix: the next step's may
            // do; the last step falls back on the estimate before it
            if final_step {
                return match last {
                    Some(moduli) => Ok(Ritz { moduli, converged: false }),
                    None => Err(E::from(EigenvaluesFailed)),
                };
            }
            continue;
        };
        let eig = by_modulus(eig);
        let moduli: Vec<f64> = eig.iter().map(|z| z.norm()).collect();
        // the leading few must all have converged: a dominant Ritz value can settle on an
        // eigenvalue while a larger one, hardly in the start vector, is still forming
        let converged = invariant
            || !eig.is_empty()
                && eig
                    .iter()
                    .take(RITZ_CONVERGED)
                    .all(|&theta| ritz_residual(&hm, theta, beta) <= tol * theta.norm().max(f64::MIN_POSITIVE));
        if converged || final_step {
            return Ok(Ritz { moduli, converged });
        }
        last = Some(moduli);
    }
}

/// The leading `k x k` block of the Hessenberg matrix stored by columns in `h`.
fn hessenberg(h: &[Vec<f64>], k: usize) -> DMatrix<f64> {
    let mut hm = DMatrix::<f64>::zeros(k, k);
    for (j, col) in h.iter().enumerate().take(k) {
        for (i, &v) in col.iter().enumerate().take(k) {
            hm[(i, j)] = v;
        }
    }
    hm
}

/// The finite values of `eig`, largest modulus first.
fn by_modulus(eig: Vec<Complex64>) -> Vec<Complex64> {
    let mut eig: Vec<Complex64> = eig.into_iter().filter(|z| z.norm().is_finite()).collect();
    eig.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    eig
}

/// `|beta y_k|` for the unit eigenvector `y` of `hm` at the eigenvalue `theta` (inverse
/// iteration with a slightly shifted `theta`): the residual of the Ritz pair.
fn ritz_residual(hm: &DMatrix<f64>, theta: Complex64, beta: f64) -> f64 {
    let k = hm.nrows();
    let shift = theta + Complex64::new(RITZ_SHIFT * (1.0 + theta.norm()), 0.0);
    let a = DMatrix::<Complex64>::from_fn(k, k, |i, j| {
        Complex64::new(hm[(i, j)], 0.0) - if i == j { shift } else { Complex64::new(0.0, 0.0) }
    });
    let lu = a.lu();
    let mut y = nalgebra::DVector::<Complex64>::from_fn(k, |i, _| Complex64::new(1.0 + 0.1 * i as f64, 0.3));
    for _ in 0..INVERSE_ITERATIONS {
        let Some(z) = lu.solve(&y) else { return f64::INFINITY };
        let n = z.norm();
        if !(n.is_finite() && n > 0.0) {
            return f64::INFINITY;
        }
        y = z / Complex64::new(n, 0.0);
    }
    y.iter().next_back().map_or(f64::INFINITY, |last| beta * last.norm())
}

/// How many leading Ritz values must converge.
pub(crate) const RITZ_CONVERGED: usize = 4;

/// Relative shift of the inverse iteration (so the shifted matrix is not exactly singular).
const RITZ_SHIFT: f64 = 1e-10;
/// Inverse iterations for the Ritz vector.
const INVERSE_ITERATIONS: usize = 3;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::periodic::PeriodicError;

    /// A diagonal operator with the given entries.
    fn diag(d: Vec<f64>) -> impl FnMut(&[f64]) -> Result<Vec<f64>, PeriodicError> {
        move |x: &[f64]| Ok(x.iter().zip(&d).map(|(a, b)| a * b).collect())
    }

    #[test]
    fn gmres_solves_a_small_system() {
        let d: Vec<f64> = (1..=6).map(|i| i as f64).collect();
        let b = vec![1.0, -2.0, 0.5, 3.0, 1.0, -1.0];
        let r = gmres(&mut diag(d.clone()), &b, 10, 1e-12).unwrap();
        for ((x, bi), di) in r.x.iter().zip(&b).zip(&d) {
            assert!((x - bi / di).abs() < 1e-10, "{x} vs {}", bi / di);
        }
        assert!(r.applications <= 6, "{} applications", r.applications);
    }

    #[test]
    fn ritz_values_find_the_dominant_eigenvalue_and_say_when_they_converged() {
        let d = vec![0.1, -0.7, 0.05, 0.3, 0.01, 0.2];
        let r = ritz_values(&mut diag(d), &[1.0; 6], (2, 6), 1e-8).unwrap();
        assert!((r.moduli[0] - 0.7).abs() < 1e-10, "{r:?}");
        assert!(r.converged);
    }

    /// A non-normal map whose dominant eigenvalue a short Arnoldi run gets wrong: the
    /// iteration goes on until the Ritz residual is small, or reports that it did not get there.
    #[test]
    fn ritz_values_go_on_until_the_dominant_pair_converges() {
        // upper bidiagonal: eigenvalues on the diagonal (0.95 the largest, at the far end,
        // where the start is weakest), each coordinate driving the one before
        let n = 60;
        const COUPLING: f64 = 0.3;
        let diag_of = |i: usize| if i == n - 1 { 0.95 } else { 0.3 + 0.2 * (i as f64 / n as f64) };
        let mut op = |x: &[f64]| -> Result<Vec<f64>, PeriodicError> {
            Ok((0..n).map(|i| diag_of(i) * x[i] + if i + 1 < n { COUPLING * x[i + 1] } else { 0.0 }).collect())
        };
        let start: Vec<f64> = (0..n).map(|i| 1.0 / (1.0 + i as f64)).collect();
        let short = ritz_values(&mut op, &start, (4, 4), 1e-3).unwrap();
        // four steps are off, and know it
        assert!(!short.converged && (short.moduli[0] - 0.95).abs() > 0.02, "{short:?}");
        let long = ritz_values(&mut op, &start, (4, n), 1e-3).unwrap();
        assert!(long.converged, "{long:?}");
        assert!((long.moduli[0] - 0.95).abs() < 1e-3, "{long:?}");
    }
}
