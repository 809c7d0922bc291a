//! The solvers above the dense limit (docs/scale.md): the triangular model at a quarter of
//! the paper's spacing (6,400 masses, 6,403 coordinates, past `MAX_DENSE_THETA = 4096`) has
//! no dense matrices; Theorem 1, the basic gait and the natural modes run on the sparse path,
//! and what needs the dense matrices says so. The sparse paths equal the dense ones on the paper models and
//! on random models in the runtime's unit tests (`gait::tests`, `modes::tests`).

use wing_report::load::{compile_text, override_params, prepare, read_source};
use wing_runtime::gait::system::MAX_DENSE_THETA;
use wing_runtime::gait::{basic_gait, basic_result, optimal_gait, BranchChoice, Cost, GaitError, GaitSystem, Method};
use wing_runtime::modes::{natural_modes, ModeClass};
use wing_runtime::BilinearModel;

/// The paper's triangular model at lattice spacing `d` (paper: 0.01 m).
fn triangular_at(d: f64) -> BilinearModel {
    let (_, text) = read_source("triangular").expect("built-in model");
    let text = override_params(&text, &[("d".into(), d)]).expect("override");
    let loaded = compile_text("triangular.wing".into(), &text).unwrap_or_else(|_| panic!("compiles at d = {d}"));
    prepare(loaded, &[]).expect("evaluates").bilinear
}

#[test]
fn theorem1_solves_a_model_above_the_dense_limit() {
    let model = triangular_at(0.0025);
    assert_eq!(model.n_masses(), 6400);
    assert!(model.n_theta() > MAX_DENSE_THETA);
    let sys = GaitSystem::new(&model).expect("gait system");
    assert!(sys.dense.is_none(), "no dense copies above the limit");
    assert!(sys.symmetry.as_ref().is_some_and(|s| s.dense.is_none()));
    assert!(sys.symmetry_defect().expect("mirror-symmetric") < 1e-12);
    let g = optimal_gait(&sys, 4.0, &Cost::effort(), BranchChoice::Both, Method::Auto).expect("Theorem 1");
    let gamma = g.gamma.expect("feasible at w = 4");
    let checks = g.checks.as_ref().expect("checks");
    assert!((checks.z_y_z - 1.0).abs() < 1e-9, "z^H Y z = {}", checks.z_y_z);
    assert!((checks.cost / gamma - 1.0).abs() < 1e-9);
    assert!(checks.eigen_residual < 1e-8, "eigen residual {}", checks.eigen_residual);
    // the averaged speed equation, evaluated afresh from the structured thrust form
    assert!((checks.speed / sys.v_y - 1.0).abs() < 1e-9, "speed {}", checks.speed);
    // the full input space (one Lanczos run on all inputs) finds the better branch's value
    let b = g.branches.as_ref().expect("branches");
    let best = b.gamma_sym.expect("sym").min(b.gamma_anti.expect("anti"));
    assert!((b.gamma_full.expect("full") / best - 1.0).abs() < 1e-8, "{b:?}");
}

#[test]
fn natural_modes_of_a_model_above_the_dense_limit() {
    let model = triangular_at(0.0025);
    let r = natural_modes(&model).expect("modes");
    assert_eq!(r.lowest_only, Some(12));
    assert_eq!((r.rigid_expected, r.rigid_detected), (3, 3));
    assert_eq!(r.elastic().count(), 12);
    let mu = &model.parts.mu;
    let k_scale = model.parts.k.core.iter().fold(0.0f64, |a, (_, _, v)| a.max(v.abs()));
    for m in &r.modes {
        let (kx, jx) = (model.parts.k.mul_vec(mu, &m.shape), model.parts.j0.mul_vec(mu, &m.shape));
        let res = kx.iter().zip(&jx).map(|(a, b)| (a - m.omega_squared * b).abs()).fold(0.0, f64::max);
        let xmax = m.shape.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!(res < 1e-9 * k_scale * xmax, "mode {}: residual {res:e}", m.index);
        let fs = m.symmetric_fraction.expect("classified");
        match m.class.expect("mirror class") {
            ModeClass::Symmetric => assert!((fs - 1.0).abs() < 1e-9),
            ModeClass::Antisymmetric => assert!(fs < 1e-9),
        }
    }
    let w: Vec<f64> = r.elastic().map(|m| m.omega).collect();
    assert!(w.windows(2).all(|p| p[0] <= p[1]) && w[0] > 0.0, "{w:?}");
}

#[test]
fn the_basic_gait_of_a_model_above_the_dense_limit() {
    let model = triangular_at(0.0025);
    let sys = GaitSystem::new(&model).expect("gait system");
    let basic = basic_gait(&sys).expect("sparse basic gait");
    assert!(basic.lambda_o > 0.0 && basic.eigen_residual < 1e-8, "{basic:?}");
    let r = basic_result(&sys, &basic, Some(12.0));
    let info = r.basic.as_ref().expect("basic info");
    assert!(info.scale.is_some(), "w = 12 is above the minimum frequency {}", basic.min_omega);
    assert!((info.speed.expect("speed") / sys.v_y - 1.0).abs() < 1e-8, "{:?}", info.speed);
    // a pure mirror class
    let fr = r.theta.symmetric_fraction.expect("fraction");
    assert!(!(1e-12..=1.0 - 1e-12).contains(&fr), "{fr}");
}

#[test]
fn what_needs_the_dense_matrices_says_so() {
    let model = triangular_at(0.0025);
    let sys = GaitSystem::new(&model).expect("gait system");
    let needs_dense = |e: GaitError, what: &str| {
        let text = e.to_string();
        assert!(matches!(e, GaitError::NeedsDense { n_theta: 6403, .. }), "{e:?}");
        assert!(text.contains(what) && text.contains("4096") && text.contains("6403"), "{text}");
    };
    let curvature = Cost { effort: 1.0, curvature: 1.0, power: 0.0 };
    let Err(e) = optimal_gait(&sys, 4.0, &curvature, BranchChoice::Both, Method::Auto) else {
        panic!("the curvature cost was not refused")
    };
    needs_dense(e, "the dense Theorem-1 solve");
    let Err(e) = sys.clone().dense_only() else { panic!("dense-only was not refused") };
    needs_dense(e, "dense-only");
    // the export's NPY arrays are dense: refused with the limit and the size, not allocated
    let Err(e) = wing_report::export::export_arrays(&model) else { panic!("the export was not refused") };
    let text = e.to_string();
    assert!(matches!(e, wing_report::ReportError::Failed(_)), "{e:?}");
    assert!(text.contains("dense arrays") && text.contains("4096") && text.contains("6403"), "{text}");
}
