//! Reduced-order models: the projection is `V^T M V` of the dense full matrices, the reduced
//! gaits converge to the full ones as R grows (and equal them with the full basis), mirror
//! classes are preserved, and bad sizes are errors.

use faer::Mat;
use wing_runtime::gait::{solve_at, Branch, Cost, GaitSystem, Method};
use wing_runtime::modes::ModeClass;
use wing_runtime::reduce::{accuracy_at, BasisKind, ReduceError, ReducedModel};
use wing_runtime::BilinearModel;

fn model(name: &str) -> BilinearModel {
    wing_models::bilinear(name).expect("a paper model")
}

fn dense(n: usize, rm: &[f64]) -> Mat<f64> {
    Mat::from_fn(n, n, |i, j| rm[i * n + j])
}

fn max_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
    let mut m: f64 = 0.0;
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            m = m.max((a[(i, j)] - b[(i, j)]).abs());
        }
    }
    m
}

fn max_abs(a: &Mat<f64>) -> f64 {
    max_diff(a, &Mat::zeros(a.nrows(), a.ncols()))
}

fn krylov(extra: usize) -> BasisKind {
    BasisKind::Krylov { extra, omegas: vec![4.0, 12.0, 40.0] }
}

fn gait(extra: usize, omegas: &[f64]) -> BasisKind {
    BasisKind::Gait { extra, omegas: omegas.to_vec() }
}

/// Every projected matrix equals `V^T M V` of the model's structured matrix multiplied out
/// independently here (`E^T C E` via `ComMatrix::to_dense`), for modal and enriched bases.
#[test]
fn reduced_matrices_are_projections_of_the_dense_ones() {
    let m = model("high_aspect_single");
    let sys = GaitSystem::new(&m).expect("system");
    let n = m.n_theta();
    for kind in [BasisKind::Modal, BasisKind::Static { extra: 3 }, krylov(5), gait(4, &[5.0])] {
        let red = ReducedModel::new(&m, &sys, 12, &kind).expect("reduced");
        let v = &red.basis.vectors;
        assert_eq!((v.nrows(), v.ncols()), (n, 12));
        let p = &m.parts;
        let lambda = dense(n, &m.dense(&m.lambda));
        let q = dense(n, &m.dense(&m.q_y));
        let q_sym = Mat::from_fn(n, n, |i, j| 0.5 * (q[(i, j)] + q[(j, i)]));
        let b = Mat::from_fn(n, m.n_inputs(), |i, j| p.b.get(i, j));
        let cases = [
            ("J0", &red.matrices.j0, dense(n, &m.dense(&p.j0))),
            ("K", &red.matrices.k, dense(n, &m.dense(&p.k))),
            ("D", &red.matrices.d, dense(n, &m.dense(&p.d))),
            ("Lambda", &red.matrices.lambda, lambda),
            ("Q_y", &red.matrices.q_y, q_sym),
        ];
        for (name, got, full) in cases {
            let want = v.transpose() * &full * v;
            let err = max_diff(got, &want);
            assert!(err <= 1e-12 * max_abs(&want).max(1e-300), "{name}: {err}");
        }
        let want_b = v.transpose() * &b;
        assert!(max_diff(&red.matrices.b, &want_b) <= 1e-12 * max_abs(&want_b));
        // the reduced gait system reads exactly these matrices
        assert_eq!(max_diff(&red.system.dense.as_ref().expect("reduced systems are dense").k, &red.matrices.k), 0.0);
        // J0-orthonormal basis
        assert!(max_diff(&red.matrices.j0, &Mat::identity(12, 12)) < 1e-10);
        assert_eq!(red.basis.n_modes, 12 - kind.extra());
        let gv: Vec<f64> = (0..12).map(|j| (0..n).map(|i| v[(i, j)] * m.g[i]).sum()).collect();
        for (a, b) in gv.iter().zip(&red.matrices.g) {
            assert!((a - b).abs() <= 1e-12 * (1.0 + a.abs()));
        }
    }
}

fn gamma_best(sys: &GaitSystem, w: f64) -> f64 {
    let branches: &[Branch] =
        if sys.symmetry.is_some() { &[Branch::Symmetric, Branch::Antisymmetric] } else { &[Branch::Full] };
    branches
        .iter()
        .filter_map(|&b| solve_at(sys, w, &Cost::effort(), b, Method::Dense).expect("solves").gamma)
        .fold(f64::INFINITY, f64::min)
}

/// With every mode the reduced model is the full one in other coordinates: same gamma.
#[test]
fn full_basis_reproduces_gamma() {
    for name in ["high_aspect_single", "triangular"] {
        let m = model(name);
        let sys = GaitSystem::new(&m).expect("system");
        let red = ReducedModel::new(&m, &sys, m.n_theta(), &BasisKind::Modal).expect("reduced");
        for w in [4.0, 39.88] {
            let g = gamma_best(&sys, w);
            let gr = gamma_best(&red.system, w);
            assert!((gr / g - 1.0).abs() < 1e-8, "{name} w = {w}: {gr} vs {g}");
        }
        // the lifted reduced shape is the full one
        let pr = solve_at(&red.system, 8.0, &Cost::effort(), Branch::Full, Method::Dense).expect("reduced");
        let pf = solve_at(&sys, 8.0, &Cost::effort(), Branch::Full, Method::Dense).expect("full");
        let lifted = red.lift_point(&pr);
        // same up to a unit phase factor
        let r = pf.theta.iter().zip(&lifted.theta).map(|(a, b)| a * b.conj()).sum::<faer::c64>();
        let phase = r / r.norm();
        let err = pf.theta.iter().zip(&lifted.theta).map(|(a, b)| (a - b * phase).norm()).fold(0.0, f64::max);
        let scale = pf.theta.iter().map(|a| a.norm()).fold(0.0, f64::max);
        assert!(err < 1e-6 * scale, "{name}: lifted shape differs by {err} (scale {scale})");
    }
}

/// On the triangular model the error shrinks as R grows, and the gait-shape basis is within
/// 0.5 % at w = 4, 8 and the global optimum with R = 24, where modal truncation is not
/// (and the full model under the reduced input swims within 1 % of v_y).
#[test]
fn gamma_converges_as_r_grows() {
    let m = model("triangular");
    let sys = GaitSystem::new(&m).expect("system");
    let omegas = [4.0, 8.0, 39.88];
    let worst = |kind: &BasisKind, r: usize| -> f64 {
        let red = ReducedModel::new(&m, &sys, r, kind).expect("reduced");
        let pts = accuracy_at(&sys, &red, &omegas).expect("accuracy");
        pts.iter().map(|p| p.rel_error.expect("feasible").abs()).fold(0.0, f64::max)
    };
    let modal: Vec<f64> = [8, 32, 96].iter().map(|&r| worst(&BasisKind::Modal, r)).collect();
    // R = 8, 32, 96: the worst error shrinks (slowly at w = 8: about 0.2 % at R = 96)
    assert!(modal[1] < modal[0] && modal[2] < modal[1], "modal errors {modal:?}");
    assert!(modal[2] < 5e-3, "modal errors {modal:?}");
    assert!(worst(&BasisKind::Modal, 24) > 5e-3, "modal R = 24 is above 0.5 %");
    let red = ReducedModel::new(&m, &sys, 24, &gait(14, &omegas)).expect("reduced");
    for p in accuracy_at(&sys, &red, &omegas).expect("accuracy") {
        let e = p.rel_error.expect("feasible");
        assert!(e.abs() < 5e-3, "gait basis R = 24, w = {}: {e}", p.omega);
        let v = p.speed_error.expect("speed");
        assert!(v.abs() < 1e-2, "speed error at w = {}: {v}", p.omega);
    }
}

/// Every basis vector of a mirror-symmetric model is symmetric or antisymmetric (1e-12).
#[test]
fn mirror_classes_are_preserved() {
    let m = model("triangular");
    let sys = GaitSystem::new(&m).expect("system");
    let mirror = m.parts.geometry.mirror_map().expect("mirror-symmetric");
    let nm = m.n_masses();
    for kind in [BasisKind::Modal, BasisKind::Static { extra: 8 }, krylov(12), gait(14, &[4.0, 39.88])] {
        let red = ReducedModel::new(&m, &sys, 24, &kind).expect("reduced");
        let v = &red.basis.vectors;
        let mut seen = [false; 2];
        for j in 0..red.r() {
            let col: Vec<f64> = (0..v.nrows()).map(|i| v[(i, j)]).collect();
            let scale = col.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            let (sign, angles_zero): (f64, &[usize]) = match red.basis.classes[j].expect("classified") {
                ModeClass::Symmetric => (1.0, &[nm, nm + 1]),
                ModeClass::Antisymmetric => (-1.0, &[nm + 2]),
            };
            seen[(sign < 0.0) as usize] = true;
            let defect = (0..nm).map(|i| (col[i] - sign * col[mirror[i]]).abs()).fold(0.0, f64::max);
            let angles = angles_zero.iter().map(|&i| col[i].abs()).fold(0.0, f64::max);
            assert!(defect <= 1e-12 * scale && angles <= 1e-12 * scale, "vector {j}: {defect}, {angles}");
        }
        assert!(seen[0] && seen[1], "both classes present");
    }
    // a basis whose labels contradict its vectors is refused
    let mut basis = ReducedModel::new(&m, &sys, 8, &BasisKind::Modal).expect("reduced").basis;
    basis.classes[5] = match basis.classes[5] {
        Some(ModeClass::Symmetric) => Some(ModeClass::Antisymmetric),
        _ => Some(ModeClass::Symmetric),
    };
    let e = ReducedModel::from_basis(&m, &sys, basis).expect_err("wrong class");
    assert!(matches!(e, ReduceError::BadBasis(_)), "{e}");
}

/// `R = 0`, `R > n_theta` and an enrichment that fills the basis are clear errors.
#[test]
fn bad_sizes_are_errors() {
    let m = model("high_aspect_single");
    let sys = GaitSystem::new(&m).expect("system");
    let n = m.n_theta();
    for r in [0, n + 1] {
        let e = ReducedModel::new(&m, &sys, r, &BasisKind::Modal).expect_err("bad size");
        assert_eq!(e, ReduceError::BadSize { r, n_theta: n });
        assert!(e.to_string().contains(&format!("between 1 and the number of coordinates {n}")), "{e}");
    }
    let e = ReducedModel::new(&m, &sys, 4, &krylov(4)).expect_err("no room for modes");
    assert!(matches!(e, ReduceError::Invalid(_)), "{e}");
    let e = ReducedModel::new(&m, &sys, 6, &BasisKind::Krylov { extra: 2, omegas: vec![] }).expect_err("no omegas");
    assert!(e.to_string().contains("frequency"), "{e}");
    let e = ReducedModel::new(&m, &sys, 6, &gait(2, &[])).expect_err("no omegas");
    assert!(e.to_string().contains("frequency"), "{e}");
}
