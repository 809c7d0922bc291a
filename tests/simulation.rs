//! Time simulation of the paper's triangular model driven by its optimal gait
//! (docs/simulate.md): the reduced model reaches the target speed, the energy
//! balance closes, and the nonlinear model approaches the bilinear one as the
//! amplitude goes to zero.

use std::path::Path;
use wing_runtime::gait::{optimal_gait, BranchChoice, Cost, GaitSystem, Method};
use wing_runtime::simulate::{simulate, Drive, ModelKind, SimOptions};
use wing_runtime::BilinearModel;

fn triangular() -> BilinearModel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/triangular.wing");
    wing_compiler::build_bilinear(&wing_dsl::compile_file(&path).unwrap()).unwrap()
}

fn drive_at(model: &BilinearModel, w: f64, scale: f64) -> Drive {
    let sys = GaitSystem::new(model).unwrap();
    let gait = optimal_gait(&sys, w, &Cost::effort(), BranchChoice::Full, Method::Auto).unwrap();
    Drive { omega: w, z: gait.z(), amplitude_scale: scale, ramp_periods: 1.0, higher_harmonics: Vec::new() }
}

#[test]
fn reduced_model_reaches_the_target_speed_within_one_percent() {
    let model = triangular();
    let drive = drive_at(&model, 4.0, 1.0);
    // start at the target speed: the forward transient m_t / a_y is ~2.5 s
    let opts = SimOptions { periods: 30, initial_forward_velocity: model.parts.v_y, ..SimOptions::default() };
    let r = simulate(ModelKind::Reduced, &model, &drive, &opts).unwrap();
    let ratio = r.mean_velocity / model.parts.v_y;
    assert!((ratio - 1.0).abs() < 0.01, "mean velocity / v_y = {ratio}");
    assert!(r.energy.relative_residual < 1e-8, "energy residual {}", r.energy.relative_residual);
}

#[test]
fn energy_balance_closes_for_bilinear_and_nonlinear_models() {
    let model = triangular();
    let drive = drive_at(&model, 8.0, 0.25);
    let opts = SimOptions { periods: 3, ..SimOptions::default() };
    let bil = simulate(ModelKind::Bilinear, &model, &drive, &opts).unwrap();
    assert!(bil.energy.relative_residual < 1e-8, "bilinear residual {}", bil.energy.relative_residual);
    let nl = simulate(ModelKind::Nonlinear, &model, &drive, &opts).unwrap();
    // implicit midpoint is second order for the non-quadratic stored energy
    assert!(nl.energy.relative_residual < 1e-3, "nonlinear residual {}", nl.energy.relative_residual);
}

#[test]
fn nonlinear_approaches_bilinear_as_the_amplitude_shrinks() {
    let model = triangular();
    let mut diffs = Vec::new();
    for s in [1.0 / 8.0, 1.0 / 4.0] {
        let drive = drive_at(&model, 8.0, s);
        let opts =
            SimOptions { periods: 8, initial_forward_velocity: s * s * model.parts.v_y, ..SimOptions::default() };
        let bil = simulate(ModelKind::Bilinear, &model, &drive, &opts).unwrap();
        let nl = simulate(ModelKind::Nonlinear, &model, &drive, &opts).unwrap();
        diffs.push(((nl.mean_velocity - bil.mean_velocity) / bil.mean_velocity).abs());
    }
    // halving S must at least halve the relative difference (falls at least linearly)
    assert!(diffs[0] <= 0.5 * diffs[1], "relative differences {diffs:?} at S = 1/8, 1/4");
}

#[test]
fn zero_input_stays_at_rest_on_the_paper_model() {
    let model = triangular();
    let n = model.n_inputs();
    let drive = Drive {
        omega: 4.0,
        z: vec![num_complex::Complex64::new(0.0, 0.0); n],
        amplitude_scale: 1.0,
        ramp_periods: 1.0,
        higher_harmonics: Vec::new(),
    };
    let opts = SimOptions { periods: 2, ..SimOptions::default() };
    for kind in [ModelKind::Reduced, ModelKind::Bilinear, ModelKind::Nonlinear] {
        let r = simulate(kind, &model, &drive, &opts).unwrap();
        assert_eq!(r.mean_velocity, 0.0, "{kind:?}");
        assert!(r.series.mass_z.iter().flatten().all(|z| *z == 0.0), "{kind:?}");
    }
}
