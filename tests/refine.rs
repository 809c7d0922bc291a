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
    let opts = PeriodicOptions { tolerance: 1e-12, max_newton: 20, ..PeriodicOptions::for_gradients() };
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

/// The linearized period map (the tool behind docs/refinement.md#why-the-sensitivity-solve-stalls)
/// against central differences of the period map itself about rest with no input (an
/// equilibrium, so the differences see exactly the linearization), for random directions.
#[test]
fn linearized_monodromy_equals_differences_of_the_period_map_at_rest() {
    use wing_runtime::simulate::{PeriodMap, Scheme};
    let model = small_model();
    for (kind, scheme) in [
        (ModelKind::Nonlinear, Scheme::Midpoint),
        (ModelKind::Bilinear, Scheme::Midpoint),
        (ModelKind::Nonlinear, Scheme::Sdirk2),
        (ModelKind::Bilinear, Scheme::Sdirk2),
    ] {
        let period = (2.0 * std::f64::consts::PI / 4.0, 200);
        let mut map = PeriodMap::with_scheme(kind, &model, period, 1e-14, scheme).unwrap();
        let mono = map.linearized_monodromy(0.0);
        let n = map.state_len();
        assert_eq!((mono.nrows(), mono.ncols()), (n, n));
        let zero = |_t: f64| vec![0.0; model.n_inputs()];
        let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..3 {
            let d: Vec<f64> = (0..n)
                .map(|_| {
                    s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                    ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
                })
                .collect();
            let eps = 1e-6;
            let plus: Vec<f64> = d.iter().map(|v| eps * v).collect();
            let minus: Vec<f64> = d.iter().map(|v| -eps * v).collect();
            let a = map.apply(&plus, &zero).unwrap().state;
            let b = map.apply(&minus, &zero).unwrap().state;
            let (mut err, mut size) = (0.0f64, 0.0f64);
            for i in 0..n {
                let fd = (a[i] - b[i]) / (2.0 * eps);
                let md: f64 = (0..n).map(|j| mono[(i, j)] * d[j]).sum();
                err += (fd - md).powi(2);
                size += fd * fd;
            }
            let rel = (err / size).sqrt();
            eprintln!("{kind} ({scheme}): |M d - differences| / |differences| = {rel:.2e}");
            assert!(rel < 1e-6, "{kind} ({scheme}): the linearized period map is off by {rel:.2e}");
        }
    }
}
