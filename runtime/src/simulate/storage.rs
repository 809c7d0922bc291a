//! Counts, not times: the entries of the step matrix's Cholesky factor grow at most like
//! `n log n` (docs/scale.md#storage).
//!
//! The argument, checked here piece by piece on the paper's triangular lattice from 400 to
//! 102,400 masses:
//! 1. the factor the simulators keep has at most twice the entries of the
//!    nested-dissection candidate (AMD is kept unless it would fill more);
//! 2. under nested dissection, a separator's column holds only the separator and the
//!    domain's boundary, so the entries are at most `sum_D |S_D| (|S_D| + |N_D|)`;
//! 3. each separator is a strip `r` lattice columns wide across its region (`r`: the reach
//!    of the couplings), and each boundary lies in a band `2 r` wide around the region, so
//!    a region of sides `a >= b >= 1` (lattice units) contributes at most
//!    `r (b + 1) (r (b + 1) + 4 r (a + b + 2) + 4 r^2)`, which is `O(r^2 a b)`;
//! 4. the regions of one depth tile the bounding box, which holds a fixed multiple of `n`
//!    lattice points for a planform of fixed shape, so each depth adds `O(r^2 n)` and there
//!    are `O(log n)` depths.

use super::full::step_triplets;
use crate::factor::cholesky::{adjacency, cholesky_candidates, CholeskyOrdering, OrderedCholesky};
use crate::factor::dissection::dissect;
use crate::factor::dissection::keep_minimum_degree;
use crate::nonlinear::NonlinearModel;
use faer::sparse::{SparseColMat, Triplet};
use wing_testkit::lattice::{lattice_geometry, LatticeSpec};

#[test]
fn step_matrix_factor_entries_are_certified_n_log_n() {
    for level in 0..5 {
        let d = 0.01 / f64::from(1 << level);
        let nl = NonlinearModel::new(&lattice_geometry(&LatticeSpec::paper_triangle(d)));
        let n = nl.n_q();
        let triplets: Vec<_> = step_triplets(&nl, 0.005).iter().map(|&(r, c, v)| Triplet::new(r, c, v)).collect();
        let mat = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets).expect("pattern");
        let points = nl.plane_points();
        let adjacency = adjacency(&mat);
        let candidates = cholesky_candidates(&mat, &points).expect("symbolic");
        let dissection = dissect(&adjacency, &points);
        let masses = nl.n_masses();

        // 1. the kept factor (the first candidate unless it fills more than twice the
        //    dissection) fills at most twice the dissection; its ordering and entries do
        //    not depend on the storage, so faer's own choice of storage stands in for the
        //    simulators' column-by-column one here
        let by_dissection = candidates.iter().find(|c| c.ordering == CholeskyOrdering::Dissection).expect("candidate");
        let kept = OrderedCholesky::new(&mat, &points).expect("analysis").expect("definite");
        let expected = if keep_minimum_degree(candidates[0].entries, by_dissection.entries) {
            CholeskyOrdering::Amd
        } else {
            CholeskyOrdering::Dissection
        };
        assert_eq!(kept.ordering(), expected, "{masses} masses");
        assert!(kept.entries() <= 2 * by_dissection.entries);
        // 2. the dissection's fill is under its certified bound
        let bound = dissection.fill_bound();
        assert!(by_dissection.entries <= bound, "{masses} masses: {} > {bound}", by_dissection.entries);
        // 3. and 4. thin separators and boundaries, O(log n) depths
        let r = dissection.assert_lattice_geometry(&adjacency, &points, d);
        assert_eq!(r, 2.0, "the bending stencils reach two masses");
        let depths = dissection.fill_bound_by_depth().len();
        let per = |e: usize| e as f64 / (masses as f64 * (masses as f64).log2());
        println!(
            "{masses} masses: entries {} ({:.2} n log2 n, {:?}), dissection {} ({:.2}), bound {bound} ({:.2}), {depths} depths",
            kept.entries(),
            per(kept.entries()),
            kept.ordering(),
            by_dissection.entries,
            per(by_dissection.entries),
            per(bound)
        );
    }
}
