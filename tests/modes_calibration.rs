//! The stiffness calibration of docs/model.md#paper-targets-and-calibration holds for the model files as written.

use std::path::Path;

fn load(name: &str) -> wing_runtime::BilinearModel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models").join(format!("{name}.wing"));
    let model = wing_dsl::compile_file(&path).expect("parses");
    wing_compiler::build_bilinear(&model).expect("compiles")
}

#[test]
fn triangular_lowest_elastic_mode_is_4_rad_per_s() {
    let modes = wing_runtime::modes::natural_modes(&load("triangular")).unwrap();
    assert_eq!(modes.rigid_expected, 3);
    assert_eq!(modes.modes.iter().filter(|m| m.rigid).count(), 3);
    let w1 = modes.first_elastic_omega().unwrap();
    assert!((w1 - 4.0).abs() < 1e-6, "w1 = {w1}");
    // the next modes (measured, not targets): the second is antisymmetric near 7.7 rad/s
    let next: Vec<_> = modes.elastic().skip(1).take(3).collect();
    assert!(next[0].omega > 7.0 && next[0].omega < 8.5, "w2 = {}", next[0].omega);
}

#[test]
fn every_paper_model_uses_the_same_calibrated_stiffness() {
    for name in ["high_aspect_single", "low_aspect_single", "high_aspect_pair", "low_aspect_pair", "triangular"] {
        let bil = load(name);
        for j in &bil.parts.geometry.joints {
            assert_eq!(j.stiffness, 5.692090731e-3, "{name}");
        }
    }
}
