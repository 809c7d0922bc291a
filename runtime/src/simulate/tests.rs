//! Checks of the three integrators on small hand-built lattices.

use super::*;
use crate::bilinear::BilinearParts;
use crate::nonlinear::NonlinearModel;
use crate::sparse::{ComMatrix, ComRows, Csc};
use wing_testkit::{lattice_geometry, LatticeSpec};

/// TEST ONLY: a bilinear model (7) from central finite differences of the nonlinear
/// oracle at theta = 0 (plain dense cores, no zeta structure). Stands in for the
/// compiler's symbolic derivation in these unit tests.
fn fd_bilinear(geometry: &Geometry, v_y: f64) -> BilinearModel {
    let nl = NonlinearModel::new(geometry);
    let nt = nl.n_theta();
    let nr = nl.n_r();
    let nq = nl.n_q();
    let zero = vec![0.0; nt];
    let block = |full: &[f64]| -> Vec<f64> {
        let mut out = vec![0.0; nt * nt];
        for a in 0..nt {
            out[a * nt..(a + 1) * nt].copy_from_slice(&full[a * nq..a * nq + nt]);
        }
        out
    };
    let j0 = ComMatrix::from_dense(nt, &block(&nl.inertia(&zero)));
    let d = ComMatrix::from_dense(nt, &block(&nl.damping(&zero)));
    let k = ComMatrix::from_dense(nt, &nl.stiffness());
    let b = Csc::from_dense(nt, nl.n_inputs(), &nl.input_matrix());
    let mut l0 = nl.damping_theta_r(&zero);
    l0.extend(vec![0.0; nr]);
    let l0 = ComRows { core: Csc::from_dense(nt + 1, nr, &l0) };
    let eps = 1e-6;
    let shifted = |a: usize, s: f64| {
        let mut t = zero.clone();
        t[a] += s;
        t
    };
    let mut l1 = vec![vec![0.0; nt * nt]; nr];
    for bcol in 0..nt {
        let p = nl.damping_theta_r(&shifted(bcol, eps));
        let m = nl.damping_theta_r(&shifted(bcol, -eps));
        for c in 0..nr {
            for a in 0..nt {
                l1[c][a * nt + bcol] = (p[a * nr + c] - m[a * nr + c]) / (2.0 * eps);
            }
        }
    }
    let r0 = nl.damping_rr(&zero);
    let mut r_grad = vec![vec![0.0; nt]; nr * nr];
    for a in 0..nt {
        let p = nl.damping_rr(&shifted(a, eps));
        let m = nl.damping_rr(&shifted(a, -eps));
        for (e, row) in r_grad.iter_mut().enumerate() {
            row[a] = (p[e] - m[e]) / (2.0 * eps);
        }
    }
    let he = 1e-4;
    let mut r_hess = vec![vec![0.0; nt * nt]; nr * nr];
    for a in 0..nt {
        for bb in a..nt {
            let at = |sa: f64, sb: f64| {
                let mut t = zero.clone();
                t[a] += sa;
                t[bb] += sb;
                nl.damping_rr(&t)
            };
            let (pp, pm, mp, mm) = (at(he, he), at(he, -he), at(-he, he), at(-he, -he));
            for e in 0..nr * nr {
                let v = (pp[e] - pm[e] - mp[e] + mm[e]) / (4.0 * he * he);
                r_hess[e][a * nt + bb] = v;
                r_hess[e][bb * nt + a] = v;
            }
        }
    }
    let mut mu = nl.mu().to_vec();
    mu.resize(nt, 0.0);
    let parts = BilinearParts {
        name: "fd-test".into(),
        geometry: geometry.clone(),
        mu,
        m_t: nl.total_mass(),
        v_y,
        j0,
        k,
        d,
        b,
        l0,
        l1: l1.iter().map(|m| ComMatrix::from_dense(nt, m)).collect(),
        r0,
        r_grad,
        r_hess: r_hess.iter().map(|m| ComMatrix::from_dense(nt, m)).collect(),
    };
    BilinearModel::new(parts).expect("y is free")
}

/// A travelling-wave input: every spanwise joint of row k gets phase -pi k / n_chord
/// (mirrored wings flap in phase), amplitude `amp`.
fn wave_input(g: &Geometry, amp: f64) -> Vec<Complex64> {
    g.actuated_joints()
        .iter()
        .map(|&j| {
            let row = g.masses[g.joints[j].mass].row as f64;
            Complex64::from_polar(amp, -std::f64::consts::PI * row / 4.0)
        })
        .collect()
}

fn small_spec() -> LatticeSpec {
    let mut s = LatticeSpec::small(3, 4, true);
    s.k = 0.02;
    s.k_chord = 0.02;
    s
}

fn opts(periods: usize) -> SimOptions {
    SimOptions { periods, steps_per_period: 100, average_periods: 1, ..Default::default() }
}

#[test]
fn zero_input_stays_at_rest() {
    let g = lattice_geometry(&small_spec());
    let bm = fd_bilinear(&g, 0.08);
    let drive = Drive::new(20.0, vec![Complex64::new(0.0, 0.0); bm.n_inputs()], 1.0);
    for kind in [ModelKind::Reduced, ModelKind::Bilinear, ModelKind::Nonlinear] {
        let r = simulate(kind, &bm, &drive, &opts(2)).expect("simulates");
        assert!(r.series.mass_z.iter().flatten().all(|z| *z == 0.0), "{kind}: shape moved");
        assert!(r.series.velocity.iter().flatten().all(|v| *v == 0.0), "{kind}: body moved");
        assert!(r.series.orientation.iter().flatten().all(|v| *v == 0.0), "{kind}: body turned");
        assert_eq!(r.energy.actuator_work, 0.0);
    }
}

#[test]
fn the_observer_hears_the_setup_then_every_period_and_changes_nothing() {
    let g = lattice_geometry(&small_spec());
    let bm = fd_bilinear(&g, 0.08);
    let drive = Drive::new(20.0, wave_input(&g, 2e-3), 1.0);
    for kind in [ModelKind::Reduced, ModelKind::Bilinear, ModelKind::Nonlinear] {
        for scheme in [Scheme::Midpoint, Scheme::Sdirk2] {
            let o = SimOptions { scheme, record_every: 7, ..opts(3) };
            let mut heard = Vec::new();
            let observed = simulate_observed(kind, &bm, &drive, &o, &mut |p| heard.push(p)).expect("simulates");
            let expected = vec![
                SimProgress::SetUp,
                SimProgress::Period { done: 1, of: 3 },
                SimProgress::Period { done: 2, of: 3 },
                SimProgress::Period { done: 3, of: 3 },
            ];
            assert_eq!(heard, expected, "{kind} {scheme:?}");
            assert_eq!(observed, simulate(kind, &bm, &drive, &o).expect("simulates"), "{kind} {scheme:?}");
        }
    }
    // a run refused before its setup reports nothing
    let mut heard = Vec::new();
    let bad = SimOptions { periods: 0, ..opts(3) };
    assert!(simulate_observed(ModelKind::Bilinear, &bm, &drive, &bad, &mut |p| heard.push(p)).is_err());
    assert!(heard.is_empty());
}

#[test]
fn energy_balance_closes() {
    let g = lattice_geometry(&small_spec());
    let bm = fd_bilinear(&g, 0.08);
    let drive = Drive::new(20.0, wave_input(&g, 2e-3), 1.0);
    for kind in [ModelKind::Reduced, ModelKind::Bilinear] {
        let r = simulate(kind, &bm, &drive, &opts(3)).expect("simulates");
        assert!(r.energy.actuator_work > 0.0);
        // midpoint rule with a quadratic stored energy: exact up to the Newton tolerance
        assert!(r.energy.relative_residual < 1e-9, "{kind}: {:?}", r.energy);
    }
    // the nonlinear stored energy is not quadratic: second-order accurate, so the residual
    // must be small and fall about fourfold when the step is halved
    let mut res = Vec::new();
    for spp in [100, 200] {
        let o = SimOptions { steps_per_period: spp, ..opts(3) };
        let r = simulate(ModelKind::Nonlinear, &bm, &drive, &o).expect("simulates");
        assert!(r.energy.actuator_work > 0.0);
        res.push(r.energy.relative_residual);
    }
    assert!(res[0] < 1e-3, "{res:?}");
    assert!(res[1] < res[0] / 3.0, "energy residual not second order: {res:?}");
}

#[test]
fn reduced_equals_bilinear_for_symmetric_y_only_model() {
    // with rotation fixed and only y free, a symmetric model has L(0) e_y = 0 and g = 0,
    // so (7) and (10) are the same equations
    let mut spec = small_spec();
    spec.rotation_free = false;
    spec.free_axes = [false, true, false];
    let g = lattice_geometry(&spec);
    let bm = fd_bilinear(&g, 0.08);
    let drive = Drive::new(20.0, wave_input(&g, 2e-3), 1.0);
    let a = simulate(ModelKind::Reduced, &bm, &drive, &opts(3)).expect("reduced");
    let b = simulate(ModelKind::Bilinear, &bm, &drive, &opts(3)).expect("bilinear");
    let vmax = b.series.forward_velocity.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(vmax > 0.0);
    for (x, y) in a.series.forward_velocity.iter().zip(&b.series.forward_velocity) {
        assert!((x - y).abs() <= 1e-7 * vmax, "{x} vs {y}");
    }
    assert!((a.mean_velocity - b.mean_velocity).abs() <= 1e-7 * vmax);
}

#[test]
fn nonlinear_approaches_bilinear_at_small_amplitude() {
    let g = lattice_geometry(&small_spec());
    let bm = fd_bilinear(&g, 0.08);
    let mut rel = Vec::new();
    for s in [0.5, 0.25] {
        let drive = Drive::new(20.0, wave_input(&g, 4e-3), s);
        let b = simulate(ModelKind::Bilinear, &bm, &drive, &opts(3)).expect("bilinear");
        let n = simulate(ModelKind::Nonlinear, &bm, &drive, &opts(3)).expect("nonlinear");
        assert!(b.mean_velocity.abs() > 0.0);
        rel.push((n.mean_velocity - b.mean_velocity).abs() / b.mean_velocity.abs());
    }
    // relative difference falls at least linearly with the amplitude
    assert!(rel[1] <= 0.55 * rel[0], "relative differences {rel:?}");
}

#[test]
fn rotation_fixed_matches_rotation_free_with_locked_body() {
    // a body with enormous inertia does not turn: the rotation-free model, restricted
    // to that motion, is the rotation-fixed one
    let mut spec = small_spec();
    spec.jitter = 0.1;
    let mut free = lattice_geometry(&spec);
    for j in &mut free.body.inertia {
        *j *= 1e10;
    }
    spec.rotation_free = false;
    let fixed = lattice_geometry(&spec);
    let drive = Drive::new(20.0, wave_input(&fixed, 3e-3), 1.0);
    let a = simulate_nonlinear(&free, &drive, &opts(2)).expect("free");
    let b = simulate_nonlinear(&fixed, &drive, &opts(2)).expect("fixed");
    let ang = a.series.orientation.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(ang < 1e-9, "locked body turned by {ang}");
    let zmax = b.series.mass_z.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(zmax > 1e-5);
    for (ra, rb) in a.series.mass_z.iter().zip(&b.series.mass_z) {
        for (x, y) in ra.iter().zip(rb) {
            assert!((x - y).abs() <= 1e-6 * zmax, "{x} vs {y}");
        }
    }
    let vmax = b.series.velocity.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for (va, vb) in a.series.velocity.iter().zip(&b.series.velocity) {
        for c in 0..3 {
            assert!((va[c] - vb[c]).abs() <= 1e-6 * vmax);
        }
    }
}

#[test]
fn bad_inputs_are_errors() {
    let g = lattice_geometry(&small_spec());
    let bm = fd_bilinear(&g, 0.08);
    let short = Drive::new(20.0, vec![Complex64::new(1.0, 0.0); 2], 1.0);
    assert!(matches!(simulate(ModelKind::Bilinear, &bm, &short, &opts(2)), Err(SimError::Invalid(_))));
    let neg = Drive::new(-1.0, wave_input(&g, 1e-3), 1.0);
    assert!(matches!(simulate(ModelKind::Nonlinear, &bm, &neg, &opts(2)), Err(SimError::Invalid(_))));
    let ok = Drive::new(20.0, wave_input(&g, 1e-3), 1.0);
    let bad = SimOptions { average_periods: 5, ..opts(2) };
    assert!(matches!(simulate(ModelKind::Reduced, &bm, &ok, &bad), Err(SimError::Invalid(_))));
    // a step count that would wrap, or one past the bound, is refused before any work
    for (periods, steps_per_period) in [(usize::MAX / 2, 4), (2, MAX_STEPS / 2 + 1)] {
        let huge = SimOptions { periods, steps_per_period, average_periods: 1, ..opts(2) };
        let Err(SimError::Invalid(msg)) = simulate(ModelKind::Bilinear, &bm, &ok, &huge) else {
            panic!("{periods} x {steps_per_period} steps were accepted")
        };
        assert!(msg.contains("steps a run may take"), "{msg}");
    }
}

#[test]
fn a_diverging_nonlinear_run_blames_the_nonlinear_model() {
    let g = lattice_geometry(&small_spec());
    let bm = fd_bilinear(&g, 0.08);
    // torques a million times the linear regime's, with a coarse step: no midpoint step converges
    let drive = Drive::new(20.0, wave_input(&g, 1e3), 1.0);
    let coarse = SimOptions { steps_per_period: 8, ..opts(2) };
    let err = simulate(ModelKind::Nonlinear, &bm, &drive, &coarse).expect_err("diverges");
    assert_eq!(err.model(), Some(ModelKind::Nonlinear), "{err}");
    let msg = err.to_string();
    assert!(msg.contains("nonlinear") && !msg.contains("Q(theta)"), "{msg}");
}

/// The state at the end of a run: the last recorded shape and velocities.
fn final_state(r: &SimResult) -> Vec<f64> {
    let mut out = r.series.mass_z.last().expect("recorded").clone();
    out.extend(r.series.velocity.last().expect("recorded"));
    out.extend(r.series.orientation.last().expect("recorded"));
    out
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn sdirk2_converges_to_second_order_to_the_same_motion_as_the_midpoint_rule() {
    let g = lattice_geometry(&small_spec());
    let bm = fd_bilinear(&g, 0.08);
    let drive = Drive::new(20.0, wave_input(&g, 2e-3), 1.0);
    for kind in [ModelKind::Reduced, ModelKind::Bilinear, ModelKind::Nonlinear] {
        // the reference: the midpoint rule at a step far below either scheme's error
        let fine = SimOptions { steps_per_period: 3200, ..opts(2) };
        let reference = final_state(&simulate(kind, &bm, &drive, &fine).expect("reference"));
        let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(scale > 0.0);
        let mut errors = Vec::new();
        for spp in [50, 100, 200] {
            let o = SimOptions { steps_per_period: spp, scheme: Scheme::Sdirk2, ..opts(2) };
            let r = simulate(kind, &bm, &drive, &o).expect("sdirk2 simulates");
            errors.push(max_diff(&final_state(&r), &reference) / scale);
        }
        eprintln!("{kind}: sdirk2 errors at 50, 100, 200 steps per period: {errors:?}");
        assert!(errors[2] < 1e-2, "{kind}: {errors:?}");
        assert!(errors[1] < errors[0] / 3.0 && errors[2] < errors[1] / 3.0, "{kind}: not second order: {errors:?}");
    }
}

#[test]
fn sdirk2_energy_balance_closes_to_its_accuracy() {
    let g = lattice_geometry(&small_spec());
    let bm = fd_bilinear(&g, 0.08);
    let drive = Drive::new(20.0, wave_input(&g, 2e-3), 1.0);
    let mut res = Vec::new();
    for spp in [100, 200] {
        let o = SimOptions { steps_per_period: spp, scheme: Scheme::Sdirk2, ..opts(3) };
        let r = simulate(ModelKind::Bilinear, &bm, &drive, &o).expect("simulates");
        assert!(r.energy.actuator_work > 0.0);
        res.push(r.energy.relative_residual);
    }
    assert!(res[0] < 1e-2, "{res:?}");
    assert!(res[1] < res[0] / 3.0, "energy residual not second order: {res:?}");
}

#[test]
fn sdirk2_damps_the_modes_it_does_not_resolve_and_the_midpoint_rule_does_not() {
    // stiff joints and few steps: most lattice modes have w_k h >> 1
    let mut spec = small_spec();
    spec.k = 2.0;
    spec.k_chord = 2.0;
    let g = lattice_geometry(&spec);
    let bm = fd_bilinear(&g, 0.08);
    let period = 2.0 * std::f64::consts::PI / 4.0;
    let moduli = |scheme: Scheme| -> Vec<f64> {
        let map = PeriodMap::with_scheme(ModelKind::Bilinear, &bm, (period, 16), 1e-14, scheme).expect("map");
        let mono = map.linearized_monodromy(0.0);
        let eig = crate::periodic::eigenvalues(&mono).expect("the monodromy matrix's eigenvalues");
        let mut m: Vec<f64> = eig.iter().map(|z| z.norm()).collect();
        m.sort_by(|a, b| b.total_cmp(a));
        m
    };
    let (mid, sdirk) = (moduli(Scheme::Midpoint), moduli(Scheme::Sdirk2));
    // the rigid body's neutral multipliers are 1 in both; the slow ones are the rest above 0.5
    let slow = |m: &[f64]| -> Vec<f64> { m.iter().copied().filter(|&x| x > 0.5 && (x - 1.0).abs() > 1e-9).collect() };
    let (slow_mid, slow_sdirk) = (slow(&mid), slow(&sdirk));
    eprintln!("slow multipliers: midpoint {}, sdirk2 {} ({slow_sdirk:?})", slow_mid.len(), slow_sdirk.len());
    // the midpoint rule keeps dozens of unresolved lattice modes nearly undamped ...
    assert!(slow_mid.len() >= 20, "the test needs unresolved modes: {mid:?}");
    assert!(slow_mid.iter().filter(|&&x| x > 0.999).count() >= 20, "{mid:?}");
    // ... sdirk2 damps them to nothing and keeps the resolved ones, which both rules agree on
    assert!(slow_sdirk.len() <= 5, "sdirk2 {sdirk:?}");
    for m in &slow_sdirk {
        assert!(slow_mid.iter().any(|x| (x - m).abs() <= 1e-4 * m), "{m} is not a midpoint multiplier: {mid:?}");
    }
    assert!(sdirk.iter().filter(|&&x| x < 1e-6).count() >= 20, "{sdirk:?}");
}

/// The step matrices (inertia, damping and stiffness, without the advection terms) are
/// symmetric positive definite, so they are factored by Cholesky, also for a model that
/// swims forward (`v_y` non-zero, whose advection the iteration handles).
#[test]
fn the_step_matrices_are_factored_by_cholesky() {
    let g = lattice_geometry(&small_spec());
    let bm = fd_bilinear(&g, 0.08);
    assert!(bm.parts.v_y != 0.0 && bm.parts.geometry.y_index().is_some());
    let full = full::Full::new(NonlinearModel::new(&g), 0.01).expect("factors");
    assert!(full.is_simplicial_cholesky());
    let bil = bilinear::Bilinear::new(&bm, 0.01).expect("factors");
    assert!(bil.is_simplicial_cholesky());
    let red = reduced::Reduced::new(&bm, 0.01).expect("factors");
    assert!(red.is_simplicial_cholesky());
}

/// The public step matrix: symmetric, one point per mass, and its `h^2` part is the joints'
/// stiffness, checked against central differences of the nonlinear joint forces at rest.
#[test]
fn the_step_matrix_is_the_mass_drag_and_stiffness_part_of_the_newton_matrix() {
    let g = lattice_geometry(&small_spec());
    let nl = NonlinearModel::new(&g);
    let (n, nt, nq) = (nl.n_masses(), nl.n_theta(), nl.n_q());
    let dense = |h: f64| {
        let m = step_matrix(&g, h);
        assert_eq!((m.size, m.points.len()), (nq, n));
        let mut a = vec![0.0; nq * nq];
        for (r, c, v) in m.triplets {
            a[r * nq + c] += v;
        }
        a
    };
    let h = 0.01;
    let (s0, s1, s2) = (dense(0.0), dense(h), dense(2.0 * h));
    let eps = 1e-7;
    let (mut worst, mut largest) = (0.0f64, 0.0f64);
    for b in 0..nt {
        let mut plus = vec![0.0; nt];
        plus[b] = eps;
        let minus: Vec<f64> = plus.iter().map(|v| -v).collect();
        let (fp, fm) = (nl.stiffness_mul(&plus), nl.stiffness_mul(&minus));
        for a in 0..nq {
            assert_eq!(s1[a * nq + b], s1[b * nq + a], "symmetric");
            // S(h) = M + (h/2) D + (h^2/4) K, so S(2h) - 2 S(h) + S(0) = (h^2/2) K
            let k = (s2[a * nq + b] - 2.0 * s1[a * nq + b] + s0[a * nq + b]) / (0.5 * h * h);
            let fd = if a < nt { (fp[a] - fm[a]) / (2.0 * eps) } else { 0.0 };
            worst = worst.max((k - fd).abs());
            largest = largest.max(fd.abs());
        }
    }
    assert!(largest > 0.0 && worst <= 1e-6 * largest, "K off by {worst} of {largest}");
    assert!((0..nq).all(|i| s0[i * nq + i] > 0.0), "the mass part is positive");
}

/// The stopping rule leaves each step's error within the tolerance: after every accepted
/// step one more Newton correction (which the run does not take) measures the error left,
/// and it is at most the tolerance, for every model and both rules, at the default
/// tolerance and at a tight one.
#[test]
fn each_accepted_step_leaves_an_error_within_the_tolerance() {
    let g = lattice_geometry(&small_spec());
    let bm = fd_bilinear(&g, 0.08);
    let drive = Drive::new(20.0, wave_input(&g, 4e-3), 1.0);
    for kind in [ModelKind::Reduced, ModelKind::Bilinear, ModelKind::Nonlinear] {
        for scheme in [Scheme::Midpoint, Scheme::Sdirk2] {
            for newton_tol in [1e-8, 1e-9, 1e-10] {
                let o = SimOptions { scheme, newton_tol, ..opts(3) };
                stepper::audit::WORST.with(|w| w.set(Some(0.0)));
                let run = simulate(kind, &bm, &drive, &o);
                let worst = stepper::audit::WORST.with(|w| w.replace(None)).expect("audited");
                run.expect("simulates");
                assert!(
                    worst <= 1.0,
                    "{kind} {scheme:?} at {newton_tol:e}: an accepted step left {worst} x the tolerance"
                );
            }
        }
    }
}

/// Reusing the Newton matrix changes only the iterations, not the solution: a nonlinear run
/// with the default reuse ends where one that refreshes at every step does (to the Newton
/// tolerance), with fewer matrices prepared.
#[test]
fn newton_matrix_reuse_changes_the_iterations_not_the_motion() {
    let g = lattice_geometry(&small_spec());
    let bm = fd_bilinear(&g, 0.08);
    let drive = Drive::new(20.0, wave_input(&g, 4e-3), 1.0);
    let tight = SimOptions { newton_tol: 1e-13, ..opts(3) };
    let reused = simulate(ModelKind::Nonlinear, &bm, &drive, &tight).expect("reused");
    let fresh =
        simulate(ModelKind::Nonlinear, &bm, &drive, &SimOptions { jacobian_reuse: 1, ..tight.clone() }).expect("fresh");
    let steps = 3 * tight.steps_per_period;
    assert_eq!(fresh.newton_refreshes, steps);
    assert!(reused.newton_refreshes < steps / 2, "{} refreshes in {steps} steps", reused.newton_refreshes);
    let (a, b) = (final_state(&reused), final_state(&fresh));
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(max_diff(&a, &b) <= 1e-9 * scale, "{} against {scale}", max_diff(&a, &b));
    assert!((reused.mean_velocity / fresh.mean_velocity - 1.0).abs() < 1e-9);
}

/// A period that follows a nearby period's recorded trajectory ends where a plain one does
/// (to the step tolerance) with fewer Newton iterations, for every model and both rules; the
/// recording holds one increment per implicit solve.
#[test]
fn a_period_near_a_recorded_one_ends_where_a_plain_one_does() {
    let g = lattice_geometry(&small_spec());
    let bm = fd_bilinear(&g, 0.08);
    let drive = Drive::new(20.0, wave_input(&g, 4e-3), 1.0);
    let input = |t: f64| drive.input(t);
    for kind in [ModelKind::Reduced, ModelKind::Bilinear, ModelKind::Nonlinear] {
        for scheme in [Scheme::Midpoint, Scheme::Sdirk2] {
            let steps = 60;
            let mut map = PeriodMap::with_scheme(kind, &bm, (drive.period(), steps), 1e-13, scheme).expect("map");
            // a state on the way to the periodic one: two periods from a moving start
            let mut x = vec![0.0; map.state_len()];
            x[map.state_len() - 2] = 0.05;
            for _ in 0..2 {
                x = map.apply(&x, &input).expect("period").state;
            }
            let (_, path) = map.apply_recorded(&x, &input).expect("recorded period");
            assert_eq!(path.len(), steps * scheme.stages(), "{kind} {scheme:?}");
            let xp: Vec<f64> =
                x.iter().enumerate().map(|(i, v)| v + 1e-7 * (1.0 + (i % 5) as f64) * v.abs().max(1e-3)).collect();
            let plain = map.apply(&xp, &input).expect("plain");
            let near = map.apply_near(&xp, &input, &path).expect("near");
            let scale = plain.state.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let gap = plain.state.iter().zip(&near.state).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(gap <= 1e-10 * scale, "{kind} {scheme:?}: ends differ by {gap:e} of {scale:e}");
            assert!(
                near.iterations < plain.iterations,
                "{kind} {scheme:?}: {} iterations near, {} plain",
                near.iterations,
                plain.iterations
            );
            // from the very state it was recorded from, every solve starts at its own
            // converged increment, one correction from done (a wrong stage or step index
            // would start it elsewhere)
            let same = map.apply_near(&x, &input, &path).expect("same start");
            let plain_same = map.apply(&x, &input).expect("plain");
            // measured: 1.2 to 1.7 iterations per solve following, 4 to 7 plain
            assert!(
                same.iterations <= 2 * path.len() && 2 * same.iterations <= plain_same.iterations,
                "{kind} {scheme:?}: {} iterations following, {} plain, {} solves",
                same.iterations,
                plain_same.iterations,
                path.len()
            );
        }
    }
}
