//! Periodic steady states of the paper's triangular model (docs/simulate.md): the shooting
//! residual, agreement with a long plain simulation, the small-amplitude limit, the
//! states of the reduced and bilinear models, and the reduced equations on a reduced
//! plant's coordinates against a long plant run and the full-coordinate state.

use wing_runtime::gait::{optimal_gait, BranchChoice, Cost, Factored, GaitResult, GaitSystem, Method};
use wing_runtime::periodic::{
    periodic_plant_state, periodic_state, Forcing, PeriodicError, PeriodicOptions, PeriodicState, Start,
};
use wing_runtime::reduce::{simulate_plant, BasisKind, Plant, ReducedModel};
use wing_runtime::simulate::{simulate, Drive, ModelKind, SimOptions};
use wing_runtime::BilinearModel;

/// How close the nonlinear and bilinear periodic speeds are at S = 0.05 (measured 6.5e-4 on
/// the triangular model at w = 8; the difference grows as S^2: 1.5e-2 at S = 0.25).
const SMALL_AMPLITUDE_AGREEMENT: f64 = 0.01;

/// The residual target of the checks.
const RESIDUAL: f64 = 1e-9;

fn triangular() -> BilinearModel {
    wing_models::bilinear("triangular").expect("the paper's triangular model")
}

fn gait(model: &BilinearModel, w: f64) -> GaitResult {
    let sys = GaitSystem::new(model).unwrap();
    optimal_gait(&sys, w, &Cost::effort(), BranchChoice::Full, Method::Auto).unwrap()
}

fn solve(kind: ModelKind, model: &BilinearModel, g: &GaitResult, scale: f64) -> PeriodicState {
    let forcing = Forcing::from_drive(&Drive::new(g.omega, g.z(), scale));
    let t0 = std::time::Instant::now();
    let p = periodic_state(kind, model, &forcing, &Start::Shape(g.theta.theta()), &PeriodicOptions::default())
        .unwrap_or_else(|e| panic!("{kind}: {e}"));
    eprintln!(
        "{kind} w = {} S = {scale}: v = {:?}, residual {:.2e}, floquet {:?}, {} Newton, {} periods, {:.2} s",
        g.omega,
        p.mean_velocity,
        p.residual,
        p.floquet_leading,
        p.iterations,
        p.period_evaluations,
        t0.elapsed().as_secs_f64()
    );
    p
}

/// The largest Floquet multiplier below the neutral (yaw, roll) ones.
fn slowest_decay(p: &PeriodicState) -> f64 {
    p.floquet_leading.iter().copied().find(|&m| m < NEUTRAL).unwrap_or(0.0)
}

/// Multipliers at least this large belong to the held (neutral) body angles.
const NEUTRAL: f64 = 0.999;

#[test]
fn nonlinear_periodic_state_matches_a_long_simulation() {
    let model = triangular();
    let g = gait(&model, 8.0);
    let s = 0.25;
    let p = solve(ModelKind::Nonlinear, &model, &g, s);
    assert!(p.residual < RESIDUAL, "residual {}", p.residual);
    assert!(p.floquet_max < 1.0 + 1e-4, "unstable: floquet {:?}", p.floquet_leading);
    // on a periodic state the actuator work equals the dissipation
    let balance = (p.actuator_power - p.dissipated_power).abs() / p.dissipated_power;
    assert!(balance < 1e-3, "power balance {balance}");
    // enough periods for the slowest decaying direction to fall below 1e-6 of its start
    let rho = slowest_decay(&p);
    assert!(rho < 0.95, "slowest multiplier {rho}");
    let periods = ((1e-6f64).ln() / rho.ln()).ceil() as usize + 2;
    let opts = SimOptions {
        periods,
        average_periods: 1,
        initial_forward_velocity: s * s * model.parts.v_y,
        record_every: 200,
        ..SimOptions::default()
    };
    let long = simulate(ModelKind::Nonlinear, &model, &Drive::new(g.omega, g.z(), s), &opts).unwrap();
    // the mean velocity over the last period (positions recorded once per period); compared
    // by its length, which does not depend on the neutral heading the transient settles at
    let pos = &long.series.position;
    let (a, b) = (pos[pos.len() - 2], pos[pos.len() - 1]);
    let t = 2.0 * std::f64::consts::PI / g.omega;
    let v: Vec<f64> = (0..3).map(|k| (b[k] - a[k]) / t).collect();
    let speed = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let rel = (speed - p.speed).abs() / p.speed;
    assert!(p.mean_velocity[0].abs() < 1e-6 * p.speed, "side velocity {:?}", p.mean_velocity);
    eprintln!("{periods} periods: simulated {v:?} (speed {speed}) vs periodic {:?} (rel {rel:.2e})", p.mean_velocity);
    assert!(rel < 1e-4, "simulated speed {speed} vs periodic {} over {periods} periods", p.speed);
}

#[test]
fn small_amplitude_nonlinear_speed_is_the_bilinear_prediction() {
    let model = triangular();
    let g = gait(&model, 8.0);
    let s = 0.05;
    let p = solve(ModelKind::Nonlinear, &model, &g, s);
    assert!(p.residual < RESIDUAL, "residual {}", p.residual);
    // the bilinear model's periodic speed at the same scale (not S^2 v_y: Theorem 1 holds the
    // speed at v_y in K + v_y Lambda, the slow state at S = 0.05 swims with K + S^2 v_y Lambda)
    let b = solve(ModelKind::Bilinear, &model, &g, s);
    assert!(b.residual < RESIDUAL, "bilinear residual {}", b.residual);
    let (vn, vb) = (p.forward_velocity(), b.forward_velocity());
    let rel = (vn / vb - 1.0).abs();
    eprintln!("S = {s}: nonlinear {vn} bilinear {vb} S^2 v_y {} (rel {rel:.2e})", s * s * g.v_y);
    assert!(rel < SMALL_AMPLITUDE_AGREEMENT, "nonlinear {vn} vs bilinear {vb} (rel {rel})");
    // the symmetric gait drives no side motion once the heading is held
    assert!(p.mean_velocity[0].abs() < 1e-6 * vn, "side velocity {:?}", p.mean_velocity);
}

#[test]
fn reduced_and_bilinear_periodic_states_exist() {
    let model = triangular();
    let g = gait(&model, 8.0);
    for kind in [ModelKind::Reduced, ModelKind::Bilinear] {
        let p = solve(kind, &model, &g, 0.25);
        assert!(p.residual < RESIDUAL, "{kind} residual {}", p.residual);
        assert!(p.forward_velocity() > 0.0, "{kind} swims backwards: {:?}", p.mean_velocity);
        // quadratic stored energy: the midpoint rule balances work and dissipation exactly
        let balance = (p.actuator_power - p.dissipated_power).abs() / p.dissipated_power;
        assert!(balance < 1e-6, "{kind} power balance {balance}");
        let effort = 0.5 * 0.25f64.powi(2) * g.z().iter().map(|z| z.norm_sqr()).sum::<f64>();
        assert!((p.effort - effort).abs() <= 1e-12 * effort, "{kind} effort {} vs {effort}", p.effort);
    }
}

#[test]
fn too_few_iterations_say_what_was_reached() {
    let model = triangular();
    let g = gait(&model, 4.0);
    let forcing = Forcing::from_drive(&Drive::new(g.omega, g.z(), 1.0));
    let opts = PeriodicOptions { max_newton: 0, ..PeriodicOptions::default() };
    let err = periodic_state(ModelKind::Reduced, &model, &forcing, &Start::Rest, &opts).unwrap_err();
    let PeriodicError::NoConvergence { iterations, residual, stalled, .. } = &err else { panic!("{err}") };
    assert_eq!(*iterations, 0);
    assert!(!stalled, "stopped at the limit");
    assert!(*residual > RESIDUAL);
    let msg = err.to_string();
    assert!(msg.contains("after 0 iterations") && msg.contains("residual"), "{msg}");
    // no advice the caller cannot follow (the iteration limit is no option of the command)
    assert!(msg.contains("its limit") && !msg.contains("more iterations"), "{msg}");
    let bad = Forcing { omega: -1.0, ..forcing };
    assert!(matches!(
        periodic_state(ModelKind::Reduced, &model, &bad, &Start::Rest, &PeriodicOptions::default()),
        Err(PeriodicError::Invalid(_))
    ));
}

/// Relative gap allowed between the periodic speed of the reduced equations on the R = 24
/// gait basis and on the full coordinates: the reduction's speed target of 1 %.
const R24_SPEED_TOL: f64 = 1e-2;

#[test]
fn reduced_plant_periodic_state_matches_a_long_plant_run_and_the_full_coordinates() {
    let model = triangular();
    let sys = GaitSystem::new(&model).unwrap();
    let w = 4.0;
    let g = gait(&model, w);
    let red = ReducedModel::new(&model, &sys, 24, &BasisKind::Gait { extra: 14, omegas: vec![w] }).unwrap();
    let plant = red.plant(&model, &[]);
    let lift = red.plant_lift(&model, Some(&[])).unwrap();
    let held: Vec<Vec<f64>> = lift.orientation.clone().map(|[yaw, roll, _]| vec![yaw, roll]).unwrap_or_default();
    assert_eq!(held.len(), 2, "the triangular model's body rotates");
    let forcing = Forcing::from_drive(&Drive::new(w, g.z(), 1.0));
    let th_r = Factored::new(&red.system, w).unwrap().response(&red.system, &g.z());
    let t0 = std::time::Instant::now();
    let p = periodic_plant_state(&plant, &held, &forcing, &Start::Shape(th_r), &PeriodicOptions::default())
        .unwrap_or_else(|e| panic!("plant: {e}"));
    eprintln!(
        "plant R = 24: v = {:?}, residual {:.2e}, floquet {:?}, {} Newton, {} periods, {:.2} s",
        p.mean_velocity,
        p.residual,
        p.floquet_leading,
        p.iterations,
        p.period_evaluations,
        t0.elapsed().as_secs_f64()
    );
    assert!(p.residual < RESIDUAL, "residual {}", p.residual);
    assert_eq!((p.n_theta, p.state.len()), (24, 49), "the state is over the reduced coordinates");
    // quadratic stored energy: the midpoint rule balances work and dissipation exactly
    let balance = (p.actuator_power - p.dissipated_power).abs() / p.dissipated_power;
    assert!(balance < 1e-6, "power balance {balance}");
    let effort = 0.5 * g.z().iter().map(|z| z.norm_sqr()).sum::<f64>();
    assert!((p.effort - effort).abs() <= 1e-12 * effort, "effort {} vs {effort}", p.effort);
    // a long plain run of the plant stepper (from rest at v_y) settles on the same speed
    let rho = slowest_decay(&p);
    assert!(rho < 0.99, "slowest multiplier {rho}");
    let periods = ((1e-6f64).ln() / rho.ln()).ceil() as usize + 2;
    let opts = SimOptions {
        periods,
        average_periods: 1,
        initial_forward_velocity: model.parts.v_y,
        record_every: 200,
        ..SimOptions::default()
    };
    let long = simulate_plant(&Plant::new(plant.clone()).unwrap(), &lift, &Drive::new(w, g.z(), 1.0), &opts).unwrap();
    let rel = (long.mean_velocity - p.forward_velocity()).abs() / p.forward_velocity();
    eprintln!(
        "{periods} periods: plant run {} vs periodic {} (rel {rel:.2e})",
        long.mean_velocity,
        p.forward_velocity()
    );
    assert!(rel < 1e-4, "plant run {} vs periodic {} over {periods} periods", long.mean_velocity, p.forward_velocity());
    // the same equations on the full coordinates: the reduction's error only
    let full = solve(ModelKind::Reduced, &model, &g, 1.0);
    assert!(full.residual < RESIDUAL, "full-coordinate residual {}", full.residual);
    let gap = p.forward_velocity() / full.forward_velocity() - 1.0;
    eprintln!(
        "periodic speed: plant {} full coordinates {} (gap {gap:.2e})",
        p.forward_velocity(),
        full.forward_velocity()
    );
    assert!(gap.abs() < R24_SPEED_TOL, "plant {} vs full {}", p.forward_velocity(), full.forward_velocity());
}

#[test]
fn a_plant_periodic_state_refuses_bad_held_rows_and_inputs() {
    let model = triangular();
    let sys = GaitSystem::new(&model).unwrap();
    let red = ReducedModel::new(&model, &sys, 8, &BasisKind::Modal).unwrap();
    let plant = red.plant(&model, &[]);
    let g = gait(&model, 8.0);
    let forcing = Forcing::from_drive(&Drive::new(8.0, g.z(), 1.0));
    let opts = PeriodicOptions::default();
    let e = periodic_plant_state(&plant, &[vec![1.0; 3]], &forcing, &Start::Rest, &opts).unwrap_err();
    assert!(matches!(e, PeriodicError::Invalid(_)) && e.to_string().contains("R = 8"), "{e}");
    let short = Forcing::from_drive(&Drive::new(8.0, g.z()[..3].to_vec(), 1.0));
    let e = periodic_plant_state(&plant, &[], &short, &Start::Rest, &opts).unwrap_err();
    assert!(matches!(e, PeriodicError::Invalid(_)), "{e}");
    let e = periodic_plant_state(&plant, &[], &forcing, &Start::Shape(vec![]), &opts).unwrap_err();
    assert!(matches!(e, PeriodicError::Invalid(_)), "{e}");
}

/// The threads change where the Floquet analysis runs (beside the last Newton steps), not
/// what it finds: one thread and two give the same state and multipliers to the bit.
#[test]
fn one_thread_and_two_give_the_same_periodic_state() {
    let model = triangular();
    let g = gait(&model, 8.0);
    let forcing = Forcing::from_drive(&Drive::new(g.omega, g.z(), 0.5));
    let solve = |threads: usize| {
        let opts = PeriodicOptions { threads, ..PeriodicOptions::default() };
        periodic_state(ModelKind::Nonlinear, &model, &forcing, &Start::Shape(g.theta.theta()), &opts).unwrap()
    };
    let (one, two) = (solve(1), solve(2));
    assert!(one.residual < RESIDUAL, "residual {}", one.residual);
    // the analysis ran at an iterate before the state: the case where the threads differ
    assert!(
        one.floquet_iterate > 0 && one.floquet_iterate < one.iterations,
        "{} of {}",
        one.floquet_iterate,
        one.iterations
    );
    assert_eq!(one.state, two.state);
    assert_eq!(one.floquet_leading, two.floquet_leading);
    assert_eq!(one.period_evaluations, two.period_evaluations);
}

/// At the paper's 200 steps per period the midpoint rule's largest Floquet multiplier on the
/// Theorem-1 gait at w = 4 belongs to the rule (lattice modes it leaves undamped), not to the
/// equations: twice the steps take it down to what the L-stable rule finds at 200. This is
/// why the nonlinear periodic state defaults to `sdirk2` (docs/simulate.md#which-rule-for-a-periodic-state).
#[test]
fn the_midpoint_rules_largest_multiplier_at_200_steps_is_the_rules() {
    use wing_runtime::simulate::Scheme;
    let model = triangular();
    let g = gait(&model, 4.0);
    let forcing = Forcing::from_drive(&Drive::new(g.omega, g.z(), 1.0));
    let solve = |scheme: Scheme, steps_per_period: usize| {
        let opts = PeriodicOptions { scheme, steps_per_period, ..PeriodicOptions::default() };
        let p = periodic_state(ModelKind::Nonlinear, &model, &forcing, &Start::Shape(g.theta.theta()), &opts)
            .unwrap_or_else(|e| panic!("{scheme} {steps_per_period}: {e}"));
        assert!(p.residual < RESIDUAL, "{scheme} {steps_per_period}: {p:?}");
        p
    };
    let sdirk = solve(Scheme::Sdirk2, 200);
    let (mid, mid_fine) = (solve(Scheme::Midpoint, 200), solve(Scheme::Midpoint, 400));
    // the midpoint rule at 200 steps needs nearly all of its Arnoldi steps (its unresolved
    // modes crowd below the largest); the two compared multipliers must have converged
    assert!(sdirk.floquet_converged && mid_fine.floquet_converged, "{sdirk:?} {mid_fine:?}");
    eprintln!(
        "largest multipliers: sdirk2 {} midpoint {} (200 steps), {} (400 steps)",
        sdirk.floquet_max, mid.floquet_max, mid_fine.floquet_max
    );
    // measured 0.6579, 0.8243 and 0.6580
    assert!((mid_fine.floquet_max - sdirk.floquet_max).abs() < 2e-3, "the equations' multiplier");
    assert!(mid.floquet_max > sdirk.floquet_max + 0.1, "the rule's multiplier");
    // the states agree to the rules' second-order accuracy
    let (a, b) = (mid.forward_velocity(), sdirk.forward_velocity());
    assert!((a / b - 1.0).abs() < 1e-4, "midpoint {a} m/s, sdirk2 {b} m/s");
}
