//! Torque limits in gait results (docs/gait-json.md#limits): gait.json's `limits` against an
//! independent computation from the same file's inputs, the scaled gait at the limit, and no
//! `limits` for a model without a limit.

mod common;

use common::{json, num, read_json, wingc};
use serde_json::Value;
use wing_runtime::gait::{limit_report, optimal_gait, steady_speed, BranchChoice, Cost, GaitSystem, Method};

const MANTA: &str = "models/designs/manta.wing";
/// The `torque_limit` manta.wing sets on every actuator, N m.
const MANTA_LIMIT: f64 = 2e-3;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// `|z_j|` of every input, from its `re` and `im` (not from the report's `peak`).
fn input_amplitudes(g: &Value) -> Vec<f64> {
    let inputs = g["inputs"].as_array().expect("inputs");
    inputs.iter().map(|e| num(&e["re"]).hypot(num(&e["im"]))).collect()
}

#[test]
fn manta_gait_json_reports_its_torques_against_the_limit() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let dir = tmp.path().join("g");
    let o = wingc(&["gait", "optimal", MANTA, "--omega", "4", "--out", dir.to_str().expect("path"), "--quiet"]);
    assert_eq!(common::code(&o), 0, "{}", common::stderr(&o));
    let g = read_json(&dir.join("gait.json"));
    let l = &g["limits"];
    let amps = input_amplitudes(&g);
    let peak = amps.iter().copied().fold(0.0, f64::max);
    assert_eq!(l["actuators_limited"].as_u64(), Some(amps.len() as u64));
    // mirror pairs tie to round-off: the named actuator is one at the peak
    let worst = l["worst_actuator"].as_u64().expect("index") as usize;
    assert!(rel(amps[worst], peak) < 1e-12, "{worst}");
    assert!(rel(num(&l["worst_ratio"]), peak / MANTA_LIMIT) < 1e-12, "{l}");
    assert_eq!(l["within_limits"].as_bool(), Some(peak <= MANTA_LIMIT));
    assert_eq!(l["peak_method"], "amplitude");
    let s = MANTA_LIMIT / peak;
    assert!(rel(num(&l["scale"]), s) < 1e-12);
    assert!(rel(num(&l["max_speed_within_limits"]), s * s * num(&g["v_y"])) < 1e-12);
    // the gait scaled by s has its largest torque exactly at the limit, none above
    let scaled_peak = amps.iter().map(|a| a * s).fold(0.0, f64::max);
    assert!(rel(scaled_peak, MANTA_LIMIT) < 1e-12);
    for (e, a) in l["per_actuator"].as_array().expect("per_actuator").iter().zip(&amps) {
        assert!(rel(num(&e["peak"]), *a) < 1e-12 && num(&e["limit"]) == MANTA_LIMIT, "{e}");
    }
    // the JSON output carries the same object
    let j = json(&wingc(&["gait", "optimal", MANTA, "--omega", "4", "--json"]));
    assert_eq!(j["limits"], *l);
}

#[test]
fn the_averaged_speed_of_the_scaled_shape_follows_equation_10() {
    let model = wing_dsl::compile_source("manta.wing", &std::fs::read_to_string(MANTA).expect("model file"))
        .expect("model checks");
    let sym = wing_compiler::compile(&model).expect("model compiles");
    let bilinear = sym.evaluate(&sym.default_params()).expect("model");
    let sys = GaitSystem::new(&bilinear).expect("gait system");
    let w = 4.0;
    let r = optimal_gait(&sys, w, &Cost::effort(), BranchChoice::Both, Method::Auto).expect("gait");
    let l = limit_report(&r, &sys).expect("manta sets a limit");
    let s = l.scale.expect("the actuators move");
    let th = r.theta.theta();
    // at s = 1 the shape swims at v_y: the shape read back is the one solved
    assert!(rel(steady_speed(&sys, w, &th), r.v_y) < 1e-9);
    // v(s) = s^2 T / (2 a_y + s^2 D), with T and D the thrust and drag forms of the shape
    let t = steady_speed(&sys, w, &th) * (2.0 * sys.a_y + drag(&sys, &th));
    let expected = s * s * t / (2.0 * sys.a_y + s * s * drag(&sys, &th));
    assert!(rel(l.max_speed_averaged.expect("single harmonic"), expected) < 1e-9);
    assert!(rel(l.max_speed_within_limits.expect("moves"), s * s * r.v_y) < 1e-14);
}

/// `th^H Q_y th`.
fn drag(sys: &GaitSystem, th: &[faer::c64]) -> f64 {
    let n = sys.n_theta;
    (0..n).map(|i| (0..n).map(|j| (th[i].conj() * th[j] * sys.q_y[(i, j)]).re).sum::<f64>()).sum()
}

#[test]
fn a_model_without_limits_has_no_limits_object() {
    let j = json(&wingc(&["gait", "optimal", "triangular", "--omega", "4", "--json"]));
    assert!(j.get("limits").is_none(), "{}", j["limits"]);
    assert!(j.get("inputs").is_some());
}
