//! Sparse matrices and the centre-of-mass structured form.
//!
//! The centre-of-mass coordinates couple every mass to every other: the body
//! position depends on `zeta = mu^T z` with `mu_i = m_i / m_t`. Every matrix over
//! `theta` is therefore kept as `M = E^T C E`, where `E = [I_n ; mu^T]` appends
//! the single extra coordinate `zeta` and the *core* `C` is sparse with O(n)
//! entries. Products and solves use the structure; [`ComMatrix::to_dense`]
//! multiplies it out only on request.

use serde::{Deserialize, Serialize};

/// A matrix in compressed sparse column form (row indices sorted within a column).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Csc {
    /// Number of rows.
    pub nrows: usize,
    /// Number of columns.
    pub ncols: usize,
    /// `col_ptr[j]..col_ptr[j+1]` indexes the entries of column `j` (length `ncols + 1`).
    pub col_ptr: Vec<usize>,
    /// Row index of each stored entry.
    pub row_idx: Vec<usize>,
    /// Value of each stored entry.
    pub values: Vec<f64>,
}

impl Csc {
    /// An all-zero matrix with no stored entries.
    pub fn zeros(nrows: usize, ncols: usize) -> Self {
        Csc { nrows, ncols, col_ptr: vec![0; ncols + 1], row_idx: Vec::new(), values: Vec::new() }
    }

    /// Builds from `(row, col, value)` triplets; duplicates are summed, exact zeros kept
    /// only if given (so the pattern does not depend on parameter values).
    pub fn from_triplets(nrows: usize, ncols: usize, triplets: &[(usize, usize, f64)]) -> Self {
        let mut sorted: Vec<(usize, usize, f64)> = triplets.to_vec();
        sorted.sort_by_key(|a| (a.1, a.0));
        let mut col_ptr = vec![0usize; ncols + 1];
        let mut row_idx: Vec<usize> = Vec::with_capacity(sorted.len());
        let mut values: Vec<f64> = Vec::with_capacity(sorted.len());
        let mut last: Option<(usize, usize)> = None;
        for &(r, c, v) in &sorted {
            assert!(r < nrows && c < ncols, "triplet ({r}, {c}) outside {nrows}x{ncols}");
            if last == Some((r, c)) {
                *values.last_mut().expect("entry exists") += v;
            } else {
                row_idx.push(r);
                values.push(v);
                col_ptr[c + 1] += 1;
                last = Some((r, c));
            }
        }
        for j in 0..ncols {
            col_ptr[j + 1] += col_ptr[j];
        }
        Csc { nrows, ncols, col_ptr, row_idx, values }
    }

    /// Builds from a dense row-major array, storing the nonzero entries.
    pub fn from_dense(nrows: usize, ncols: usize, dense_row_major: &[f64]) -> Self {
        let mut t = Vec::new();
        for r in 0..nrows {
            for c in 0..ncols {
                let v = dense_row_major[r * ncols + c];
                if v != 0.0 {
                    t.push((r, c, v));
                }
            }
        }
        Self::from_triplets(nrows, ncols, &t)
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.values.len()
    }

    /// Iterates over `(row, col, value)` of the stored entries, column by column.
    pub fn iter(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.ncols).flat_map(move |c| {
            (self.col_ptr[c]..self.col_ptr[c + 1]).map(move |k| (self.row_idx[k], c, self.values[k]))
        })
    }

    /// The entry at `(r, c)` (zero when not stored).
    pub fn get(&self, r: usize, c: usize) -> f64 {
        let range = self.col_ptr[c]..self.col_ptr[c + 1];
        match self.row_idx[range.clone()].binary_search(&r) {
            Ok(k) => self.values[range.start + k],
            Err(_) => 0.0,
        }
    }

    /// `y += alpha * A x`.
    pub fn mul_vec_add(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        for (c, &xv) in x.iter().enumerate().take(self.ncols) {
            let xc = alpha * xv;
            if xc == 0.0 {
                continue;
            }
            let entries = self.col_ptr[c]..self.col_ptr[c + 1];
            // zipped slices: one bounds check per column instead of two per entry
            for (&r, &v) in self.row_idx[entries.clone()].iter().zip(&self.values[entries]) {
                y[r] += v * xc;
            }
        }
    }

    /// `y += alpha * A^T x`.
    pub fn mul_t_vec_add(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        for (c, yc) in y.iter_mut().enumerate().take(self.ncols) {
            let mut s = 0.0;
            let entries = self.col_ptr[c]..self.col_ptr[c + 1];
            for (&r, &v) in self.row_idx[entries.clone()].iter().zip(&self.values[entries]) {
                s += v * x[r];
            }
            *yc += alpha * s;
        }
    }

    /// Dense copy, row-major.
    pub fn to_dense(&self) -> Vec<f64> {
        let mut d = vec![0.0; self.nrows * self.ncols];
        for (r, c, v) in self.iter() {
            d[r * self.ncols + c] += v;
        }
        d
    }

    /// The transpose.
    pub fn transpose(&self) -> Csc {
        let t: Vec<_> = self.iter().map(|(r, c, v)| (c, r, v)).collect();
        Csc::from_triplets(self.ncols, self.nrows, &t)
    }
}

/// A square matrix over `theta` in the structured form `M = E^T C E`,
/// `E = [I_n ; mu^T]` (docs/model.md#generalized-coordinates, docs/model.md#the-bilinear-model; module docs).
///
/// `core` is `(n+1) x (n+1)`; its last row and column belong to `zeta`.
/// `mu` (length `n`) is shared by all matrices of one model and passed in.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComMatrix {
    /// The sparse core `C`, `(n+1) x (n+1)`.
    pub core: Csc,
}

impl ComMatrix {
    /// The size `n` of the matrix it stands for.
    pub fn dim(&self) -> usize {
        self.core.nrows - 1
    }

    /// A plain sparse matrix (no `zeta` coupling) as a structured one.
    pub fn from_plain(a: &Csc) -> Self {
        assert_eq!(a.nrows, a.ncols);
        let t: Vec<_> = a.iter().collect();
        ComMatrix { core: Csc::from_triplets(a.nrows + 1, a.ncols + 1, &t) }
    }

    /// Stored entries of the core: the O(n) storage cost.
    pub fn nnz(&self) -> usize {
        self.core.nnz()
    }

    /// `y = M x = E^T C E x` in O(nnz + n).
    pub fn mul_vec(&self, mu: &[f64], x: &[f64]) -> Vec<f64> {
        let n = self.dim();
        let mut ex = Vec::with_capacity(n + 1);
        ex.extend_from_slice(x);
        ex.push(dot(mu, x));
        let mut cy = vec![0.0; n + 1];
        self.core.mul_vec_add(1.0, &ex, &mut cy);
        let tail = cy[n];
        let mut y = cy;
        y.truncate(n);
        for (yi, mi) in y.iter_mut().zip(mu) {
            *yi += mi * tail;
        }
        y
    }

    /// The dense `n x n` matrix, row-major: `E^T C E` multiplied out.
    pub fn to_dense(&self, mu: &[f64]) -> Vec<f64> {
        let n = self.dim();
        let mut out = vec![0.0; n * n];
        // row/col a of the core maps to e_a (a < n) or to mu (a == n)
        let spread = |a: usize| -> Vec<(usize, f64)> {
            if a < n {
                vec![(a, 1.0)]
            } else {
                mu.iter().enumerate().filter(|(_, m)| **m != 0.0).map(|(i, m)| (i, *m)).collect()
            }
        };
        for (r, c, v) in self.core.iter() {
            for (i, wi) in spread(r) {
                for (j, wj) in spread(c) {
                    out[i * n + j] += v * wi * wj;
                }
            }
        }
        out
    }

    /// The core of a dense matrix with no `zeta` coupling (for tests and small models).
    pub fn from_dense(n: usize, dense_row_major: &[f64]) -> Self {
        Self::from_plain(&Csc::from_dense(n, n, dense_row_major))
    }
}

/// `x . y`.
pub fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// Expands a vector over the extended coordinates `(theta, zeta)` (length `n+1`)
/// to `E^T v` over theta (length `n`).
pub fn expand_vector(mu: &[f64], v_ext: &[f64]) -> Vec<f64> {
    let n = mu.len();
    let tail = v_ext[n];
    (0..n).map(|i| v_ext[i] + mu[i] * tail).collect()
}

/// A rectangular `n x m` matrix whose rows range over theta, in the form `E^T C`
/// with `C` of size `(n+1) x m` (used for `R_theta,r(0)`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComRows {
    /// The sparse core `C`, `(n+1) x m`.
    pub core: Csc,
}

impl ComRows {
    /// The dense `n x m` matrix, row-major.
    pub fn to_dense(&self, mu: &[f64]) -> Vec<f64> {
        let n = self.core.nrows - 1;
        let m = self.core.ncols;
        let mut out = vec![0.0; n * m];
        for (r, c, v) in self.core.iter() {
            if r < n {
                out[r * m + c] += v;
            } else {
                for i in 0..n {
                    out[i * m + c] += mu[i] * v;
                }
            }
        }
        out
    }
}
