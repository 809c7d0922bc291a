//! Linear solves `(A + sum_k u_k v_k^T) x = b` with `A` sparse and factored once.
//!
//! The Newton matrices of all three integrators are a constant sparse part (inertia
//! diagonal, damping diagonal, stiffness stencils) plus a few dense rank-one terms
//! (the centre-of-mass coupling through `zeta = mu^T z`, the orientation, the
//! translation velocities). The sparse part is factored once per simulation (Cholesky or
//! LU, [`SparseFactor`]); each
//! step then costs one sparse solve per *changing* rank-one column plus a small dense
//! capacitance solve (Woodbury without inverting anything but the capacitance).

use super::SimError;
use crate::factor::cholesky::{CholeskyUse, OrderedCholesky};
use crate::factor::lu::{OrderedLu, OrderedSymbolicLu};
use faer::sparse::{SparseColMat, Triplet};
use nalgebra::DMatrix;

/// A sparse factorization of an `n x n` matrix: Cholesky when the matrix is symmetric
/// and positive definite (the step matrices of all three models, which leave the
/// unsymmetric advection terms to the Newton iteration), LU with partial pivoting
/// otherwise (a fallback no model's step matrix takes today).
///
/// Cholesky (faer's) stores one triangle and needs no pivoting. Measured on
/// the nonlinear step matrix of a two-wing rectangle of 25,538 masses: the factorization
/// takes 0.10 s against LU's 0.29 s, one solve 4.6 ms against 7.4 ms (docs/scale.md#simulation).
/// The Cholesky values are stored column by column ([`CholeskyUse::RepeatedSolves`]): a
/// step matrix is factored once and solved at every correction, one right-hand side at a
/// time, and that storage solves fastest on the larger lattices.
/// Both take their ordering from [`crate::factor`]: AMD or COLAMD, unless that would fill
/// more than twice a nested dissection over the unknowns' points, whose fill is certified
/// `O(n log n)` on a lattice (docs/scale.md#storage).
pub(crate) struct SparseFactor {
    factor: Factor,
    n: usize,
}

enum Factor {
    Cholesky(Box<OrderedCholesky>),
    Lu(Box<(OrderedSymbolicLu, OrderedLu<f64>)>),
}

impl SparseFactor {
    /// Factors the matrix given by `(row, col, value)` triplets (duplicates summed) whose
    /// first `points.len()` unknowns sit at `points` in the plane (any unknowns may be
    /// without one; with none, the ordering is AMD).
    pub(crate) fn new(n: usize, triplets: &[(usize, usize, f64)], points: &[[f64; 2]]) -> Result<Self, SimError> {
        let t: Vec<Triplet<usize, usize, f64>> = triplets.iter().map(|&(r, c, v)| Triplet::new(r, c, v)).collect();
        let mat = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &t)
            .map_err(|e| SimError::Linear(format!("sparse matrix: {e:?}")))?;
        if is_symmetric(&mat) {
            // a symmetric matrix that is not positive definite falls through to LU
            // factored once, solved at every Newton correction: the storage that solves fastest
            if let Some(llt) =
                OrderedCholesky::for_use(&mat, points, CholeskyUse::RepeatedSolves).map_err(SimError::Linear)?
            {
                return Ok(SparseFactor { factor: Factor::Cholesky(Box::new(llt)), n });
            }
        }
        let symbolic = OrderedSymbolicLu::new(mat.symbolic(), points).map_err(SimError::Linear)?;
        let lu = symbolic.factor(mat.as_ref()).ok_or_else(|| SimError::Linear("sparse LU: singular matrix".into()))?;
        Ok(SparseFactor { factor: Factor::Lu(Box::new((symbolic, lu))), n })
    }

    /// Whether the factorization is a Cholesky one (the matrix was symmetric positive
    /// definite) with its values stored column by column, as the rule for step matrices says.
    #[cfg(test)]
    pub(crate) fn is_simplicial_cholesky(&self) -> bool {
        matches!(&self.factor, Factor::Cholesky(llt) if llt.is_simplicial())
    }

    /// Overwrites `b` with `A^{-1} b`; `b` holds one right-hand side or several, column
    /// after column (its length a multiple of `n`). Several are solved in one sweep over
    /// the factor (faer's sweeps carry up to four columns at a time), which reads the
    /// factor once for them all.
    pub(crate) fn solve_in_place(&self, b: &mut [f64]) {
        debug_assert!(b.len().is_multiple_of(self.n.max(1)), "whole columns");
        let columns = b.len() / self.n.max(1);
        let m = faer::MatMut::from_column_major_slice_mut(b, self.n, columns);
        match &self.factor {
            Factor::Cholesky(llt) => llt.solve_in_place(m),
            Factor::Lu(lu) => lu.1.solve_in_place(&lu.0, m, false),
        }
    }
}

/// Whether a CSC matrix (sorted, duplicates summed) equals its transpose to rounding
/// (`1e-13` relative per entry: the two triangles of a stencil sum are assembled in
/// different orders, so they differ in the last bits; Cholesky reads the lower one).
fn is_symmetric(mat: &SparseColMat<usize, f64>) -> bool {
    let m = mat.as_ref();
    let (col_ptr, row_idx, vals) = (m.col_ptr(), m.row_idx(), m.val());
    let entry = |r: usize, c: usize| -> Option<f64> {
        let rows = &row_idx[col_ptr[c]..col_ptr[c + 1]];
        rows.binary_search(&r).ok().map(|k| vals[col_ptr[c] + k])
    };
    (0..m.ncols()).all(|c| {
        (col_ptr[c]..col_ptr[c + 1]).all(|k| {
            let r = row_idx[k];
            r == c || entry(c, r).is_some_and(|v| (v - vals[k]).abs() <= 1e-13 * (v.abs() + vals[k].abs()))
        })
    })
}

/// The `u` of a rank-one term: a fixed column (whose `A^{-1} u` was computed once) or a new one.
pub(crate) enum Column {
    /// Index into the fixed columns given to [`LowRankSystem::new`].
    Fixed(usize),
    /// A column that changes from step to step.
    Dynamic(Vec<f64>),
}

/// `A + sum_k u_k v_k^T` ready to solve (see the module docs).
pub(crate) struct LowRankSystem {
    base: SparseFactor,
    fixed: Vec<Vec<f64>>,
    /// `A^{-1} u_k` of the current terms.
    z: Vec<Vec<f64>>,
    /// `v_k` of the current terms.
    v: Vec<Vec<f64>>,
    /// LU of the capacitance `I + V^T A^{-1} U`.
    cap: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl LowRankSystem {
    /// Factors the sparse part and precomputes `A^{-1} u` for the fixed columns.
    pub(crate) fn new(base: SparseFactor, fixed_columns: &[Vec<f64>]) -> Self {
        debug_assert!(fixed_columns.iter().all(|u| u.len() == base.n), "columns of the system's size");
        let mut block: Vec<f64> = fixed_columns.concat();
        base.solve_in_place(&mut block);
        let n = base.n;
        let fixed = (0..fixed_columns.len()).map(|k| block[k * n..(k + 1) * n].to_vec()).collect();
        LowRankSystem { base, fixed, z: Vec::new(), v: Vec::new(), cap: None }
    }

    /// Whether the sparse part was factored by Cholesky, stored column by column (see
    /// [`SparseFactor`]).
    #[cfg(test)]
    pub(crate) fn is_simplicial_cholesky(&self) -> bool {
        self.base.is_simplicial_cholesky()
    }

    /// Sets the rank-one terms `u_k v_k^T` for the following solves.
    pub(crate) fn set_terms(&mut self, terms: Vec<(Column, Vec<f64>)>) -> Result<(), SimError> {
        self.z.clear();
        self.v.clear();
        // the new columns are solved together: one sweep over the factor for up to four
        // of them (the nonlinear model has one per body coordinate, at every refresh)
        let n = self.base.n;
        let mut block = Vec::new();
        for (u, _) in &terms {
            if let Column::Dynamic(u) = u {
                debug_assert_eq!(u.len(), n, "a column of the system's size");
                block.extend_from_slice(u);
            }
        }
        self.base.solve_in_place(&mut block);
        // the solved columns come back in the order they went in
        let mut solved = 0;
        for (u, v) in terms {
            let z = match u {
                Column::Fixed(i) => self.fixed[i].clone(),
                Column::Dynamic(_) => {
                    solved += 1;
                    block[(solved - 1) * n..solved * n].to_vec()
                }
            };
            self.z.push(z);
            self.v.push(v);
        }
        let k = self.z.len();
        if k == 0 {
            self.cap = None;
            return Ok(());
        }
        let mut c = DMatrix::<f64>::identity(k, k);
        for r in 0..k {
            for s in 0..k {
                c[(r, s)] += dot(&self.v[r], &self.z[s]);
            }
        }
        let lu = c.lu();
        if !lu.is_invertible() {
            return Err(SimError::Linear("singular capacitance matrix in the Newton step".into()));
        }
        self.cap = Some(lu);
        Ok(())
    }

    /// Overwrites `b` with `(A + U V^T)^{-1} b` (one right-hand side).
    pub(crate) fn solve_in_place(&self, b: &mut [f64]) {
        debug_assert_eq!(b.len(), self.base.n, "one right-hand side");
        self.base.solve_in_place(b);
        if let Some(cap) = &self.cap {
            let t = nalgebra::DVector::from_iterator(self.v.len(), self.v.iter().map(|v| dot(v, b)));
            if let Some(s) = cap.solve(&t) {
                for (zk, sk) in self.z.iter().zip(s.iter()) {
                    for (bi, zi) in b.iter_mut().zip(zk) {
                        *bi -= zi * sk;
                    }
                }
            }
        }
    }
}

/// Sparse triplets `(row, col, value)`.
pub(crate) type Triplets = Vec<(usize, usize, f64)>;

/// Rank-one terms `(u, v)` standing for `u v^T`.
pub(crate) type RankOne = Vec<(Vec<f64>, Vec<f64>)>;

/// Sums weighted structured matrices `sum_w w E^T C E` over theta into a sparse part and
/// rank-one terms, for a system of size `n_total >= n_theta` whose first `n_theta`
/// unknowns are theta.
///
/// The sparse part is the mass-mass block of the summed core (stencil couplings only) with 1
/// on the angle diagonal; the rest is rank-one: the `zeta` row and column,
/// `c_12 mu^T + mu (c_21 + c_22 mu)^T`, and the angle rows and columns (each angle couples
/// to every mass: dense rows that would fill a sparse factorization),
/// `sum_a C[m, a] e_a^T + e_a (C[a, :] - e_a)^T`. Indices `>= n_masses` below `n_theta`
/// are angles. Returns `(triplets, [(u, v)])`, vectors of length `n_total`.
pub(crate) fn structured_sum(
    parts: &[(f64, &crate::sparse::ComMatrix)],
    mu: &[f64],
    n_masses: usize,
    n_total: usize,
) -> (Triplets, RankOne) {
    let n = mu.len();
    let mut trip = Vec::new();
    let mut c12 = vec![0.0; n_total];
    let mut c21 = vec![0.0; n_total];
    let mut c22 = 0.0;
    let n_ang = n - n_masses;
    let mut ang_col = vec![vec![0.0; n_total]; n_ang];
    let mut ang_row = vec![vec![0.0; n_total]; n_ang];
    for &(w, m) in parts {
        for (r, c, v) in m.core.iter() {
            let v = w * v;
            match (r < n, c < n) {
                (true, true) if r >= n_masses => ang_row[r - n_masses][c] += v,
                (true, true) if c >= n_masses => ang_col[c - n_masses][r] += v,
                (true, true) => trip.push((r, c, v)),
                (true, false) => c12[r] += v,
                (false, true) => c21[c] += v,
                (false, false) => c22 += v,
            }
        }
    }
    let mut mu_full = vec![0.0; n_total];
    mu_full[..n].copy_from_slice(mu);
    let mut row = c21;
    for (r, m) in row.iter_mut().zip(&mu_full) {
        *r += c22 * m;
    }
    let mut terms = Vec::new();
    if c12.iter().any(|v| *v != 0.0) {
        terms.push((c12, mu_full.clone()));
    }
    if row.iter().any(|v| *v != 0.0) {
        terms.push((mu_full, row));
    }
    for (a, (col, mut arow)) in ang_col.into_iter().zip(ang_row).enumerate() {
        let ia = n_masses + a;
        trip.push((ia, ia, 1.0));
        arow[ia] -= 1.0;
        let mut e = vec![0.0; n_total];
        e[ia] = 1.0;
        terms.push((col, e.clone()));
        terms.push((e, arow));
    }
    (trip, terms)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A symmetric positive definite matrix (a 2D 5-point Laplacian plus a diagonal) takes
    /// the Cholesky path, an unsymmetric or an indefinite one the LU path, and each solves
    /// to rounding.
    #[test]
    fn cholesky_for_symmetric_positive_definite_lu_otherwise() {
        let side = 6;
        let n = side * side;
        let laplacian = |skew: f64, shift: f64| {
            let mut trip = Vec::new();
            for i in 0..n {
                trip.push((i, i, 4.0 + shift + 0.1 * i as f64));
                for j in [i + 1, i + side] {
                    if j < n && (j != i + 1 || (i + 1) % side != 0) {
                        let c = -(1.0 + 0.01 * i as f64) / 3.0;
                        trip.push((i, j, c));
                        trip.push((j, i, c + skew));
                    }
                }
            }
            trip
        };
        for (skew, shift, cholesky) in [(0.0, 0.0, true), (0.3, 0.0, false), (0.0, -6.0, false)] {
            let trip = laplacian(skew, shift);
            let f = SparseFactor::new(n, &trip, &[]).expect("factor");
            assert_eq!(f.is_simplicial_cholesky(), cholesky, "skew {skew}, shift {shift}");
            let mut dense = DMatrix::<f64>::zeros(n, n);
            for &(r, c, v) in &trip {
                dense[(r, c)] += v;
            }
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let mut x = b.clone();
            f.solve_in_place(&mut x);
            let res = &dense * nalgebra::DVector::from_vec(x) - nalgebra::DVector::from_vec(b);
            assert!(res.norm() < 1e-12, "residual {}", res.norm());
        }
    }

    /// The step matrices' rule holds where it matters: on a grid large enough that faer
    /// would store the Cholesky values by supernodes, the simulators' factor stores them
    /// column by column, and solves.
    #[test]
    fn step_matrices_are_stored_column_by_column_where_faer_would_use_supernodes() {
        let (couplings, points) = crate::factor::test_grid(100);
        let n = points.len();
        let mut trip: Vec<(usize, usize, f64)> = (0..n).map(|i| (i, i, 9.0)).collect();
        for &(v, u) in &couplings {
            trip.push((v, u, -1.0));
            trip.push((u, v, -1.0));
        }
        let t: Vec<Triplet<usize, usize, f64>> = trip.iter().map(|&(r, c, v)| Triplet::new(r, c, v)).collect();
        let mat = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &t).expect("matrix");
        let general = OrderedCholesky::new(&mat, &points).expect("analysis").expect("definite");
        assert!(!general.is_simplicial(), "faer's own choice is supernodal at this size");
        let f = SparseFactor::new(n, &trip, &points).expect("factor");
        assert!(f.is_simplicial_cholesky());
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut x = b.clone();
        f.solve_in_place(&mut x);
        let mut residual = b.clone();
        for &(r, c, v) in &trip {
            residual[r] -= v * x[c];
        }
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(norm(&residual) < 1e-12 * norm(&b), "residual {}", norm(&residual));
    }

    /// A fixed column and five new ones (more than one of faer's four-column sweeps, so the
    /// batched solve of the new columns covers a full sweep and a partial one) against the
    /// dense matrix, with a symmetric sparse part (the Cholesky path every simulator takes)
    /// and an unsymmetric one (LU).
    #[test]
    fn low_rank_solve_matches_dense() {
        for (lower, cholesky) in [(-1.0, true), (-0.5, false)] {
            low_rank_solve_matches_dense_with(lower, cholesky);
        }
    }

    fn low_rank_solve_matches_dense_with(lower: f64, cholesky: bool) {
        let n = 7;
        let mut trip = Vec::new();
        for i in 0..n {
            trip.push((i, i, 3.0 + i as f64));
            if i + 1 < n {
                trip.push((i, i + 1, -1.0));
                trip.push((i + 1, i, lower));
            }
        }
        let base = SparseFactor::new(n, &trip, &[]).expect("factor");
        assert_eq!(base.is_simplicial_cholesky(), cholesky);
        let column = |k: usize| -> Vec<f64> {
            (0..n).map(|i| (0.1 * (k * k) as f64 + (i * (k + 1)) as f64 * 0.7).sin()).collect()
        };
        let row =
            |k: usize| -> Vec<f64> { (0..n).map(|i| 0.05 * (k + 1) as f64 / (1.0 + i as f64 + k as f64)).collect() };
        let mut sys = LowRankSystem::new(base, &[column(0)]);
        let mut terms = vec![(Column::Fixed(0), row(0))];
        terms.extend((1..6).map(|k| (Column::Dynamic(column(k)), row(k))));
        sys.set_terms(terms).expect("terms");
        let mut dense = DMatrix::<f64>::zeros(n, n);
        for &(r, c, v) in &trip {
            dense[(r, c)] += v;
        }
        for k in 0..6 {
            let (u, v) = (column(k), row(k));
            for r in 0..n {
                for c in 0..n {
                    dense[(r, c)] += u[r] * v[c];
                }
            }
        }
        let b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let mut x = b.clone();
        sys.solve_in_place(&mut x);
        let res = &dense * nalgebra::DVector::from_vec(x) - nalgebra::DVector::from_vec(b);
        assert!(res.norm() < 1e-12, "residual {} (Cholesky: {cholesky})", res.norm());
    }
}
