//! A sparse LU with partial pivoting whose column ordering is chosen here, not by faer.
//!
//! faer's high-level sparse LU always orders the columns by COLAMD. For a matrix with a
//! zero-free diagonal (the bordered `A(w)` stores its whole diagonal), whatever the row pivots, `L` and `U` of `A Q` have at most the entries of the
//! Cholesky factor `R` of `Q^T A^T A Q` (George and Ng). So an ordering is judged by the
//! column counts of `R`, which faer computes without factoring anything. Two candidates
//! are counted, COLAMD and the nested dissection of [`crate::factor::dissection`] on the
//! graph of `A^T A` (the masses' points place it). COLAMD is kept unless its `R` holds more
//! than twice the dissection's, whose `R` is certified `O(n log n)` on a lattice
//! (docs/scale.md#storage). faer's own estimate then picks a simplicial or a supernodal
//! factorization, as its high-level LU does.

use crate::factor::dissection::{dissection_order, pick_candidate, usable};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::perm::Perm;
use faer::sparse::linalg::cholesky::simplicial::EliminationTreeRef;
use faer::sparse::linalg::lu::simplicial::{
    factorize_simplicial_numeric_lu, factorize_simplicial_numeric_lu_scratch, SimplicialLu,
};
use faer::sparse::linalg::lu::supernodal::{
    factorize_supernodal_numeric_lu, factorize_supernodal_numeric_lu_scratch, factorize_supernodal_symbolic_lu,
    factorize_supernodal_symbolic_lu_scratch, solve_in_place_scratch, SupernodalLu, SymbolicSupernodalLu,
};
use faer::sparse::linalg::{colamd, qr};
use faer::sparse::FaerError;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::traits::ComplexField;
use faer::{Conj, MatMut};

/// Where a column ordering came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnOrdering {
    /// faer's COLAMD.
    Colamd,
    /// Nested dissection of the graph of `A^T A` over the unknowns' points.
    Dissection,
}

/// A column ordering and the entries of the Cholesky factor `R` of `Q^T A^T A Q` it gives
/// (an upper bound on the entries of `L`, and of `U`).
pub struct ColumnCandidate {
    /// Where it came from.
    pub ordering: ColumnOrdering,
    /// The ordering `Q` (`perm.arrays().0[k]` is the column eliminated `k`-th).
    pub perm: Perm<usize>,
    /// Entries of `R`, diagonal included.
    pub entries: usize,
}

/// The symbolic analysis: the chosen ordering, its supernodes (when the factors are dense
/// enough for blocks to pay), and the transpose pattern the supernodal factorization reads.
#[derive(Debug)]
pub struct OrderedSymbolicLu {
    ordering: ColumnOrdering,
    perm: Perm<usize>,
    entries: usize,
    /// `None`: factor column by column (faer's simplicial LU).
    symbolic: Option<SymbolicSupernodalLu<usize>>,
    transpose: SymbolicSparseColMat<usize>,
    /// Entry `k` of `A` (CSC order) is entry `to_transpose[k]` of `A^T`.
    to_transpose: Vec<usize>,
}

/// The numeric factors of one matrix with the pattern of an [`OrderedSymbolicLu`] (real or
/// complex entries `T`).
pub struct OrderedLu<T> {
    row_fwd: Vec<usize>,
    row_inv: Vec<usize>,
    numeric: Numeric<T>,
}

enum Numeric<T> {
    Simplicial(SimplicialLu<usize, T>),
    Supernodal(SupernodalLu<usize, T>),
}

/// faer's rule for when a supernodal LU pays: the estimated flops per factor entry above
/// this (its `LU_SUPERNODAL_RATIO_FACTOR` times the default threshold 1).
const SUPERNODAL_FLOPS_PER_ENTRY: f64 = 40.0;

/// Whether the factors under this elimination tree and these counts are dense enough for a
/// supernodal LU, by faer's own estimate (the same one its high-level LU makes).
fn supernodal_pays(etree: &[isize], col_counts: &[usize], min_col: &[usize]) -> bool {
    let n = col_counts.len();
    let mut h_counts = vec![0usize; n];
    for &c in min_col {
        if (c as isize) >= 0 {
            h_counts[c] += 1;
        }
    }
    for j in 0..n {
        if let Ok(parent) = usize::try_from(etree[j]) {
            h_counts[parent] += h_counts[j].saturating_sub(1);
        }
    }
    let (mut flops, mut entries) = (0.0, 0.0);
    for (&h, &r) in h_counts.iter().zip(col_counts) {
        let (h, r) = (h as f64, r as f64);
        flops += h + h * r;
        entries += h + r;
    }
    flops / entries > SUPERNODAL_FLOPS_PER_ENTRY
}

fn perm_from_order(order: Vec<usize>) -> Perm<usize> {
    let n = order.len();
    let mut inverse = vec![0; n];
    for (k, &v) in order.iter().enumerate() {
        inverse[v] = k;
    }
    Perm::new_checked(order.into_boxed_slice(), inverse.into_boxed_slice(), n)
}

/// The pattern of `A^T` and where each entry of `A` lands in it.
pub(crate) fn transpose(a: SymbolicSparseColMatRef<'_, usize>) -> (SymbolicSparseColMat<usize>, Vec<usize>) {
    let (m, n) = (a.nrows(), a.ncols());
    let mut col_ptr = vec![0usize; m + 1];
    for &r in a.row_idx() {
        col_ptr[r + 1] += 1;
    }
    for r in 0..m {
        col_ptr[r + 1] += col_ptr[r];
    }
    let mut next = col_ptr.clone();
    let mut row_idx = vec![0usize; a.row_idx().len()];
    let mut to_transpose = vec![0usize; a.row_idx().len()];
    for j in 0..n {
        let range = a.col_ptr()[j]..a.col_ptr()[j + 1];
        for (&r, slot) in a.row_idx()[range.clone()].iter().zip(&mut to_transpose[range]) {
            row_idx[next[r]] = j;
            *slot = next[r];
            next[r] += 1;
        }
    }
    (SymbolicSparseColMat::new_checked(n, m, col_ptr, None, row_idx), to_transpose)
}

/// The graph of `A^T A` (columns sharing a row) as adjacency lists, self-loops included.
pub(crate) fn gram_adjacency(
    a: SymbolicSparseColMatRef<'_, usize>,
    at: SymbolicSparseColMatRef<'_, usize>,
) -> Vec<Vec<usize>> {
    let n = a.ncols();
    let mut mark = vec![usize::MAX; n];
    let mut adjacency = Vec::with_capacity(n);
    for j in 0..n {
        let mut list = Vec::new();
        for &r in &a.row_idx()[a.col_ptr()[j]..a.col_ptr()[j + 1]] {
            for &i in &at.row_idx()[at.col_ptr()[r]..at.col_ptr()[r + 1]] {
                if mark[i] != j {
                    mark[i] = j;
                    list.push(i);
                }
            }
        }
        adjacency.push(list);
    }
    adjacency
}

fn symbolic_error(e: FaerError) -> String {
    format!("symbolic LU: {e:?}")
}

/// Calls `f` with the column elimination tree of `a` under `perm` (the elimination tree of
/// `R`), the column counts of `R` and the first column of each row, as faer's supernodal
/// analysis takes them.
fn with_counts<T>(
    a: SymbolicSparseColMatRef<'_, usize>,
    at: SymbolicSparseColMatRef<'_, usize>,
    perm: &Perm<usize>,
    f: impl FnOnce(EliminationTreeRef<'_, usize>, &[usize], &[usize]) -> T,
) -> T {
    let (m, n) = (a.nrows(), a.ncols());
    let req = StackReq::any_of(&[
        qr::col_etree_scratch::<usize>(m, n),
        qr::postorder_scratch::<usize>(n),
        // the column counts use five n-vectors and one m-vector (faer's own symbolic LU
        // reserves the same)
        StackReq::new::<usize>(n).array(5).and(StackReq::new::<usize>(m)),
    ]);
    let mut buffer = MemBuffer::new(req);
    let stack = MemStack::new(&mut buffer);
    let mut etree = vec![0usize; n];
    let tree = qr::col_etree(a, Some(perm.as_ref()), &mut etree, stack);
    let mut post = vec![0usize; n];
    qr::postorder(&mut post, tree, stack);
    let mut col_counts = vec![0usize; n];
    let mut min_col = vec![0usize; m];
    qr::column_counts_ata(&mut col_counts, &mut min_col, at, Some(perm.as_ref()), tree, &post, stack);
    f(tree, &col_counts, &min_col)
}

fn count(
    a: SymbolicSparseColMatRef<'_, usize>,
    at: SymbolicSparseColMatRef<'_, usize>,
    ordering: ColumnOrdering,
    perm: Perm<usize>,
) -> ColumnCandidate {
    let entries = with_counts(a, at, &perm, |_, counts, _| counts.iter().sum());
    ColumnCandidate { ordering, perm, entries }
}

/// COLAMD and, when the columns have points, nested dissection of `A^T A` over them, in
/// that order: the candidates [`OrderedSymbolicLu::new`] chooses from.
pub(crate) fn column_candidates(
    a: SymbolicSparseColMatRef<'_, usize>,
    at: SymbolicSparseColMatRef<'_, usize>,
    points: &[[f64; 2]],
) -> Result<Vec<ColumnCandidate>, String> {
    let (m, n) = (a.nrows(), a.ncols());
    let mut fwd = vec![0usize; n];
    let mut inv = vec![0usize; n];
    let mut buffer = MemBuffer::try_new(colamd::order_scratch::<usize>(m, n, a.compute_nnz()))
        .map_err(|_| symbolic_error(FaerError::OutOfMemory))?;
    colamd::order(&mut fwd, &mut inv, a, Default::default(), MemStack::new(&mut buffer)).map_err(symbolic_error)?;
    let colamd_perm = Perm::new_checked(fwd.into_boxed_slice(), inv.into_boxed_slice(), n);
    let mut out = vec![count(a, at, ColumnOrdering::Colamd, colamd_perm)];
    if usable(points) {
        let order = dissection_order(&gram_adjacency(a, at), points);
        out.push(count(a, at, ColumnOrdering::Dissection, perm_from_order(order)));
    }
    Ok(out)
}

impl OrderedSymbolicLu {
    /// Analyses the square pattern `a` whose first `points.len()` columns sit at `points`:
    /// COLAMD, unless its `R` holds more than twice the dissection's entries.
    pub fn new(a: SymbolicSparseColMatRef<'_, usize>, points: &[[f64; 2]]) -> Result<Self, String> {
        Self::choosing(a, points, None)
    }

    /// [`OrderedSymbolicLu::new`] with the ordering forced (tests of both paths).
    #[cfg(test)]
    pub(crate) fn with_ordering(
        a: SymbolicSparseColMatRef<'_, usize>,
        points: &[[f64; 2]],
        ordering: ColumnOrdering,
    ) -> Result<Self, String> {
        Self::choosing(a, points, Some(ordering))
    }

    fn choosing(
        a: SymbolicSparseColMatRef<'_, usize>,
        points: &[[f64; 2]],
        forced: Option<ColumnOrdering>,
    ) -> Result<Self, String> {
        if a.col_nnz().is_some() {
            return Err("symbolic LU: the pattern must be compressed (no per-column lengths)".into());
        }
        let (transpose, to_transpose) = transpose(a);
        let mut candidates = column_candidates(a, transpose.as_ref(), points)?;
        let counted: Vec<_> = candidates.iter().map(|c| (c.ordering, c.entries)).collect();
        let pick = pick_candidate(&counted, forced)?;
        let best = candidates.swap_remove(pick);
        let n = a.ncols();
        let mut buffer = MemBuffer::try_new(factorize_supernodal_symbolic_lu_scratch::<usize>(a.nrows(), n))
            .map_err(|_| symbolic_error(FaerError::OutOfMemory))?;
        let symbolic = with_counts(a, transpose.as_ref(), &best.perm, |tree, counts, min_col| {
            if !supernodal_pays(tree.into_inner(), counts, min_col) {
                return Ok(None);
            }
            factorize_supernodal_symbolic_lu(
                a,
                Some(best.perm.as_ref()),
                min_col,
                tree,
                counts,
                MemStack::new(&mut buffer),
                Default::default(),
            )
            .map(Some)
        })
        .map_err(symbolic_error)?;
        Ok(OrderedSymbolicLu {
            ordering: best.ordering,
            perm: best.perm,
            entries: best.entries,
            symbolic,
            transpose,
            to_transpose,
        })
    }

    /// Whether the factorization works in supernodal blocks (else column by column).
    pub fn is_supernodal(&self) -> bool {
        self.symbolic.is_some()
    }

    /// The ordering chosen.
    pub fn ordering(&self) -> ColumnOrdering {
        self.ordering
    }

    /// Entries of `R` under the chosen ordering: a bound on the entries of `L` and of `U`.
    pub fn entries_bound(&self) -> usize {
        self.entries
    }

    /// Factors `a` (the analysed pattern) with partial pivoting; `None` when faer reports it
    /// singular, when the workspace cannot be allocated, or when `a` has another size or
    /// number of entries than the analysed pattern. Numerically tiny pivots are not caught here: [`crate::gait::sparse_op`] checks a
    /// solve's residual after every factorization.
    pub fn factor<T: ComplexField>(&self, a: SparseColMatRef<'_, usize, T>) -> Option<OrderedLu<T>> {
        let n = a.ncols();
        // only a matrix with the analysed pattern can use this analysis
        if a.val().len() != self.to_transpose.len() || n != self.perm.len() || a.symbolic().col_nnz().is_some() {
            return None;
        }
        let mut row_fwd = vec![0usize; n];
        let mut row_inv = vec![0usize; n];
        let Some(symbolic) = &self.symbolic else {
            let mut numeric = SimplicialLu::new();
            let scratch = factorize_simplicial_numeric_lu_scratch::<usize, T>(a.nrows(), n);
            let mut buffer = MemBuffer::try_new(scratch).ok()?;
            factorize_simplicial_numeric_lu(
                &mut row_fwd,
                &mut row_inv,
                &mut numeric,
                a,
                self.perm.as_ref(),
                MemStack::new(&mut buffer),
            )
            .ok()?;
            return Some(OrderedLu { row_fwd, row_inv, numeric: Numeric::Simplicial(numeric) });
        };
        let mut at_values = vec![faer::traits::math_utils::zero::<T>(); a.val().len()];
        for (k, v) in a.val().iter().enumerate() {
            at_values[self.to_transpose[k]] = v.clone();
        }
        let at = SparseColMatRef::new(self.transpose.as_ref(), &at_values);
        let mut numeric = SupernodalLu::new();
        let scratch = factorize_supernodal_numeric_lu_scratch::<usize, T>(symbolic, Default::default());
        let mut buffer = MemBuffer::try_new(scratch).ok()?;
        factorize_supernodal_numeric_lu(
            &mut row_fwd,
            &mut row_inv,
            &mut numeric,
            a,
            at,
            self.perm.as_ref(),
            symbolic,
            faer::get_global_parallelism(),
            MemStack::new(&mut buffer),
            Default::default(),
        )
        .ok()?;
        Some(OrderedLu { row_fwd, row_inv, numeric: Numeric::Supernodal(numeric) })
    }
}

impl<T: ComplexField> OrderedLu<T> {
    /// `rhs <- A^{-1} rhs`, or `A^{-H} rhs` when `adjoint`.
    pub fn solve_in_place(&self, symbolic: &OrderedSymbolicLu, rhs: MatMut<'_, T>, adjoint: bool) {
        let n = self.row_fwd.len();
        let par = faer::get_global_parallelism();
        let mut buffer = MemBuffer::new(solve_in_place_scratch::<usize, T>(n, rhs.ncols(), par));
        let stack = MemStack::new(&mut buffer);
        let row_perm = faer::perm::PermRef::new_checked(&self.row_fwd, &self.row_inv, n);
        let (conj, col_perm) = (if adjoint { Conj::Yes } else { Conj::No }, symbolic.perm.as_ref());
        match (&self.numeric, adjoint) {
            (Numeric::Simplicial(lu), false) => lu.solve_in_place_with_conj(row_perm, col_perm, conj, rhs, par, stack),
            (Numeric::Simplicial(lu), true) => {
                lu.solve_transpose_in_place_with_conj(row_perm, col_perm, conj, rhs, par, stack)
            }
            (Numeric::Supernodal(lu), false) => lu.solve_in_place_with_conj(row_perm, col_perm, conj, rhs, par, stack),
            (Numeric::Supernodal(lu), true) => {
                lu.solve_transpose_in_place_with_conj(row_perm, col_perm, conj, rhs, par, stack)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::SparseColMat;
    use faer::{c64, Mat};

    /// An unsymmetric complex matrix on [`crate::factor::test_grid`], with its points.
    fn grid_matrix(side: usize) -> (SparseColMat<usize, c64>, Vec<[f64; 2]>) {
        use faer::sparse::Triplet;
        let n = side * side;
        let (couplings, points) = crate::factor::test_grid(side);
        let mut triplets: Vec<_> = (0..n).map(|v| Triplet::new(v, v, c64::new(1.0 + 0.01 * v as f64, 0.3))).collect();
        for (v, u) in couplings {
            let w = 0.1 * ((v * 7 + u * 3) % 11) as f64 - 0.5;
            triplets.push(Triplet::new(v, u, c64::new(w, 0.05 * w)));
            triplets.push(Triplet::new(u, v, c64::new(-0.7 * w, 0.2)));
        }
        (SparseColMat::try_new_from_triplets(n, n, &triplets).expect("matrix"), points)
    }

    /// Both orderings, column by column (a small grid) and in supernodal blocks (a larger
    /// one), solve `A x = b` and `A^H x = b` to rounding against the dense product.
    #[test]
    fn both_orderings_solve_and_solve_adjoint() {
        for (side, supernodal) in [(12, false), (40, true)] {
            let (a, points) = grid_matrix(side);
            check_solves(&a, &points, supernodal);
        }
    }

    fn check_solves(a: &SparseColMat<usize, c64>, points: &[[f64; 2]], supernodal: bool) {
        let n = a.nrows();
        let dense = a.to_dense();
        let b = Mat::<c64>::from_fn(n, 1, |i, _| c64::new((i as f64 * 0.37).sin(), (i as f64 * 0.11).cos()));
        for ordering in [ColumnOrdering::Colamd, ColumnOrdering::Dissection] {
            let symbolic = OrderedSymbolicLu::with_ordering(a.symbolic(), points, ordering).expect("analysis");
            assert_eq!(symbolic.ordering(), ordering);
            assert_eq!(symbolic.is_supernodal(), supernodal, "{n} unknowns, {ordering:?}");
            let lu = symbolic.factor(a.as_ref()).expect("factors");
            for adjoint in [false, true] {
                let mut x = b.clone();
                lu.solve_in_place(&symbolic, x.as_mut(), adjoint);
                let ax = if adjoint { dense.adjoint() * &x } else { &dense * &x };
                let err = (&ax - &b).norm_l2() / b.norm_l2();
                assert!(err < 1e-12, "{ordering:?}, adjoint {adjoint}: residual {err}");
            }
        }
    }
}
