//! Structural properties of the derived bilinear model (docs/model.md#the-bilinear-model).

use nalgebra::DMatrix;
use wing_testkit::checked::{model, ModelSpec};

fn dense(bil: &wing_model::BilinearModel, m: &wing_model::sparse::ComMatrix) -> DMatrix<f64> {
    let n = bil.n_theta();
    DMatrix::from_row_slice(n, n, &bil.dense(m))
}

fn min_eig_relative(m: &DMatrix<f64>) -> f64 {
    let e = m.clone().symmetric_eigen().eigenvalues;
    let max = e.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    e.iter().fold(f64::INFINITY, |a, &x| a.min(x)) / max
}

#[test]
fn paper_triangular_matrices_have_the_right_definiteness() {
    let bil = wing_compiler::build_bilinear(&model(&ModelSpec::triangular(0.05))).unwrap();
    let j0 = dense(&bil, &bil.parts.j0);
    assert!(j0.clone().cholesky().is_some(), "J0 must be positive definite");
    assert!(min_eig_relative(&dense(&bil, &bil.parts.d)) > -1e-12, "D must be PSD");
    assert!(min_eig_relative(&dense(&bil, &bil.parts.k)) > -1e-12, "K must be PSD");
    let q = dense(&bil, &bil.q_y);
    assert!((q.clone() - q.transpose()).amax() <= 1e-14 * q.amax());
}

#[test]
fn mirror_symmetric_models_have_no_side_force() {
    let bil = wing_compiler::build_bilinear(&model(&ModelSpec::triangular(0.05))).unwrap();
    let scale = bil.dense(&bil.parts.d).iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let l0 = bil.l0_ey.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let g = bil.g.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    assert!(l0 <= 1e-13 * scale, "L(0) e_y = {l0:e}");
    assert!(g <= 1e-13 * scale / 0.01, "g = {g:e}");
}

#[test]
fn single_wing_has_diagonal_inertia_and_normal_damping() {
    let mut s = ModelSpec::rectangle(4, 5);
    s.two_wings = false;
    s.rotation_free = false;
    s.free_axes = [false, true, false];
    let bil = wing_compiler::build_bilinear(&model(&s)).unwrap();
    let n = bil.n_theta();
    let j0 = dense(&bil, &bil.parts.j0);
    let d = dense(&bil, &bil.parts.d);
    assert_eq!(j0, DMatrix::from_diagonal_element(n, n, s.mass));
    assert!((d - DMatrix::from_diagonal_element(n, n, s.c_n)).amax() < 1e-15);
    assert!(bil.l0_ey.iter().all(|x| x.abs() < 1e-15));
}

#[test]
fn tunable_parameters_change_matrices_as_rederiving_does() {
    let mut spec = ModelSpec::triangular(0.05);
    spec.tunable_k = true;
    let symbolic = wing_compiler::compile(&model(&spec)).unwrap();
    let at = symbolic.evaluate(&[0.37]).unwrap();
    let mut fixed = ModelSpec::triangular(0.37);
    fixed.tunable_k = false;
    let direct = wing_compiler::build_bilinear(&model(&fixed)).unwrap();
    assert_eq!(at.parts.k.core.row_idx, direct.parts.k.core.row_idx);
    for (a, b) in at.parts.k.core.values.iter().zip(&direct.parts.k.core.values) {
        assert!((a - b).abs() <= 1e-14 * b.abs().max(1e-300), "{a} vs {b}");
    }
    assert_eq!(at.parts.j0, direct.parts.j0);
    assert_eq!(at.parts.d, direct.parts.d);
}

#[test]
fn stored_entries_grow_linearly_under_refinement() {
    let mut ratios = Vec::new();
    for refine in [1.0, 2.0, 4.0] {
        let mut s = ModelSpec::triangular(0.05);
        s.spacing = 0.01 / refine;
        let bil = wing_compiler::build_bilinear(&model(&s)).unwrap();
        ratios.push(bil.stored_entries() as f64 / bil.n_masses() as f64);
    }
    let (lo, hi) = ratios.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &r| (l.min(r), h.max(r)));
    assert!(hi / lo < 1.2, "entries per mass {ratios:?} must stay bounded");
    assert!(hi < 200.0, "entries per mass {ratios:?}");
}

#[test]
fn paper_lattice_counts() {
    let tri = wing_compiler::compile(&model(&ModelSpec::triangular(0.05))).unwrap();
    assert_eq!(tri.lattice.wing_ranges, vec![(0, 200), (200, 200)]);
    assert_eq!(tri.lattice.n_spanwise_joints(), 400);
    assert_eq!(tri.lattice.n_actuators(), 400);
    let hi = wing_compiler::compile(&model(&ModelSpec::rectangle(14, 14))).unwrap();
    assert_eq!(hi.lattice.wing_ranges[0].1, 196);
    let lo = wing_compiler::compile(&model(&ModelSpec::rectangle(8, 26))).unwrap();
    assert_eq!(lo.lattice.wing_ranges[0].1, 208);
    // chordwise joints: every mass with both chordwise neighbours
    assert_eq!(lo.lattice.n_chordwise_joints(), 2 * 8 * 24);
}
