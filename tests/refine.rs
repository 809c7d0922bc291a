//! Nonlinear gait refinement on a small triangular model (docs/refinement.md): the speed
//! gradient against central differences of whole periodic solves, and a refinement that
//! reaches the target at no more effort than the amplitude-only baseline.

use wing_runtime::gait::{optimal_gait, BranchChoice, Cost, GaitResult, GaitSystem, Method};
use wing_runtime::periodic::PeriodicOptions;
use wing_runtime::refine::{refine, BasisSpec, Evaluator, ParamSpace, RefineOptions, StartGait};
use wing_runtime::simulate::ModelKind;
use wing_runtime::BilinearModel;

/// The paper's triangular model at a coarse spacing (about 15 masses a wing): the same
/// physics, small enough for periodic solves in a fraction of a second.
fn small_model() -> BilinearModel {
    let src = wing_models::source("triangular").expect("the built-in triangular model");
    let coarse = src.replace("param d = 0.01 [m]", "param d = 0.04 [m]");
    assert_ne!(coarse, src, "the spacing line of triangular.wing changed");
    let model = wing_dsl::compile_source("small.wing", &coarse).expect("the coarse model checks");
    let sym = wing_compiler::compile(&model).expect("the coarse model compiles");
    sym.evaluate(&sym.default_params()).expect("the coarse model evaluates")
}

fn start_of(g: &GaitResult) -> StartGait {
    StartGait { omega: g.omega, z: g.z(), theta: g.theta.theta(), branch: g.branch, bilinear_gamma: g.gamma }
}

#[test]
fn speed_gradient_equals_central_differences_of_periodic_solves() {
    let model = small_model();
    let sys = GaitSystem::new(&model).unwrap();
    let g = optimal_gait(&sys, 4.0, &Cost::effort(), BranchChoice::Both, Method::Auto).unwrap();
    let spec = BasisSpec { first_harmonic: 2, harmonics: 3, per_higher_harmonic: 1 };
    let space = ParamSpace::new(&sys, g.omega, &g.z(), g.branch, &spec).unwrap();
    let opts = PeriodicOptions { tolerance: 1e-12, max_newton: 20, ..PeriodicOptions::default() };
    let mut eval = Evaluator::new(ModelKind::Nonlinear, &model, &space, opts).unwrap();
    // a generic point: every parameter non-zero
    let p: Vec<f64> = (0..space.dim()).map(|k| if k == 0 { 0.8 } else { 0.03 * (k as f64 - 2.5) }).collect();
    // the linear prediction knows only the first harmonic: reach p from the start gait's state
    eval.point(&space.start(0.8), Some(&g.theta.theta()), false).unwrap();
    let at = eval.point(&p, None, false).unwrap();
    let t0 = std::time::Instant::now();
    let grad = eval.speed_gradient(&at).unwrap();
    eprintln!("gradient of {} parameters in {:.2} s", p.len(), t0.elapsed().as_secs_f64());
    let h = 1e-4;
    let scale = grad.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for k in 0..p.len() {
        let mut speeds = Vec::new();
        for sign in [1.0, -1.0] {
            let mut q = p.clone();
            q[k] += sign * h;
            eval.seed(at.clone());
            speeds.push(eval.point(&q, None, false).unwrap().speed());
        }
        let fd = (speeds[0] - speeds[1]) / (2.0 * h);
        let err = (fd - grad[k]).abs() / scale;
        eprintln!(
            "d v / d p_{k}: implicit function theorem {:.10e}, central differences {fd:.10e}, error {err:.2e}",
            grad[k]
        );
        assert!(err < 1e-6, "parameter {k}: gradient {} against central differences {fd}", grad[k]);
    }
}

#[test]
fn refinement_reaches_the_target_at_no_more_effort_than_amplitude_scaling() {
    let model = small_model();
    let sys = GaitSystem::new(&model).unwrap();
    let g = optimal_gait(&sys, 4.0, &Cost::effort(), BranchChoice::Both, Method::Auto).unwrap();
    let opts = RefineOptions::default();
    let r = refine(&model, &sys, &start_of(&g), &opts).unwrap();
    eprintln!(
        "start {:?} m/s; amplitude-only {:?}; refined {:.6} m/s effort {:.4e} (gamma {:?}), {} iterations, kkt {:?}, \
         {} solves, {} periods, {:.2} s; stop {:?}; history {:?}",
        r.start_velocity,
        r.amplitude_only,
        r.nonlinear_mean_velocity,
        r.effort,
        r.bilinear_gamma,
        r.iterations,
        r.kkt,
        r.periodic_solves,
        r.periods_integrated,
        r.wall_s,
        r.stop,
        r.history
    );
    assert!(r.reached, "not reached: {:?}", r.stop);
    assert!((r.nonlinear_mean_velocity - r.target_velocity).abs() < 5e-3 * r.target_velocity);
    assert!(r.periodic_residual < 1e-9, "residual {}", r.periodic_residual);
    // here scaling alone turns over below v_y (measured: 0.296 m/s at S = 1, 0.274 at 1.16),
    // so the start came from the fastest-gait search
    match r.amplitude_only.effort {
        Some(base) => assert!(r.effort <= base * (1.0 + 1e-9), "refined {} > amplitude-only {base}", r.effort),
        None => assert!(!r.fastest_rings.is_empty() && r.amplitude_only.why.is_some()),
    }
    assert!(r.floquet_max < 1.0, "the refined state is unstable: {}", r.floquet_max);
    // every accepted SQP step lowered the effort
    assert!(r.history.windows(2).all(|h| h[1].0 <= h[0].0), "{:?}", r.history);
}
