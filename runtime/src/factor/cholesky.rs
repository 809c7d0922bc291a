//! A sparse Cholesky factorization whose ordering is chosen here: faer's AMD, or the nested
//! dissection of [`crate::factor::dissection`] when AMD would fill more than twice as much
//! (docs/scale.md#storage). The simulators' step matrices (stored column by column,
//! [`CholeskyUse::RepeatedSolves`]) and the basic gait's curvature matrix (faer's choice of
//! storage) use it.

use crate::factor::dissection::{dissection_order, pick_candidate, usable};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::perm::Perm;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::Side;

/// Which ordering a Cholesky factor uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CholeskyOrdering {
    /// faer's approximate minimum degree.
    Amd,
    /// A nested dissection over the unknowns' points (see [`crate::factor`]).
    Dissection,
}

/// What a Cholesky factor is used for, which decides how its values are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CholeskyUse {
    /// Any use: faer stores the values by supernodes or column by column (simplicial),
    /// whichever its estimate of the factorization's work favours (supernodes, for the
    /// larger lattices).
    General,
    /// Factored once and solved thousands of times with one right-hand side at a time, as
    /// the simulators' step matrices are: always simplicial. Its solve streams each column
    /// once, without the supernodes' dense blocks, padding and gathers, and was faster on
    /// the step matrices of 6,400 and 25,600 masses (docs/scale.md#simulation); its
    /// factorization is slower, once.
    RepeatedSolves,
}

impl CholeskyUse {
    fn threshold(self) -> SupernodalThreshold {
        match self {
            CholeskyUse::General => SupernodalThreshold::AUTO,
            CholeskyUse::RepeatedSolves => SupernodalThreshold::FORCE_SIMPLICIAL,
        }
    }
}

/// A sparse Cholesky factor `P A P^T = L L^T`: AMD's `P`, unless AMD would fill more than
/// twice the nested dissection over the unknowns' points.
///
/// The factor's indices are 32-bit: a solve streams every entry of `L` with its row index,
/// and 4-byte indices instead of 8 cut that traffic by a quarter (a matrix whose factor
/// would not fit is refused with an error, not truncated).
pub struct OrderedCholesky {
    symbolic: SymbolicCholesky<u32>,
    values: Vec<f64>,
    ordering: CholeskyOrdering,
    entries: usize,
}

/// An ordering of a symmetric matrix and the entries its Cholesky factor would have.
pub(crate) struct Candidate {
    /// Where the permutation came from.
    pub ordering: CholeskyOrdering,
    /// The permutation (`perm.arrays().0[k]` is the unknown eliminated `k`-th).
    pub perm: Perm<usize>,
    /// Entries of the lower Cholesky factor, diagonal included (the exact count of its
    /// symbolic structure; faer's supernodal storage adds the zeros it pads blocks with).
    pub entries: usize,
}

/// AMD and, when the unknowns have points, nested dissection over them, in that order: the
/// orderings a Cholesky factor of the lower triangle of `mat` chooses from.
pub(crate) fn cholesky_candidates(
    mat: &SparseColMat<usize, f64>,
    points: &[[f64; 2]],
) -> Result<Vec<Candidate>, String> {
    let exact = |ordering: SymmetricOrdering<'_, usize>| {
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SIMPLICIAL,
            ..Default::default()
        };
        factorize_symbolic_cholesky(mat.symbolic(), Side::Lower, ordering, params)
            .map_err(|e| format!("sparse Cholesky (symbolic): {e:?}"))
    };
    let amd = exact(SymmetricOrdering::Amd)?;
    let amd_perm = match amd.perm() {
        Some(p) => {
            let (fwd, inv) = p.arrays();
            Perm::new_checked(fwd.into(), inv.into(), mat.nrows())
        }
        None => identity(mat.nrows()),
    };
    let mut out = vec![Candidate { ordering: CholeskyOrdering::Amd, perm: amd_perm, entries: amd.len_val() }];
    if usable(points) {
        let order = dissection_order(&adjacency(mat), points);
        let mut inverse = vec![0; order.len()];
        for (k, &v) in order.iter().enumerate() {
            inverse[v] = k;
        }
        let perm = Perm::new_checked(order.into_boxed_slice(), inverse.into_boxed_slice(), mat.nrows());
        let entries = exact(SymmetricOrdering::Custom(perm.as_ref()))?.len_val();
        out.push(Candidate { ordering: CholeskyOrdering::Dissection, perm, entries });
    }
    Ok(out)
}

/// An index as `u32`, or the error that says the matrix is too large for 32-bit indices.
/// faer's 32-bit structures hold indices up to `i32::MAX` (it asserts that bound), so that
/// is the limit here, refused as an error before faer would panic.
fn narrow(i: usize) -> Result<u32, String> {
    u32::try_from(i)
        .ok()
        .filter(|&k| k <= i32::MAX as u32)
        .ok_or_else(|| format!("sparse Cholesky: index {i} does not fit the factor's 32-bit indices"))
}

/// Every index of `v` as `u32` (see [`narrow`]).
fn narrow_all<C: FromIterator<u32>>(v: &[usize]) -> Result<C, String> {
    v.iter().map(|&i| narrow(i)).collect()
}

/// `mat` with 32-bit indices.
fn narrow_matrix(mat: &SparseColMat<usize, f64>) -> Result<SparseColMat<u32, f64>, String> {
    let m = mat.as_ref();
    let col_nnz = m.col_nnz().map(narrow_all).transpose()?;
    // the rows keep their order, sorted or not; the unsorted check accepts both
    let pattern = SymbolicSparseColMat::new_unsorted_checked(
        m.nrows(),
        m.ncols(),
        narrow_all(m.col_ptr())?,
        col_nnz,
        narrow_all(m.row_idx())?,
    );
    Ok(SparseColMat::new(pattern, m.val().to_vec()))
}

/// `perm` with 32-bit indices.
fn narrow_perm(perm: &Perm<usize>) -> Result<Perm<u32>, String> {
    let (fwd, inv) = perm.arrays();
    Ok(Perm::new_checked(narrow_all(fwd)?, narrow_all(inv)?, fwd.len()))
}

fn identity(n: usize) -> Perm<usize> {
    let id: Box<[usize]> = (0..n).collect();
    Perm::new_checked(id.clone(), id, n)
}

/// The pattern of `mat + mat^T` as adjacency lists (a matrix stored as one triangle still
/// gets both directions of every coupling).
pub(crate) fn adjacency(mat: &SparseColMat<usize, f64>) -> Vec<Vec<usize>> {
    let m = mat.as_ref();
    let mut adjacency = vec![Vec::new(); m.ncols()];
    for c in 0..m.ncols() {
        for &r in m.row_idx_of_col_raw(c) {
            adjacency[c].push(r);
            if r != c {
                adjacency[r].push(c);
            }
        }
    }
    for list in &mut adjacency {
        list.sort_unstable();
        list.dedup();
    }
    adjacency
}

impl OrderedCholesky {
    /// The factor of the lower triangle of `mat`, whose first `points.len()` unknowns sit at
    /// `points` (none: AMD), or `None` when it is not positive definite.
    pub fn new(mat: &SparseColMat<usize, f64>, points: &[[f64; 2]]) -> Result<Option<Self>, String> {
        Self::choosing(mat, points, None, CholeskyUse::General)
    }

    /// [`OrderedCholesky::new`] for the given use (the storage of the values).
    pub fn for_use(
        mat: &SparseColMat<usize, f64>,
        points: &[[f64; 2]],
        storage: CholeskyUse,
    ) -> Result<Option<Self>, String> {
        Self::choosing(mat, points, None, storage)
    }

    /// [`OrderedCholesky::for_use`] with the ordering forced (tests of both paths).
    #[cfg(test)]
    pub(crate) fn with_ordering(
        mat: &SparseColMat<usize, f64>,
        points: &[[f64; 2]],
        ordering: CholeskyOrdering,
        storage: CholeskyUse,
    ) -> Result<Option<Self>, String> {
        Self::choosing(mat, points, Some(ordering), storage)
    }

    fn choosing(
        mat: &SparseColMat<usize, f64>,
        points: &[[f64; 2]],
        forced: Option<CholeskyOrdering>,
        storage: CholeskyUse,
    ) -> Result<Option<Self>, String> {
        let mut candidates = cholesky_candidates(mat, points)?;
        let counted: Vec<_> = candidates.iter().map(|c| (c.ordering, c.entries)).collect();
        let pick = pick_candidate(&counted, forced)?;
        let best = candidates.swap_remove(pick);
        let (ordering, entries) = (best.ordering, best.entries);
        let (mat, perm) = (narrow_matrix(mat)?, narrow_perm(&best.perm)?);
        let symbolic = factorize_symbolic_cholesky(
            mat.symbolic(),
            Side::Lower,
            SymmetricOrdering::Custom(perm.as_ref()),
            CholeskySymbolicParams { supernodal_flop_ratio_threshold: storage.threshold(), ..Default::default() },
        )
        .map_err(|e| format!("sparse Cholesky (symbolic, 32-bit indices): {e:?}"))?;
        let mut values = vec![0.0; symbolic.len_val()];
        let par = faer::get_global_parallelism();
        let scratch = symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default());
        let mut buffer = MemBuffer::try_new(scratch).map_err(|e| format!("sparse Cholesky: {e:?}"))?;
        let factored = symbolic.factorize_numeric_llt(
            &mut values,
            mat.as_ref(),
            Side::Lower,
            Default::default(),
            par,
            MemStack::new(&mut buffer),
            Default::default(),
        );
        Ok(factored.is_ok().then_some(OrderedCholesky { symbolic, values, ordering, entries }))
    }

    /// The ordering kept.
    pub fn ordering(&self) -> CholeskyOrdering {
        self.ordering
    }

    /// Whether the values are stored column by column (simplicial) rather than by supernodes.
    pub fn is_simplicial(&self) -> bool {
        matches!(self.symbolic.raw(), SymbolicCholeskyRaw::Simplicial(_))
    }

    /// Entries of `L` (diagonal included) under the ordering kept: the exact count of its
    /// structure (the supernodal storage adds the zeros it pads blocks with).
    pub fn entries(&self) -> usize {
        self.entries
    }

    /// `b <- A^{-1} b`, every column.
    pub fn solve_in_place(&self, b: faer::MatMut<'_, f64>) {
        let par = faer::get_global_parallelism();
        let scratch = self.symbolic.solve_in_place_scratch::<f64>(b.ncols(), par);
        let mut buffer = MemBuffer::new(scratch);
        LltRef::<u32, f64>::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            faer::Conj::No,
            b,
            par,
            MemStack::new(&mut buffer),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::factor::dissection::keep_minimum_degree;
    use faer::sparse::Triplet;
    use faer::Mat;

    /// An index past 32 bits is refused with a message naming it, not wrapped; the
    /// permutation and the matrix keep every index and value when narrowed.
    #[test]
    fn narrowing_to_32_bit_indices_refuses_what_does_not_fit_and_keeps_the_rest() {
        for too_big in [i32::MAX as usize + 1, u32::MAX as usize + 1] {
            let message = narrow(too_big).expect_err("does not fit");
            assert!(message.contains(&too_big.to_string()) && message.contains("32-bit"), "{message}");
        }
        assert_eq!(narrow(i32::MAX as usize), Ok(i32::MAX as u32));
        let (mat, _) = grid_matrix(5);
        let narrowed = narrow_matrix(&mat).expect("fits");
        let (a, b) = (mat.as_ref(), narrowed.as_ref());
        assert_eq!(a.col_ptr().iter().map(|&p| p as u32).collect::<Vec<_>>(), b.col_ptr());
        assert_eq!(a.row_idx().iter().map(|&r| r as u32).collect::<Vec<_>>(), b.row_idx());
        assert_eq!(a.val(), b.val());
        // a rotation, which is not its own inverse: the forward and inverse arrays differ
        let forward: Box<[usize]> = (0..25).map(|i| (i + 3) % 25).collect();
        let inverse: Box<[usize]> = (0..25).map(|i| (i + 22) % 25).collect();
        let perm = narrow_perm(&Perm::new_checked(forward.clone(), inverse.clone(), 25)).expect("fits");
        let widen = |a: &[u32]| a.iter().map(|&i| i as usize).collect::<Box<[usize]>>();
        assert_eq!(widen(perm.arrays().0), forward);
        assert_eq!(widen(perm.arrays().1), inverse);
    }

    /// A symmetric positive definite matrix on [`crate::factor::test_grid`], with its points.
    fn grid_matrix(side: usize) -> (SparseColMat<usize, f64>, Vec<[f64; 2]>) {
        let n = side * side;
        let (couplings, points) = crate::factor::test_grid(side);
        let mut triplets: Vec<_> = (0..n).map(|v| Triplet::new(v, v, 9.0 + 0.01 * v as f64)).collect();
        for (v, u) in couplings {
            let w = -0.3 - 0.05 * ((v * 7 + u * 3) % 5) as f64;
            triplets.push(Triplet::new(v, u, w));
            triplets.push(Triplet::new(u, v, w));
        }
        (SparseColMat::try_new_from_triplets(n, n, &triplets).expect("matrix"), points)
    }

    /// Both orderings factor and solve to rounding against the dense product, and the one
    /// kept by default is the rule's.
    #[test]
    fn both_orderings_solve_and_the_rule_picks() {
        for side in [6, 40, 100] {
            let (a, points) = grid_matrix(side);
            let n = a.nrows();
            let b = Mat::<f64>::from_fn(n, 2, |i, j| ((i + 3 * j) as f64 * 0.37).sin());
            for ordering in [CholeskyOrdering::Amd, CholeskyOrdering::Dissection] {
                for storage in [CholeskyUse::General, CholeskyUse::RepeatedSolves] {
                    let llt = OrderedCholesky::with_ordering(&a, &points, ordering, storage)
                        .expect("analysis")
                        .expect("definite");
                    assert_eq!(llt.ordering(), ordering);
                    // the 100 x 100 grid is large enough for faer to choose supernodes, so
                    // both storages are solved here
                    let simplicial = storage == CholeskyUse::RepeatedSolves || side < 100;
                    assert_eq!(llt.is_simplicial(), simplicial, "{side} x {side}, {storage:?}");
                    let mut x = b.clone();
                    llt.solve_in_place(x.as_mut());
                    let err = (&a * &x - &b).norm_l2() / b.norm_l2();
                    assert!(err < 1e-12, "{side} x {side}, {ordering:?}, {storage:?}: residual {err}");
                }
            }
            let candidates = cholesky_candidates(&a, &points).expect("counts");
            let expected = if keep_minimum_degree(candidates[0].entries, candidates[1].entries) {
                CholeskyOrdering::Amd
            } else {
                CholeskyOrdering::Dissection
            };
            let kept = OrderedCholesky::new(&a, &points).expect("analysis").expect("definite");
            assert_eq!(kept.ordering(), expected);
            let by = |o: CholeskyOrdering| candidates.iter().find(|c| c.ordering == o).expect("candidate").entries;
            assert_eq!(kept.entries(), by(expected));
        }
    }

    /// A matrix stored as its lower triangle gets the same dissection as the full one.
    #[test]
    fn one_triangle_gives_the_whole_pattern() {
        let (a, _) = grid_matrix(5);
        let lower: Vec<Triplet<usize, usize, f64>> =
            a.triplet_iter().filter(|t| t.row >= t.col).map(|t| Triplet::new(t.row, t.col, *t.val)).collect();
        let lower = SparseColMat::try_new_from_triplets(25, 25, &lower).expect("matrix");
        assert_eq!(adjacency(&lower), adjacency(&a));
    }
}
