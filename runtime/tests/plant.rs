//! The reduced plant stepper against the full-coordinate reduced simulation (mean speed
//! with the R = 24 gait basis; the whole time series with the full basis), and the
//! state-space export against an independent fine RK4 of the continuous linear system.

use faer::c64;
use nalgebra::{DMatrix, DVector};
use wing_runtime::gait::{solve_at, Branch, Cost, GaitSystem, Method};
use wing_runtime::reduce::{simulate_plant, state_space, BasisKind, OutputKind, Plant, ReducedModel};
use wing_runtime::simulate::{simulate_reduced, Drive, SimOptions};
use wing_runtime::BilinearModel;
use wing_testkit::Rng;

fn model(name: &str) -> BilinearModel {
    wing_models::bilinear(name).expect("a paper model")
}

/// The optimal input at `w` of the full model (effort, the better branch).
fn optimal_z(sys: &GaitSystem, w: f64) -> Vec<c64> {
    let branch = if sys.symmetry.is_some() { Branch::Symmetric } else { Branch::Full };
    let p = solve_at(sys, w, &Cost::effort(), branch, Method::Auto).expect("solves");
    assert!(p.gamma.is_some(), "feasible at w = {w}");
    p.z
}

fn run_both(m: &BilinearModel, red: &ReducedModel, drive: &Drive, opts: &SimOptions) -> (f64, f64, f64, f64) {
    let plant = Plant::new(red.plant(m, &[])).expect("a valid plant");
    let lift = red.plant_lift(m, None).expect("lift rows");
    let a = simulate_plant(&plant, &lift, drive, opts).expect("plant run");
    let b = simulate_reduced(m, drive, opts).expect("full-coordinate run");
    let vmax = b.series.forward_velocity.iter().fold(0.0f64, |x, y| x.max(y.abs()));
    let dv =
        a.series.forward_velocity.iter().zip(&b.series.forward_velocity).fold(0.0f64, |x, (p, q)| x.max((p - q).abs()));
    let zmax = b.series.mass_z.iter().flatten().fold(0.0f64, |x, y| x.max(y.abs()));
    let dz = a
        .series
        .mass_z
        .iter()
        .flatten()
        .zip(b.series.mass_z.iter().flatten())
        .fold(0.0f64, |x, (p, q)| x.max((p - q).abs()));
    assert!(a.energy.relative_residual < 1e-9, "plant energy balance {:e}", a.energy.relative_residual);
    (a.mean_velocity, b.mean_velocity, dv / vmax, dz / zmax)
}

/// Relative gap of the mean speed the reduced equations reach with the plant (R = 24 gait
/// basis) and on the full coordinates: the reduction's error, within the reduction's speed
/// target of 1 %.
const R24_SPEED_TOL: f64 = 1e-2;

#[test]
fn the_r24_plant_swims_at_the_full_coordinate_reduced_speed() {
    let m = model("triangular");
    let sys = GaitSystem::new(&m).expect("system");
    let drive = Drive::new(4.0, optimal_z(&sys, 4.0), 1.0);
    let opts = SimOptions { periods: 20, initial_forward_velocity: m.parts.v_y, ..SimOptions::default() };
    // enriched at the drive's frequency (what `simulate --modes` builds), and at three
    for omegas in [vec![4.0], vec![4.0, 8.0, 39.88]] {
        let kind = BasisKind::Gait { extra: 14, omegas: omegas.clone() };
        let red = ReducedModel::new(&m, &sys, 24, &kind).expect("reduced");
        let (v_plant, v_full, _, _) = run_both(&m, &red, &drive, &opts);
        let rel = v_plant / v_full - 1.0;
        eprintln!("w = 4, 20 periods, basis at {omegas:?}: plant R = 24 {v_plant:.7e}, full {v_full:.7e}, {rel:+.2e}");
        assert!(rel.abs() < R24_SPEED_TOL, "R = 24 plant {v_plant} vs full-coordinate {v_full}");
    }
}

#[test]
fn with_the_full_basis_the_plant_is_the_full_coordinate_simulation() {
    let m = model("high_aspect_single");
    let sys = GaitSystem::new(&m).expect("system");
    let red = ReducedModel::new(&m, &sys, m.n_theta(), &BasisKind::Modal).expect("full basis");
    let drive = Drive::new(8.0, optimal_z(&sys, 8.0), 1.0);
    let opts = SimOptions { periods: 2, steps_per_period: 60, average_periods: 1, ..SimOptions::default() };
    let (v_plant, v_full, dv, dz) = run_both(&m, &red, &drive, &opts);
    eprintln!("full basis: mean speed {v_plant:e} vs {v_full:e}; series max differences {dv:.1e} (v), {dz:.1e} (z)");
    // the full-coordinate simulator stops its Newton iteration at 1e-10 relative
    assert!(dv < 1e-8 && dz < 1e-8, "v {dv:e}, z {dz:e}");
}

/// `x(dt)` of `x' = Ac x + Bc u` (u constant) by `n` RK4 steps.
fn rk4(ac: &DMatrix<f64>, bc: &DMatrix<f64>, x0: &DVector<f64>, u: &DVector<f64>, dt: f64, n: usize) -> DVector<f64> {
    let f = |x: &DVector<f64>| ac * x + bc * u;
    let h = dt / n as f64;
    let mut x = x0.clone();
    for _ in 0..n {
        let k1 = f(&x);
        let k2 = f(&(&x + &k1 * (h / 2.0)));
        let k3 = f(&(&x + &k2 * (h / 2.0)));
        let k4 = f(&(&x + &k3 * h));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    x
}

#[test]
fn the_zero_order_hold_model_matches_a_fine_rk4_and_c_picks_what_it_claims() {
    let m = model("triangular");
    let sys = GaitSystem::new(&m).expect("system");
    let red = ReducedModel::new(&m, &sys, 16, &BasisKind::Modal).expect("reduced");
    let dt = 0.01;
    let ss = state_space(&red, &m, m.parts.v_y, dt).expect("state space");
    let (nx, nu, r) = (ss.a.nrows(), ss.b.ncols(), red.r());
    assert_eq!((nx, nu), (2 * r + 1, m.n_inputs()));
    let mut rng = Rng::new(11);
    let x0 = DVector::from_fn(nx, |_, _| 1e-3 * rng.symmetric());
    let u = DVector::from_fn(nu, |_, _| 1e-4 * rng.symmetric());
    let want = rk4(&ss.a_continuous, &ss.b_continuous, &x0, &u, dt, 4000);
    let got = &ss.a * &x0 + &ss.b * &u;
    let err = (&got - &want).amax() / want.amax();
    eprintln!("ZOH against RK4 (4000 steps over dt = {dt} s): {err:.1e} relative");
    assert!(err < 1e-9, "{err:e}");
    // the speed row decays as m_t v' = -a_y v and takes no input
    let decay = (-m.a_y / m.parts.m_t * dt).exp();
    assert!((ss.a[(nx - 1, nx - 1)] - decay).abs() < 1e-14 && ss.b.row(nx - 1).amax() == 0.0);
    // C on a state: the lifted shape through the full model's B^T and the basis rows
    let v = &red.basis.vectors;
    let theta: Vec<f64> = (0..m.n_theta()).map(|i| (0..r).map(|j| v[(i, j)] * x0[j]).sum()).collect();
    let y = &ss.c * &x0;
    for (row, kind) in ss.outputs.iter().enumerate() {
        let expect = match *kind {
            OutputKind::ForwardVelocity => x0[nx - 1],
            OutputKind::JointAngle(j) => {
                (0..m.n_theta()).map(|i| sys.dense.as_ref().expect("small model").b[(i, j)] * theta[i]).sum()
            }
            OutputKind::Deflection(i) => theta[i],
        };
        assert!((y[row] - expect).abs() <= 1e-12 * (1e-3 + expect.abs()), "row {row} {kind:?}: {} vs {expect}", y[row]);
    }
    let n_defl = ss.outputs.iter().filter(|o| matches!(o, OutputKind::Deflection(_))).count();
    assert_eq!(ss.outputs.len(), 1 + nu + n_defl);
    assert!(n_defl >= 2, "each wing's root and tip");
    assert!(state_space(&red, &m, m.parts.v_y, 0.0).is_err() && state_space(&red, &m, m.parts.v_y, -1.0).is_err());
}
