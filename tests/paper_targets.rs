//! The paper's qualitative targets (docs/model.md#paper-targets-and-calibration), measured on the paper models as the
//! compiler builds them and asserted as what the model gives.
//!
//! - 7.1: the basic gait of the single high- and low-aspect wings: chordwise wave counts
//!   (few for the high-aspect wing, more for the low-aspect one, running head to tail) and
//!   amplitude growing away from the body.
//! - 7.2: the optimal (minimum-effort) gait of the triangular two-wing free-body model at
//!   w = 4 and 8 rad/s: symmetric/antisymmetric fractions, body roll and pitch amplitudes,
//!   phase direction near the body and at the tips; the global optimum over [0.2, 50] rad/s.
//! - 7.3: the stiffness k is calibrated here as docs/model.md#paper-targets-and-calibration says (lowest non-rigid undamped
//!   frequency of the triangular model 4 rad/s, the three rigid rotations skipped by count).
//!   `w^2` is exactly proportional to k (K is linear in the single joint stiffness, J0 does not
//!   depend on it), so `k = k_file (4 / w_1(k_file))^2`; when the model file already carries
//!   the calibrated value this changes nothing.
//!
//! The numbers asserted are the ones this model gives (docs/reproduce.md lists them with the paper's words); they are
//! measured, not tuned.

use wing_runtime::gait::Station;
use wing_runtime::gait::{
    basic_gait, basic_result, optimal_gait, optimal_search, Branch, BranchChoice, Cost, GaitSystem, Method,
    SearchOptions,
};
use wing_runtime::modes::{natural_modes, ModeClass};
use wing_runtime::BilinearModel;

/// Compiles `models/NAME` with the tunable `k` overridden when given.
fn load(name: &str, k: Option<f64>) -> BilinearModel {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models").join(name);
    let model = wing_dsl::compile_file(&path).unwrap_or_else(|e| panic!("{name} does not check: {e:?}"));
    let symbolic = wing_compiler::compile(&model).unwrap_or_else(|e| panic!("{name} does not compile: {e}"));
    let mut params = symbolic.default_params();
    if let Some(k) = k {
        let i = symbolic.tunables.iter().position(|t| t.name == "k").expect("the paper models have a tunable k");
        params[i] = k;
    }
    symbolic.evaluate(&params).unwrap_or_else(|e| panic!("{name} does not evaluate: {e}"))
}

/// The triangular model with k calibrated per docs/model.md#paper-targets-and-calibration, and that k.
fn calibrated_triangular() -> (BilinearModel, f64) {
    let m0 = load("triangular.wing", None);
    let k0 = m0.parts.geometry.joints[0].stiffness;
    assert!(m0.parts.geometry.joints.iter().all(|j| j.stiffness == k0), "one joint stiffness for all joints");
    let w1 = natural_modes(&m0).expect("modes").first_elastic_omega().expect("an elastic mode");
    let k = k0 * (4.0 / w1).powi(2);
    (load("triangular.wing", Some(k)), k)
}

#[test]
fn stiffness_calibration_and_modes() {
    let (m, k) = calibrated_triangular();
    let modes = natural_modes(&m).expect("modes");
    println!("k = {k}");
    assert_eq!(modes.rigid_expected, 3);
    assert_eq!(modes.rigid_detected, 3, "exactly the three rotations are rigid");
    assert!(modes.mirror_symmetric);
    assert!(modes.split_check.expect("split") < 1e-8);
    let elastic: Vec<_> = modes.elastic().take(6).collect();
    for e in &elastic {
        println!("  w = {:.6} rad/s  {:?}", e.omega, e.class);
    }
    assert!((elastic[0].omega - 4.0).abs() < 1e-6);
    let expect = [
        (4.0, ModeClass::Symmetric),
        (7.6858, ModeClass::Antisymmetric),
        (7.7932, ModeClass::Antisymmetric),
        (7.9919, ModeClass::Symmetric),
        (15.927, ModeClass::Symmetric),
        (19.513, ModeClass::Antisymmetric),
    ];
    for (e, (w, class)) in elastic.iter().zip(expect) {
        assert!((e.omega - w).abs() < 2e-3 * w, "mode at {} (expected {w})", e.omega);
        assert_eq!(e.class, Some(class));
    }
}

#[test]
fn basic_gait_wave_counts_of_the_single_wings() {
    let mut waves = Vec::new();
    for name in ["high_aspect_single.wing", "low_aspect_single.wing"] {
        let m = load(name, None);
        let sys = GaitSystem::new(&m).expect("system");
        let bg = basic_gait(&sys).expect("basic gait");
        assert!(bg.eigen_residual < 1e-9);
        let r = basic_result(&sys, &bg, None);
        let root = r.theta.wave_counts.iter().find(|w| w.station == Station::Root).expect("root station").waves;
        let mid = r.theta.wave_counts.iter().find(|w| w.station == Station::Mid).expect("mid station").waves;
        // amplitude away from the body: mean amplitude of each spanwise station
        let g = &sys.geometry;
        let n_span = g.masses.iter().map(|m| m.span_index).max().expect("masses");
        let station_mean = |i: usize| {
            let a: Vec<f64> = r.theta.masses.iter().filter(|m| m.span_index == i).map(|m| m.value.amplitude).collect();
            a.iter().sum::<f64>() / a.len() as f64
        };
        let profile: Vec<f64> = (1..=n_span).map(station_mean).collect();
        println!(
            "{name}: waves root {root} mid {mid}; lambda_o {}; min_omega {}; amplitude by station {profile:?}",
            bg.lambda_o, bg.min_omega
        );
        waves.push((root, mid, profile));
    }
    let (hi, lo) = (&waves[0], &waves[1]);
    // a travelling wave head to tail on both; the low-aspect wing has about twice as many waves
    assert!((hi.0 - 0.3375).abs() < 2e-3 && (hi.1 - 0.3375).abs() < 2e-3, "high aspect: {} {}", hi.0, hi.1);
    assert!((lo.0 - 0.7166).abs() < 2e-3 && (lo.1 - 0.7166).abs() < 2e-3, "low aspect: {} {}", lo.0, lo.1);
    assert!(lo.0 > 2.0 * hi.0);
    for (_, _, profile) in [hi, lo] {
        assert!(profile.windows(2).all(|w| w[1] > w[0]), "amplitude grows away from the body: {profile:?}");
    }
}

#[test]
fn optimal_gaits_of_the_triangular_model() {
    let (m, _) = calibrated_triangular();
    let sys = GaitSystem::new(&m).expect("system");
    let effort = Cost::effort();
    // w = 4: near the first (symmetric) mode
    let g4 = optimal_gait(&sys, 4.0, &effort, BranchChoice::Both, Method::Auto).expect("gait at 4");
    let c4 = g4.checks.as_ref().expect("feasible");
    assert!((c4.z_y_z - 1.0).abs() < 1e-9 && (c4.mean_u_u / g4.gamma.expect("gamma") - 1.0).abs() < 1e-9);
    assert!((c4.speed / sys.v_y - 1.0).abs() < 1e-9);
    let (fs, fa) = (g4.theta.symmetric_fraction.expect("mirror"), g4.theta.antisymmetric_fraction.expect("mirror"));
    let (roll, pitch) = (g4.theta.roll.expect("free"), g4.theta.pitch.expect("free"));
    println!(
        "w=4: gamma {:?} branch {:?} sym {fs} anti {fa} roll {roll} pitch {pitch} waves {:?}",
        g4.gamma, g4.branch, g4.theta.wave_counts
    );
    assert_eq!(g4.branch, Branch::Symmetric);
    assert!(fs > 1.0 - 1e-9 && fa < 1e-9);
    assert!(roll < 1e-9 * pitch, "no roll");
    assert!((pitch - 0.13618).abs() < 1e-3, "body pitch {pitch} rad");
    // the full problem agrees with the better branch
    let b4 = g4.branches.as_ref().expect("branches");
    assert!((b4.gamma_full.expect("full") / b4.gamma_sym.expect("sym") - 1.0).abs() < 1e-9);
    // w = 8: near the second (antisymmetric) mode
    let g8 = optimal_gait(&sys, 8.0, &effort, BranchChoice::Both, Method::Auto).expect("gait at 8");
    let (fs, fa) = (g8.theta.symmetric_fraction.expect("mirror"), g8.theta.antisymmetric_fraction.expect("mirror"));
    let (roll, pitch) = (g8.theta.roll.expect("free"), g8.theta.pitch.expect("free"));
    println!(
        "w=8: gamma {:?} branch {:?} sym {fs} anti {fa} roll {roll} pitch {pitch} waves {:?}",
        g8.gamma, g8.branch, g8.theta.wave_counts
    );
    assert_eq!(g8.branch, Branch::Antisymmetric);
    assert!(fa > 1.0 - 1e-9 && fs < 1e-9);
    assert!(pitch < 1e-9 * roll, "no pitch");
    assert!((roll - 0.47968).abs() < 3e-3, "body roll {roll} rad");
    // near the body the phase runs against the thrust direction (tail to head), at mid-span head to tail
    for w in &g8.theta.wave_counts {
        match w.station {
            Station::Root => assert!((w.waves + 0.3570).abs() < 2e-3, "{w:?}"),
            Station::Mid => assert!((w.waves - 0.0332).abs() < 2e-3, "{w:?}"),
        }
    }
}

#[test]
fn global_optimum_of_the_triangular_model() {
    let (m, _) = calibrated_triangular();
    let sys = GaitSystem::new(&m).expect("system");
    let opts = SearchOptions::new(&sys, 0.2, 50.0);
    let r = optimal_search(&sys, &opts, None).expect("search");
    let c = r.curve.as_ref().expect("curve");
    println!("optimum w {:?} gamma {:?} branch {:?}", c.optimum_omega, c.optimum_gamma, c.optimum_branch);
    for lm in &c.local_minima {
        println!("  local minimum {:?} w {} gamma {}", lm.branch, lm.omega, lm.gamma);
    }
    println!("  crossings {:?}", c.crossings);
    assert!(c.points.iter().all(|p| p.gamma_sym.is_some() && p.gamma_anti.is_some()), "feasible everywhere");
    let w = c.optimum_omega.expect("optimum");
    assert_eq!(c.optimum_branch, Some(Branch::Antisymmetric));
    assert!((w / 39.884 - 1.0).abs() < 1e-4, "global optimum at {w}");
    assert!((c.optimum_gamma.expect("gamma") / 1.21609e-5 - 1.0).abs() < 1e-4);
    // the minima next to the first two modes
    let near = |b: Branch, w0: f64| c.local_minima.iter().any(|m| m.branch == b && (m.omega / w0 - 1.0).abs() < 1e-4);
    assert!(near(Branch::Symmetric, 4.11457), "symmetric minimum near the first mode");
    assert!(near(Branch::Antisymmetric, 7.76057), "antisymmetric minimum near the second mode");
    // the reported gait is recomputed at the optimum and agrees with the search
    assert!((r.gamma.expect("feasible") / c.optimum_gamma.expect("gamma") - 1.0).abs() < 1e-8);
    assert_eq!(r.branch, Branch::Antisymmetric);
    let checks = r.checks.as_ref().expect("checks");
    assert!((checks.z_y_z - 1.0).abs() < 1e-9 && (checks.speed / sys.v_y - 1.0).abs() < 1e-9);
}
