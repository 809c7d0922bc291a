//! The structured/sparse path of Theorem 1: `A(w) = E^T C(w) E` is never multiplied out.
//!
//! With the core `C = [C11 c12; c21^T c22]` (the last index is `zeta = mu^T theta`, see
//! [`crate::sparse`]), `A x = b` is the sparse bordered system in `(x, zeta, eta)`:
//!
//! ```text
//! [ C11    c12   mu ] [x   ]   [b]
//! [ c21^T  c22   -1 ] [zeta] = [0]
//! [ mu^T   -1     0 ] [eta ]   [0]
//! ```
//!
//! (the last row gives `zeta = mu^T x`, the middle one `eta = c21^T x + c22 zeta`, and the
//! first then reads `A x = b`). Its adjoint is the bordered system of `C^H`, so `A^{-H}` comes
//! from the same factors. The pattern is fixed, so the symbolic LU (fill-reducing ordering)
//! is computed once per model and only the numeric factorization is repeated per frequency.
//! `H(w) = j w (Lambda - Lambda^T)/2 - v_y Q_y` and `B` are applied in structured form too.

use super::system::GaitError;
use crate::model::BilinearModel;
use crate::sparse::{ComMatrix, Csc};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{c64, Mat};

/// `y += alpha E^T C E x` (or `E^T C^T E x` when `transpose`) for complex `x`, `alpha`.
fn com_mul_add(m: &ComMatrix, mu: &[f64], x: &[c64], alpha: c64, transpose: bool, y: &mut [c64]) {
    let n = mu.len();
    let zeta: c64 = x.iter().zip(mu).map(|(a, b)| a * b).sum();
    let ex = |i: usize| if i < n { x[i] } else { zeta };
    let mut tail = c64::new(0.0, 0.0);
    for (r, c, v) in m.core.iter() {
        let (r, c) = if transpose { (c, r) } else { (r, c) };
        let t = ex(c) * (alpha * v);
        if r < n {
            y[r] += t;
        } else {
            tail += t;
        }
    }
    if tail != c64::new(0.0, 0.0) {
        for (yi, mi) in y.iter_mut().zip(mu) {
            *yi += tail * *mi;
        }
    }
}

/// The per-model data of the sparse path: the union pattern of the bordered cores and
/// its symbolic LU.
#[derive(Debug)]
pub struct SparseSystem {
    n: usize,
    mu: Vec<f64>,
    v_y: f64,
    a_y: f64,
    symbolic_mat: SymbolicSparseColMat<usize>,
    symbolic_lu: SymbolicLu<usize>,
    /// Values of each matrix on the bordered pattern: `(lambda, k, d, j0)` plus constants.
    vals: [Vec<f64>; 4],
    border: Vec<f64>,
    lambda: ComMatrix,
    q_y: ComMatrix,
    b: Csc,
}

impl SparseSystem {
    /// Builds the bordered pattern and its symbolic factorization.
    pub fn new(model: &BilinearModel) -> Result<SparseSystem, GaitError> {
        let p = &model.parts;
        let n = model.n_theta();
        let mu = p.mu.clone();
        let mats = [&model.lambda, &p.k, &p.d, &p.j0];
        // (row, col, which, value): which 0..4 = matrix, 4 = constant border entry
        let mut t: Vec<(usize, usize, usize, f64)> = Vec::new();
        for (w, m) in mats.iter().enumerate() {
            if m.core.nrows != n + 1 || m.core.ncols != n + 1 {
                return Err(GaitError::InvalidArgument("structured matrix of the wrong size".into()));
            }
            for (r, c, v) in m.core.iter() {
                t.push((r, c, w, v));
            }
        }
        for (i, &m) in mu.iter().enumerate() {
            if m != 0.0 {
                t.push((i, n + 1, 4, m));
                t.push((n + 1, i, 4, m));
            }
        }
        t.push((n, n + 1, 4, -1.0));
        t.push((n + 1, n, 4, -1.0));
        // structural zero on the diagonal so every column/row has an entry
        t.push((n + 1, n + 1, 4, 0.0));
        t.push((n, n, 4, 0.0));
        for i in 0..n {
            t.push((i, i, 4, 0.0));
        }
        t.sort_by(|a, b| (a.1, a.0).cmp(&(b.1, b.0)));
        let nb = n + 2;
        let mut col_ptr = vec![0usize; nb + 1];
        let mut row_idx: Vec<usize> = Vec::new();
        let mut vals: [Vec<f64>; 4] = Default::default();
        let mut border: Vec<f64> = Vec::new();
        let mut last = None;
        for &(r, c, w, v) in &t {
            if last != Some((r, c)) {
                row_idx.push(r);
                col_ptr[c + 1] += 1;
                for vv in vals.iter_mut() {
                    vv.push(0.0);
                }
                border.push(0.0);
                last = Some((r, c));
            }
            let k = row_idx.len() - 1;
            if w < 4 {
                vals[w][k] += v;
            } else {
                border[k] += v;
            }
        }
        for j in 0..nb {
            col_ptr[j + 1] += col_ptr[j];
        }
        let symbolic_mat = SymbolicSparseColMat::new_checked(nb, nb, col_ptr, None, row_idx);
        let symbolic_lu = SymbolicLu::try_new(symbolic_mat.as_ref())
            .map_err(|e| GaitError::InvalidArgument(format!("symbolic LU failed: {e:?}")))?;
        Ok(SparseSystem {
            n,
            mu,
            v_y: p.v_y,
            a_y: model.a_y,
            symbolic_mat,
            symbolic_lu,
            vals,
            border,
            lambda: model.lambda.clone(),
            q_y: model.q_y.clone(),
            b: p.b.clone(),
        })
    }

    /// Number of stored entries of the bordered matrix.
    pub fn nnz(&self) -> usize {
        self.border.len()
    }

    /// Factors the bordered `A(w)`; `SingularDynamics` when it is (numerically) singular.
    pub fn factor(&self, w: f64) -> Result<SparseFactored<'_>, GaitError> {
        let (v, w2) = (self.v_y, w * w);
        let values: Vec<c64> = (0..self.border.len())
            .map(|k| {
                c64::new(
                    v * self.vals[0][k] + self.vals[1][k] - w2 * self.vals[3][k] + self.border[k],
                    w * self.vals[2][k],
                )
            })
            .collect();
        let mat = SparseColMatRef::new(self.symbolic_mat.as_ref(), &values);
        let lu = Lu::try_new_with_symbolic(self.symbolic_lu.clone(), mat).map_err(|_| GaitError::SingularDynamics(w))?;
        let f = SparseFactored { sys: self, lu, omega: w };
        // a residual check on one solve detects a numerically singular A(w) (tiny pivots)
        let x0 = super::linalg::pseudo_random_vector(self.n, 7);
        let mut x = x0.clone();
        f.solve(&mut x);
        let mut ax = vec![c64::new(0.0, 0.0); self.n];
        f.apply_a(&x, &mut ax);
        let err = ax.iter().zip(&x0).map(|(a, b)| (a - b).norm_sqr()).sum::<f64>().sqrt();
        let scale = super::linalg::cnorm(&x0);
        if !(err <= 1e-8 * scale) {
            return Err(GaitError::SingularDynamics(w));
        }
        Ok(f)
    }
}

/// The sparse LU of the bordered `A(w)` at one frequency.
pub struct SparseFactored<'a> {
    sys: &'a SparseSystem,
    lu: Lu<usize, c64>,
    /// Frequency.
    pub omega: f64,
}

impl SparseFactored<'_> {
    /// `x <- A^{-1} x` (length `n_theta`).
    pub fn solve(&self, x: &mut [c64]) {
        self.solve_impl(x, false)
    }

    /// `x <- A^{-H} x`.
    pub fn solve_adjoint(&self, x: &mut [c64]) {
        self.solve_impl(x, true)
    }

    fn solve_impl(&self, x: &mut [c64], adjoint: bool) {
        let n = self.sys.n;
        let mut rhs = Mat::<c64>::zeros(n + 2, 1);
        for i in 0..n {
            rhs[(i, 0)] = x[i];
        }
        if adjoint {
            self.lu.solve_adjoint_in_place(rhs.as_mut());
        } else {
            self.lu.solve_in_place(rhs.as_mut());
        }
        for i in 0..n {
            x[i] = rhs[(i, 0)];
        }
    }

    /// `y = A(w) x` in structured form (for checks).
    pub fn apply_a(&self, x: &[c64], y: &mut [c64]) {
        let s = self.sys;
        let w = self.omega;
        y.iter_mut().for_each(|v| *v = c64::new(0.0, 0.0));
        // the core values are not kept per matrix as ComMatrix here, so go through the pattern
        let n = s.n;
        let sym = s.symbolic_mat.as_ref();
        let col_ptr = sym.col_ptr();
        let row_idx = sym.row_idx();
        let mut ext = vec![c64::new(0.0, 0.0); n + 2];
        ext[..n].copy_from_slice(x);
        ext[n] = x.iter().zip(&s.mu).map(|(a, b)| a * b).sum();
        // eta = c21^T x + c22 zeta is obtained from the middle row of the core itself
        let mut out = vec![c64::new(0.0, 0.0); n + 2];
        for c in 0..=n {
            for k in col_ptr[c]..col_ptr[c + 1] {
                let r = row_idx[k];
                if r > n {
                    continue;
                }
                let v = c64::new(s.v_y * s.vals[0][k] + s.vals[1][k] - w * w * s.vals[3][k], w * s.vals[2][k]);
                out[r] += v * ext[c];
            }
        }
        for i in 0..n {
            y[i] = out[i] + out[n] * s.mu[i];
        }
    }

    /// `th = A^{-1} B z`.
    pub fn response(&self, z: &[c64]) -> Vec<c64> {
        let s = self.sys;
        let mut th = vec![c64::new(0.0, 0.0); s.n];
        for (r, c, v) in s.b.iter() {
            th[r] += z[c] * v;
        }
        self.solve(&mut th);
        th
    }

    /// `H(w) th = j w (Lambda - Lambda^T)/2 th - v_y Q_y th`.
    pub fn apply_h(&self, th: &[c64], out: &mut [c64]) {
        let s = self.sys;
        let w = self.omega;
        out.iter_mut().for_each(|v| *v = c64::new(0.0, 0.0));
        com_mul_add(&s.lambda, &s.mu, th, c64::new(0.0, 0.5 * w), false, out);
        com_mul_add(&s.lambda, &s.mu, th, c64::new(0.0, -0.5 * w), true, out);
        com_mul_add(&s.q_y, &s.mu, th, c64::new(-s.v_y, 0.0), false, out);
    }

    /// `Y(w) z = B^T A^{-H} H A^{-1} B z / (2 a_y v_y)`.
    pub fn apply_y(&self, z: &[c64], out: &mut [c64]) {
        let s = self.sys;
        let th = self.response(z);
        let mut h = vec![c64::new(0.0, 0.0); s.n];
        self.apply_h(&th, &mut h);
        self.solve_adjoint(&mut h);
        let scale = 1.0 / (2.0 * s.a_y * s.v_y);
        out.iter_mut().for_each(|v| *v = c64::new(0.0, 0.0));
        for (r, c, v) in s.b.iter() {
            out[c] += h[r] * (v * scale);
        }
    }

    /// `P(w) = A^{-1} B` (dense `n_theta x l`).
    pub fn p_matrix(&self) -> Mat<c64> {
        let s = self.sys;
        let n = s.n;
        let l = s.b.ncols;
        let mut rhs = Mat::<c64>::zeros(n + 2, l);
        for (r, c, v) in s.b.iter() {
            rhs[(r, c)] += c64::new(v, 0.0);
        }
        self.lu.solve_in_place(rhs.as_mut());
        Mat::from_fn(n, l, |i, j| rhs[(i, j)])
    }
}
