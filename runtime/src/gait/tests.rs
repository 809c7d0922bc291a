//! Tests of the gait solvers on small synthetic bilinear models from the test kit
//! ([`wing_testkit::synthetic`]): random but valid, on a real lattice geometry, optionally
//! mirror-symmetric.

use super::linalg::{cdot, pseudo_random_vector};
use super::*;
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use wing_testkit::{synthetic, Rng, Synth};

fn mv(a: &Mat<c64>, x: &[c64]) -> Vec<c64> {
    (0..a.nrows()).map(|i| (0..a.ncols()).map(|j| a[(i, j)] * x[j]).sum()).collect()
}

/// `Y(w)` formed independently of the solver: dense LU solve for P, explicit products.
fn reference_y(sys: &GaitSystem, w: f64) -> (Mat<c64>, Mat<c64>) {
    let a = sys.dynamic_matrix(w).expect("dense");
    let p = a.full_piv_lu().solve(sys.b_complex().expect("dense"));
    let h = sys.thrust_matrix(w).expect("dense");
    let y = p.adjoint() * &h * &p;
    let s = 1.0 / (2.0 * sys.a_y * sys.v_y);
    (Mat::from_fn(y.nrows(), y.ncols(), |i, j| y[(i, j)] * s), p)
}

fn quad(a: &Mat<c64>, z: &[c64]) -> f64 {
    cdot(z, &mv(a, z)).re
}

#[test]
fn theorem1_normalization_cost_and_speed() {
    for rotation_free in [true, false] {
        let model = synthetic(Synth { rotation_free, seed: 3, ..Default::default() });
        let sys = GaitSystem::new(&model).expect("system");
        for &w in &[0.7, 2.0, 9.0] {
            let (y, _) = reference_y(&sys, w);
            for method in [Method::Dense, Method::Lanczos] {
                let p = solve_at(&sys, w, &Cost::effort(), Branch::Full, method).expect("solves");
                let gamma = p.gamma.expect("feasible");
                let zyz = quad(&y, &p.z);
                let uu = 0.5 * cdot(&p.z, &p.z).re;
                assert!((zyz - 1.0).abs() < 1e-10, "z^H Y z = {zyz}");
                assert!((uu - gamma).abs() < 1e-10 * gamma, "mean u^T u {uu} vs gamma {gamma}");
                assert!(p.eigen_residual < 1e-8, "eigen residual {}", p.eigen_residual);
                assert_eq!(p.lanczos, method == Method::Lanczos);
                // the averaged rectifier equation gives exactly v_y
                let v = steady_speed(&sys, w, &p.theta);
                assert!((v - sys.v_y).abs() < 1e-9 * sys.v_y, "speed {v}");
            }
        }
    }
}

#[test]
fn sparse_bordered_factorization_matches_dense() {
    for rotation_free in [true, false] {
        let model = synthetic(Synth { rotation_free, seed: 91, ..Default::default() });
        let sys = GaitSystem::new(&model).expect("system");
        assert!(sys.sparse.is_some(), "the sparse path is available");
        let dense = sys.clone().dense_only().expect("dense");
        let mut rng = Rng::new(3);
        let z: Vec<c64> = (0..sys.n_inputs).map(|_| rng.complex()).collect();
        for &w in &[0.5, 3.0, 11.0] {
            let mut fs = Factored::new(&sys, w).expect("sparse");
            let mut fd = Factored::new(&dense, w).expect("dense");
            assert!(fs.is_sparse() && !fd.is_sparse());
            let (ts, td) = (fs.response(&sys, &z), fd.response(&dense, &z));
            let scale = td.iter().map(|x| x.norm()).fold(0.0, f64::max);
            assert!(ts.iter().zip(&td).all(|(a, b)| (a - b).norm() < 1e-10 * scale));
            let mut ys = vec![c64::new(0.0, 0.0); sys.n_inputs];
            let mut yd = ys.clone();
            fs.apply_y(&sys, &z, &mut ys);
            fd.apply_y(&dense, &z, &mut yd);
            let scale = yd.iter().map(|x| x.norm()).fold(0.0, f64::max);
            assert!(ys.iter().zip(&yd).all(|(a, b)| (a - b).norm() < 1e-9 * scale));
            let (ps, pd) = (fs.p(&sys).clone(), fd.p(&dense).clone());
            assert!((&ps - &pd).norm_max() < 1e-10 * pd.norm_max());
            let gs = solve_at(&sys, w, &Cost::effort(), Branch::Full, Method::Lanczos).expect("s").gamma;
            let gd = solve_at(&dense, w, &Cost::effort(), Branch::Full, Method::Dense).expect("d").gamma;
            assert!((gs.expect("feasible") - gd.expect("feasible")).abs() < 1e-9 * gd.expect("feasible"));
        }
    }
}

#[test]
fn dense_and_lanczos_agree() {
    let model = synthetic(Synth { seed: 11, rows: 4, span: 4, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    for &w in &[0.3, 1.5, 4.0, 20.0] {
        for branch in [Branch::Full, Branch::Symmetric, Branch::Antisymmetric] {
            let a = solve_at(&sys, w, &Cost::effort(), branch, Method::Dense).expect("dense");
            let b = solve_at(&sys, w, &Cost::effort(), branch, Method::Lanczos).expect("lanczos");
            match (a.gamma, b.gamma) {
                (Some(x), Some(y)) => assert!((x - y).abs() < 1e-9 * x, "w={w} {branch}: {x} vs {y}"),
                (None, None) => {}
                other => panic!("feasibility differs at w={w}: {other:?}"),
            }
        }
    }
}

#[test]
fn no_random_input_beats_gamma() {
    let model = synthetic(Synth { seed: 5, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    let w = 3.0;
    let p = solve_at(&sys, w, &Cost::effort(), Branch::Full, Method::Lanczos).expect("solves");
    let gamma = p.gamma.expect("feasible");
    let (y, _) = reference_y(&sys, w);
    let mut rng = Rng::new(77);
    let l = sys.n_inputs;
    let mut tried = 0;
    let mut best = f64::INFINITY;
    let mut k = 0;
    while tried < 1500 {
        k += 1;
        // half fully random, half perturbations of the optimum of decreasing size
        let z: Vec<c64> = if k % 2 == 0 {
            (0..l).map(|_| rng.complex()).collect()
        } else {
            let eps = 10f64.powi(-(k % 7));
            p.z.iter().map(|zi| zi + rng.complex() * eps).collect()
        };
        let q = quad(&y, &z);
        if q <= 0.0 {
            continue;
        }
        // scale to satisfy the averaged velocity constraint z^H Y z = 1
        let s = 1.0 / q.sqrt();
        let cost = 0.5 * cdot(&z, &z).re * s * s;
        best = best.min(cost);
        tried += 1;
        assert!(cost >= gamma * (1.0 - 1e-10), "random input cost {cost} < gamma {gamma}");
    }
    assert!(best < gamma * 1.001, "perturbations near the optimum should come close: {best} vs {gamma}");
}

#[test]
fn local_optimizer_never_finds_lower() {
    let model = synthetic(Synth { seed: 8, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    let w = 5.0;
    let gamma =
        solve_at(&sys, w, &Cost::effort(), Branch::Full, Method::Lanczos).expect("solves").gamma.expect("feasible");
    let (y, _) = reference_y(&sys, w);
    let ynorm = super::linalg::max_abs_c(&y) * y.nrows() as f64;
    let l = sys.n_inputs;
    for start in 0..10u64 {
        let mut z = pseudo_random_vector(l, 1000 + start);
        // gradient ascent on the Rayleigh quotient R(z) = z^H Y z / z^H X z, X = I/2
        let mut r_best = f64::NEG_INFINITY;
        for _ in 0..3000 {
            let yz = mv(&y, &z);
            let zz = cdot(&z, &z).re;
            let r = cdot(&z, &yz).re / (0.5 * zz);
            r_best = r_best.max(r);
            // grad of R wrt conj(z): (Y z - (R/2) z) / (z^H z / 2)... step along it
            let step = 0.5 / ynorm;
            for (zi, yi) in z.iter_mut().zip(&yz) {
                *zi += (yi - *zi * (0.5 * r)) * step * 2.0;
            }
            let nz = cdot(&z, &z).re.sqrt();
            for zi in z.iter_mut() {
                *zi /= nz;
            }
        }
        if r_best > 0.0 {
            let cost = 1.0 / r_best;
            assert!(cost >= gamma * (1.0 - 1e-9), "local optimizer found {cost} < gamma {gamma}");
        }
    }
}

#[test]
fn mirror_branches_split_the_problem() {
    let model = synthetic(Synth { seed: 21, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    assert!(sys.symmetry_defect().expect("mirror") < 1e-12);
    for &w in &[1.0, 4.0, 12.0] {
        let full = solve_at(&sys, w, &Cost::effort(), Branch::Full, Method::Dense).expect("full");
        let s = solve_at(&sys, w, &Cost::effort(), Branch::Symmetric, Method::Dense).expect("sym");
        let a = solve_at(&sys, w, &Cost::effort(), Branch::Antisymmetric, Method::Dense).expect("anti");
        let best = [s.gamma, a.gamma].into_iter().flatten().fold(f64::INFINITY, f64::min);
        let g = full.gamma.expect("feasible");
        assert!((g - best).abs() < 1e-9 * g, "full {g} vs best branch {best}");
        let sym = sys.symmetry.as_ref().expect("mirror");
        if s.gamma.is_some() {
            let (fs, _) = sym.fractions(&s.theta).expect("moves");
            assert!((fs - 1.0).abs() < 1e-10, "symmetric branch has sym fraction {fs}");
            let n = sys.n_masses;
            // yaw and roll vanish on the symmetric branch
            assert!(s.theta[n].norm() < 1e-10 * s.theta[n + 2].norm().max(1e-300) + 1e-14);
            assert!(s.theta[n + 1].norm() < 1e-12 + 1e-10 * s.theta[n + 2].norm());
        }
        if a.gamma.is_some() {
            let (fs, fa) = sym.fractions(&a.theta).expect("moves");
            assert!(fs < 1e-10 && (fa - 1.0).abs() < 1e-10);
            assert!(a.theta[sys.n_masses + 2].norm() < 1e-12 + 1e-10 * a.theta[sys.n_masses + 1].norm());
        }
    }
    // a model without a mirror partner has no branches
    let single = synthetic(Synth { two_wings: false, seed: 2, ..Default::default() });
    let sys1 = GaitSystem::new(&single).expect("system");
    assert!(matches!(
        solve_at(&sys1, 1.0, &Cost::effort(), Branch::Symmetric, Method::Auto),
        Err(GaitError::NotMirrorSymmetric(_))
    ));
}

#[test]
fn other_costs_are_optimal_too() {
    let model = synthetic(Synth { seed: 31, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    let w = 2.5;
    let (y, p) = reference_y(&sys, w);
    for cost in [Cost::curvature(), Cost::power(), Cost { effort: 0.3, curvature: 0.2, power: 1.0 }] {
        let pt = solve_at(&sys, w, &cost, Branch::Full, Method::Auto).expect("solves");
        assert!(!pt.lanczos);
        let gamma = pt.gamma.expect("feasible");
        let x = cost.matrix(&sys, w, &p).expect("dense");
        assert!((quad(&y, &pt.z) - 1.0).abs() < 1e-9);
        assert!((quad(&x, &pt.z) - gamma).abs() < 1e-9 * gamma, "{cost}");
        assert!(pt.eigen_residual < 1e-7);
        let mut rng = Rng::new(9);
        for k in 0..400 {
            let eps = if k % 2 == 0 { 1.0 } else { 1e-3 };
            let z: Vec<c64> = pt.z.iter().map(|zi| zi * (1.0 - eps) + rng.complex() * eps).collect();
            let q = quad(&y, &z);
            if q > 0.0 {
                assert!(quad(&x, &z) / q >= gamma * (1.0 - 1e-9), "{cost}");
            }
        }
    }
}

#[test]
fn singular_cost_matrix_is_handled() {
    // D of rank 2: the power cost alone has a large null space, on which Y is indefinite
    let model = synthetic(Synth { seed: 41, d_rank: 2, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    match solve_at(&sys, 2.0, &Cost::power(), Branch::Full, Method::Auto) {
        Err(GaitError::DegenerateCost(msg)) => assert!(msg.contains("null space"), "{msg}"),
        other => panic!("expected a degenerate-cost error, got {other:?}"),
    }
    // the Schur-complement path: X singular, Y negative definite on its null space
    let m = 6;
    let mut rng = Rng::new(4);
    let g = Mat::from_fn(m, m, |_, _| rng.complex());
    let y0 = super::linalg::hermitian_part(&g);
    let mut y = y0.clone();
    let (r, _nul) = (4usize, 2usize);
    for i in r..m {
        y[(i, i)] -= c64::new(10.0, 0.0);
    }
    let mut x = Mat::<c64>::zeros(m, m);
    for i in 0..r {
        x[(i, i)] = c64::new(1.0 + i as f64, 0.0);
    }
    let (lambda, z) = super::theorem1::top_generalized(&y, &x).expect("range restriction");
    let yz = quad(&y, &z);
    let xz = quad(&x, &z);
    assert!((yz / xz - lambda).abs() < 1e-9 * lambda.abs(), "returned vector attains lambda");
    // it is the supremum: regularized problems approach it from below
    let mut xe = x.clone();
    for i in 0..m {
        xe[(i, i)] += c64::new(1e-9, 0.0);
    }
    let e = super::linalg::gen_herm_eigen(&y, &xe, "X").expect("pd");
    assert!((e.values[m - 1] - lambda).abs() < 1e-6 * lambda.abs(), "{} vs {lambda}", e.values[m - 1]);
}

#[test]
fn basic_gait_maximizes_the_ratio() {
    let model =
        synthetic(Synth { two_wings: false, rows: 4, span: 4, rotation_free: false, seed: 13, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    let bg = basic_gait(&sys).expect("basic gait");
    let n = sys.n_masses;
    assert!(bg.eigen_residual < 1e-10);
    let amax = bg.shape.iter().map(|x| x.norm()).fold(0.0, f64::max);
    let top = bg.shape.iter().position(|x| x.norm() >= amax * (1.0 - 1e-9)).expect("some");
    assert!((bg.shape[top] - c64::new(1.0, 0.0)).norm() < 1e-12, "largest entry is 1");
    let js = Mat::from_fn(n, n, |i, j| c64::new(0.0, sys.dense.as_ref().expect("dense").s[(i, j)]));
    let yc = Mat::from_fn(n, n, |i, j| c64::new(sys.dense.as_ref().expect("dense").y_c[(i, j)], 0.0));
    let ratio = |t: &[c64]| quad(&js, t) / quad(&yc, t);
    assert!((ratio(&bg.shape) - bg.lambda_o).abs() < 1e-10 * bg.lambda_o);
    let mut rng = Rng::new(17);
    for k in 0..2000 {
        let eps = 10f64.powi(-(k % 6));
        let t: Vec<c64> = bg.shape.iter().map(|x| x + rng.complex() * eps).collect();
        assert!(ratio(&t) <= bg.lambda_o * (1.0 + 1e-12), "perturbation raised the ratio");
    }
    // amplitude scaling reaches v_y exactly above min_omega, and is impossible below
    let w_ok = bg.min_omega.max(0.1) * 3.0;
    let th = bg.theta_at(&sys, w_ok).expect("feasible");
    assert!((steady_speed(&sys, w_ok, &th) - sys.v_y).abs() < 1e-10 * sys.v_y);
    if bg.min_omega > 0.0 {
        assert!(bg.scale_at(&sys, 0.99 * bg.min_omega).is_none());
        assert!(bg.scale_at(&sys, 1.01 * bg.min_omega).is_some());
    }
    let report = basic_result(&sys, &bg, Some(w_ok));
    let info = report.basic.as_ref().expect("basic info");
    assert!((info.speed.expect("scaled") - sys.v_y).abs() < 1e-10);
    assert!(serde_json::to_string(&report).is_ok());
}

#[test]
fn search_refines_the_global_minimum() {
    let model = synthetic(Synth { seed: 51, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    let mut opts = SearchOptions::new(&sys, 0.2, 50.0);
    opts.grid = 40;
    let curve = search_curve(&sys, &opts, None).expect("search");
    let w = curve.optimum_omega.expect("feasible somewhere");
    let g = curve.optimum_gamma.expect("value");
    for p in &curve.points {
        if let Some(b) = p.best() {
            assert!(g <= b * (1.0 + 1e-12), "grid point {} has {b} < optimum {g}", p.omega);
        }
    }
    // locally optimal to the tolerance: nearby frequencies are not cheaper
    let branches = opts.branches.clone();
    for f in [1.0 - 1e-4, 1.0 + 1e-4, 1.0 - 1e-3, 1.0 + 1e-3] {
        let wf = (w * f).clamp(opts.lo, opts.hi);
        let v = super::search::gammas_at(&sys, wf, &opts.cost, &branches, Method::Dense).expect("eval");
        let b = v.into_iter().flatten().fold(f64::INFINITY, f64::min);
        assert!(b >= g * (1.0 - 1e-9), "w*{f}: {b} < {g}");
    }
    // crossings really are crossings
    for &c in &curve.crossings {
        let v = super::search::gammas_at(&sys, c, &opts.cost, &branches, Method::Dense).expect("eval");
        let (s, a) = (v[0].expect("sym"), v[1].expect("anti"));
        assert!((s - a).abs() < 1e-4 * s.max(a), "crossing at {c}: {s} vs {a}");
    }
    // the reported gait at the optimum
    let res = optimal_search(&sys, &opts, None).expect("gait");
    assert!((res.gamma.expect("feasible") - g).abs() < 1e-9 * g);
    let checks = res.checks.as_ref().expect("checks");
    assert!((checks.z_y_z - 1.0).abs() < 1e-10);
    assert!((checks.mean_u_u - g).abs() < 1e-10 * g);
    assert!((checks.speed - sys.v_y).abs() < 1e-9);
    let bv = res.branches.as_ref().expect("mirror model reports branches");
    assert!((bv.gamma_full.expect("feasible") - g).abs() < 1e-8 * g);
    // serde_json writes a non-finite number as null: every cost reported must be finite,
    // and gait.json's gamma must read back as the value solved
    assert!(g.is_finite() && [bv.gamma_sym, bv.gamma_anti, bv.gamma_full].iter().flatten().all(|v| v.is_finite()));
    let json: serde_json::Value = serde_json::to_value(&res).expect("serializes");
    assert_eq!(json["gamma"].as_f64(), res.gamma, "{}", json["gamma"]);
}

#[test]
fn infeasible_frequencies_are_reported_not_nan() {
    // a large Q_y makes the drag win at low frequency: no gait reaches v_y there
    let model = synthetic(Synth { seed: 61, q_scale: 1.0, q_definite: true, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    let mut opts = SearchOptions::new(&sys, 0.01, 100.0);
    opts.grid = 30;
    opts.branches = vec![Branch::Full];
    let curve = search_curve(&sys, &opts, None).expect("search");
    let infeasible = curve.points.iter().filter(|p| p.gamma.is_none()).count();
    assert!(infeasible > 0, "expected some infeasible frequencies");
    // an infeasible point is null in the JSON, a feasible one a finite number (serde_json
    // would also write a NaN as null, so the values are checked before serializing)
    let json: serde_json::Value = serde_json::to_value(&curve).expect("serializes");
    let points = json["points"].as_array().expect("points");
    assert_eq!(points.len(), curve.points.len());
    for (p, v) in curve.points.iter().zip(points) {
        match p.gamma {
            Some(gamma) => assert!(gamma.is_finite() && v["gamma"].as_f64() == Some(gamma), "{v}"),
            None => assert!(v["gamma"].is_null(), "{v}"),
        }
    }
    for p in curve.points.iter().filter(|p| p.gamma.is_none()) {
        let pt = solve_at(&sys, p.omega, &Cost::effort(), Branch::Full, Method::Dense).expect("solves");
        assert!(pt.gamma.is_none() && pt.lambda_max <= 0.0 + 1e-9 * pt.lambda_max.abs().max(1.0));
    }
}

#[test]
fn wave_counts_follow_the_phase_convention() {
    let model =
        synthetic(Synth { two_wings: false, rows: 6, span: 3, rotation_free: false, seed: 1, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    let g = &sys.geometry;
    // a wave running head to tail: the phase grows with y by 0.15 cycles per row
    let th: Vec<c64> = g
        .masses
        .iter()
        .map(|m| {
            let p = 0.15 * m.row as f64 * 2.0 * std::f64::consts::PI;
            c64::from_polar(1.0 + m.span_index as f64, p)
        })
        .collect();
    let wc = super::result::wave_counts(&sys, &th);
    assert_eq!(wc.len(), 2);
    for w in &wc {
        assert_eq!(w.n_masses, 6);
        assert!((w.waves - 0.75).abs() < 1e-12, "{w:?}");
    }
    let rev: Vec<c64> = th.iter().map(|x| x.conj()).collect();
    assert!(super::result::wave_counts(&sys, &rev).iter().all(|w| (w.waves + 0.75).abs() < 1e-12));
    assert!((super::result::unwrapped_span(&[0.9, 0.1, 0.3]) - 0.4).abs() < 1e-12);
    assert_eq!(super::result::phase_cycles(c64::new(-1.0, -0.0)), 0.5);
    assert!(super::result::phase_cycles(c64::new(1.0, -1e-300)) < 1.0);
}

#[test]
fn reported_gait_follows_the_conventions() {
    let model = synthetic(Synth { seed: 71, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    let res = optimal_gait(&sys, 3.0, &Cost::effort(), BranchChoice::Both, Method::Auto).expect("gait");
    let th = res.theta.theta();
    let amax = res.theta.masses.iter().map(|m| m.value.amplitude).fold(0.0, f64::max);
    let first = res.theta.masses.iter().find(|m| m.value.amplitude >= amax * (1.0 - 1e-9)).expect("some");
    assert!(first.value.phase.abs() < 1e-12 || (first.value.phase - 1.0).abs() < 1e-12);
    assert!(res.theta.masses.iter().all(|m| (0.0..1.0).contains(&m.value.phase)));
    // snapshots are Re[th e^{jwt}] at t = kT/4
    assert_eq!(res.theta.snapshots.len(), 4);
    for s in &res.theta.snapshots {
        for (i, v) in s.theta.iter().enumerate() {
            let want = (th[i] * c64::from_polar(1.0, 3.0 * s.t)).re;
            assert!((v - want).abs() < 1e-12 * (1.0 + want.abs()));
        }
    }
    let bv = res.branches.as_ref().expect("branches");
    assert_eq!(bv.optimal, Some(res.branch));
    let fs = res.theta.symmetric_fraction.expect("mirror");
    let fa = res.theta.antisymmetric_fraction.expect("mirror");
    assert!((fs + fa - 1.0).abs() < 1e-12);
    assert!(fs.min(fa) < 1e-10, "a branch gait is purely one class: {fs} {fa}");
    assert_eq!(res.inputs.len(), sys.n_inputs);
    // the reported z reproduces theta through P
    let z = res.z();
    let p = transfer_matrix(&sys, 3.0).expect("P");
    let pz = mv(&p, &z);
    for (a, b) in pz.iter().zip(&th) {
        assert!((a - b).norm() < 1e-9 * (1.0 + b.norm()));
    }
}

#[test]
fn singular_dynamics_and_bad_arguments_are_errors() {
    let model = synthetic(Synth { seed: 81, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    assert!(matches!(
        solve_at(&sys, f64::NAN, &Cost::effort(), Branch::Full, Method::Auto),
        Err(GaitError::InvalidArgument(_))
    ));
    let opts = SearchOptions { lo: 5.0, hi: 1.0, ..SearchOptions::new(&sys, 1.0, 2.0) };
    assert!(matches!(search_curve(&sys, &opts, None), Err(GaitError::InvalidArgument(_))));
    let bad = Cost { effort: 0.0, curvature: 0.0, power: 0.0 };
    assert!(solve_at(&sys, 1.0, &bad, Branch::Full, Method::Auto).is_err());
}

#[test]
fn gait_json_keeps_its_strings_for_the_typed_fields() {
    let model = synthetic(Synth { seed: 72, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    let cost = Cost { effort: 1.0, curvature: 0.0, power: 0.5 };
    let res = optimal_gait(&sys, 3.0, &cost, BranchChoice::Both, Method::Auto).expect("gait");
    let json: serde_json::Value = serde_json::to_value(&res).expect("serializes");
    assert_eq!(json["kind"], "optimal");
    assert_eq!(json["cost_criterion"], "effort,power=0.5");
    assert_eq!(json["theta"]["angles"][0]["name"], "yaw");
    assert_eq!(json["theta"]["angles"][1]["name"], "roll");
    assert_eq!(json["theta"]["wave_counts"][0]["station"], "root");
    assert_eq!(json["theta"]["wave_counts"][1]["station"], "mid");
    let back: GaitResult = serde_json::from_value(json.clone()).expect("deserializes");
    assert_eq!(back.kind, GaitKind::Optimal);
    assert_eq!(back.cost_criterion, Some(cost));
    assert_eq!(serde_json::to_value(&back).expect("serializes"), json);
    assert_eq!(res.kind.to_string(), "optimal");
    let basic = basic_result(&sys, &basic_gait(&sys).expect("basic"), Some(3.0));
    let bj = serde_json::to_value(&basic).expect("serializes");
    assert_eq!(bj["kind"], "basic");
    assert!(bj["cost_criterion"].is_null());
    let bad = json.to_string().replace("\"effort,power=0.5\"", "\"speed\"");
    assert!(serde_json::from_str::<GaitResult>(&bad).is_err());
}

#[test]
fn a_set_cancel_flag_stops_a_search_after_the_points_already_running() {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::sync::Arc;
    let model = synthetic(Synth { seed: 82, ..Default::default() });
    let sys = GaitSystem::new(&model).expect("system");
    let flag = Arc::new(AtomicBool::new(false));
    let opts = SearchOptions { grid: 64, cancel: Some(flag.clone()), ..SearchOptions::new(&sys, 1.0, 50.0) };
    // the first completed frequency raises the flag, as a Ctrl-C handler would
    let solved = AtomicUsize::new(0);
    let progress = |_done: usize, _total: usize| {
        solved.fetch_add(1, Ordering::Relaxed);
        flag.store(true, Ordering::Relaxed);
    };
    assert!(matches!(search_curve(&sys, &opts, Some(&progress)), Err(GaitError::Cancelled)));
    // at most one point per worker thread was under way when the flag rose
    assert!(solved.load(Ordering::Relaxed) <= rayon::current_num_threads(), "{}", solved.load(Ordering::Relaxed));
    // an unset flag changes nothing
    flag.store(false, Ordering::Relaxed);
    let plain = SearchOptions { grid: 64, ..SearchOptions::new(&sys, 1.0, 50.0) };
    let a = search_curve(&sys, &opts, None).expect("search");
    let b = search_curve(&sys, &plain, None).expect("search");
    assert_eq!(a.points, b.points);
}

/// The continuation search (each Lanczos solve started from a neighbouring frequency's
/// inputs) finds what the plain grid search finds: every grid value to 1e-9, the same local
/// minima and crossings to the refinement tolerance, on every paper model and on random ones.
#[test]
fn continuation_search_equals_the_plain_grid_search() {
    let mut models: Vec<crate::BilinearModel> =
        wing_models::names().iter().map(|n| wing_models::bilinear(n).expect("built-in model")).collect();
    models.push(synthetic(Synth { seed: 11, ..Default::default() }));
    models.push(synthetic(Synth { two_wings: false, rotation_free: false, seed: 12, ..Default::default() }));
    for model in &models {
        let sys = GaitSystem::new(model).expect("system");
        let cont = SearchOptions { grid: 48, ..SearchOptions::new(&sys, 0.5, 60.0) };
        assert!(cont.continuation, "continuation is the default");
        let plain = SearchOptions { continuation: false, ..cont.clone() };
        let a = search_curve(&sys, &cont, None).expect("continuation search");
        let b = search_curve(&sys, &plain, None).expect("plain search");
        let name = &model.parts.name;
        let close = |x: Option<f64>, y: Option<f64>, tol: f64| match (x, y) {
            (Some(x), Some(y)) => (x / y - 1.0).abs() <= tol,
            (None, None) => true,
            _ => false,
        };
        for (p, q) in a.points.iter().zip(&b.points) {
            assert_eq!(p.omega, q.omega);
            for (x, y) in [(p.gamma, q.gamma), (p.gamma_sym, q.gamma_sym), (p.gamma_anti, q.gamma_anti)] {
                assert!(close(x, y, 1e-9), "{name} at w = {}: {x:?} vs {y:?}", p.omega);
            }
        }
        assert_eq!(a.local_minima.len(), b.local_minima.len(), "{name}");
        for (m, n) in a.local_minima.iter().zip(&b.local_minima) {
            assert_eq!(m.branch, n.branch, "{name}");
            assert!((m.omega / n.omega - 1.0).abs() <= 4.0 * cont.rel_tol, "{name}: {} vs {}", m.omega, n.omega);
            assert!(close(Some(m.gamma), Some(n.gamma), 1e-9), "{name}: {} vs {}", m.gamma, n.gamma);
        }
        assert_eq!(a.crossings.len(), b.crossings.len(), "{name}");
        for (c, d) in a.crossings.iter().zip(&b.crossings) {
            assert!((c / d - 1.0).abs() <= 4.0 * cont.rel_tol, "{name}: crossing {c} vs {d}");
        }
    }
}

/// The sparse basic gait (Lanczos in the `Y_c` inner product, used above the dense limit)
/// equals the dense one on every paper model and on random models.
#[test]
fn sparse_basic_gait_equals_the_dense_one() {
    let mut models: Vec<crate::BilinearModel> =
        wing_models::names().iter().map(|n| wing_models::bilinear(n).expect("built-in model")).collect();
    models.push(synthetic(Synth { seed: 21, ..Default::default() }));
    models.push(synthetic(Synth { two_wings: false, rotation_free: false, seed: 22, ..Default::default() }));
    for model in &models {
        let sys = GaitSystem::new(model).expect("system");
        let dense = basic_gait(&sys).expect("dense basic gait");
        let mut sparse_only = sys.clone();
        sparse_only.dense = None;
        let sparse = basic_gait(&sparse_only).expect("sparse basic gait");
        let name = &model.parts.name;
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        assert!(rel(sparse.lambda_o, dense.lambda_o) < 1e-10, "{name}: {} vs {}", sparse.lambda_o, dense.lambda_o);
        assert!(rel(sparse.curvature_form, dense.curvature_form) < 1e-8, "{name}");
        assert!(rel(sparse.drag_form, dense.drag_form) < 1e-8, "{name}");
        assert!((sparse.min_omega - dense.min_omega).abs() <= 1e-8 * dense.min_omega.max(1e-300), "{name}");
        let ds = sparse.shape.iter().zip(&dense.shape).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
        assert!(ds < 1e-7, "{name}: shapes differ by {ds:e}");
        assert!(sparse.eigen_residual < 1e-9, "{name}: residual {}", sparse.eigen_residual);
    }
}

/// The surrogate search (a coarse grid and adaptive samples locate the minima; the
/// competitive ones are refined exactly) reports the optimum of the plain 96-point grid
/// search, to 1e-9 in gamma, on every paper model and on random ones, with fewer evaluations.
#[test]
fn surrogate_search_finds_the_grid_search_optimum() {
    let mut models: Vec<crate::BilinearModel> =
        wing_models::names().iter().map(|n| wing_models::bilinear(n).expect("built-in model")).collect();
    models.push(synthetic(Synth { seed: 31, ..Default::default() }));
    models.push(synthetic(Synth { two_wings: false, rotation_free: false, seed: 32, ..Default::default() }));
    for model in &models {
        let sys = GaitSystem::new(model).expect("system");
        let grid = SearchOptions::new(&sys, 0.2, 50.0);
        let fast = SearchOptions { strategy: SearchStrategy::Surrogate(SurrogateOptions::default()), ..grid.clone() };
        let a = search_curve(&sys, &grid, None).expect("grid search");
        let b = search_curve(&sys, &fast, None).expect("surrogate search");
        let name = &model.parts.name;
        let summary = b.surrogate.as_ref().expect("a surrogate summary");
        assert!(!summary.capped, "{name}: the sample budget ran out");
        assert!(a.surrogate.is_none());
        assert_eq!(a.optimum_branch, b.optimum_branch, "{name}");
        let (ga, gb) = (a.optimum_gamma.expect("feasible"), b.optimum_gamma.expect("feasible"));
        assert!((gb / ga - 1.0).abs() <= 1e-9, "{name}: gamma* {gb} vs {ga}");
        let (wa, wb) = (a.optimum_omega.expect("w*"), b.optimum_omega.expect("w*"));
        assert!((wb / wa - 1.0).abs() <= 4.0 * grid.rel_tol, "{name}: w* {wb} vs {wa}");
        assert!(b.evaluations < a.evaluations, "{name}: {} evaluations vs the grid's {}", b.evaluations, a.evaluations);
        // every refined minimum is one of the grid search's
        for m in b.local_minima.iter().filter(|m| m.refined) {
            let same = a.local_minima.iter().any(|n| {
                n.branch == m.branch
                    && (n.omega / m.omega - 1.0).abs() <= 4.0 * grid.rel_tol
                    && (n.gamma / m.gamma - 1.0).abs() <= 1e-9
            });
            assert!(same, "{name}: {m:?} is not a grid minimum");
        }
        // an estimate is never below the refined minimum it stands for
        for m in b.local_minima.iter().filter(|m| !m.refined) {
            let n = a
                .local_minima
                .iter()
                .filter(|n| n.branch == m.branch)
                .min_by(|p, q| (p.omega.ln() - m.omega.ln()).abs().total_cmp(&(q.omega.ln() - m.omega.ln()).abs()));
            if let Some(n) = n {
                assert!(m.gamma >= n.gamma * (1.0 - 1e-12), "{name}: estimate {m:?} below {n:?}");
            }
        }
        eprintln!(
            "{name}: grid {} evaluations, surrogate {} ({} samples, {} rounds, {} refined, {} estimated)",
            a.evaluations, b.evaluations, summary.samples, summary.rounds, summary.refined, summary.estimated
        );
    }
}
