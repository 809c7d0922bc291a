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

fn wingc(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_wingc")).args(args).output().expect("wingc runs")
}

/// The number `N` after `key` in `text` (e.g. `coordinates: 406`).
fn count_after(text: &str, key: &str) -> usize {
    let at = text.find(key).unwrap_or_else(|| panic!("no `{key}` in:\n{text}")) + key.len();
    text[at..].split(|c: char| !c.is_ascii_digit()).find(|s| !s.is_empty()).and_then(|s| s.parse().ok()).expect("count")
}

#[test]
fn modes_numbers_elastic_modes_from_one_and_names_both_counts() {
    let o = wingc(&["modes", "triangular"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    let check = wingc(&["check", "triangular"]);
    let check = String::from_utf8_lossy(&check.stdout).to_string();
    // the same total as `wingc check`, and the modal count without the free translations
    let total = count_after(&check, "coordinates:");
    assert_eq!(count_after(&text, "coordinates:"), total, "{text}");
    assert!(text.contains(&format!("{total} in all, of which 3 free body translations")), "{text}");
    assert!(text.contains(&format!("on the {} others", total - 3)), "{text}");
    assert!(text.contains("rigid modes: 3 at w = 0"), "{text}");
    // the first table row is elastic mode 1, the calibrated 4 rad/s
    let first = text.lines().find(|l| l.trim_start().starts_with("1 ")).expect("row 1");
    let w: f64 = first.split_whitespace().nth(1).and_then(|s| s.parse().ok()).expect("w");
    assert!((w - 4.0).abs() < 1e-5, "{first}");
    assert!(first.contains("symmetric") || first.contains("antisymmetric"), "{first}");
}

#[test]
fn modes_says_when_nothing_is_restrained() {
    let src = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/high_aspect_single.wing"))
        .expect("model file");
    let line = src.lines().find(|l| l.starts_with("tunable k =")).expect("the stiffness line");
    let loose = src.replace(line, "tunable k = 0 [N*m/rad]");
    let tmp = tempfile::tempdir().expect("temporary directory");
    let path = tmp.path().join("loose.wing");
    std::fs::write(&path, loose).expect("write");
    let o = wingc(&["modes", path.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("nothing is restrained"), "{text}");
    assert!(!text.contains("w [rad/s]"), "a table of zero frequencies is still listed:\n{text}");
}
