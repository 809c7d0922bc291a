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
    (0..n)
        .map(|i| {
            (0..n).map(|j| (th[i].conj() * th[j] * sys.dense.as_ref().expect("dense").q_y[(i, j)]).re).sum::<f64>()
        })
        .sum()
}

#[test]
fn a_model_without_limits_has_no_limits_object() {
    let j = json(&wingc(&["gait", "optimal", "triangular", "--omega", "4", "--json"]));
    assert!(j.get("limits").is_none(), "{}", j["limits"]);
    assert!(j.get("inputs").is_some());
}

#[test]
fn every_schedule_point_reports_its_torques_against_the_limit() {
    let s = json(&wingc(&["gait", "schedule", MANTA, "--speeds", "0.1..0.3", "--n", "3", "--omega", "4", "--json"]));
    let points = s["points"].as_array().expect("points");
    assert_eq!(points.len(), 3);
    for p in points {
        let l = &p["limits"];
        // independently: the peak of a single harmonic is its amplitude
        let amps: Vec<f64> = p["z"].as_array().expect("z").iter().map(|h| num(&h["amplitude"])).collect();
        let peak = amps.iter().copied().fold(0.0, f64::max);
        assert_eq!(l["actuators_limited"].as_u64(), Some(amps.len() as u64), "{p}");
        assert!(rel(num(&l["worst_ratio"]), peak / MANTA_LIMIT) < 1e-12, "{l}");
        let sc = MANTA_LIMIT / peak;
        // the schedule point's design speed is its v
        assert!(rel(num(&l["max_speed_within_limits"]), sc * sc * num(&p["speed"])) < 1e-12, "{l}");
    }
}

/// A single wing with every spanwise joint actuated (as many inputs as masses, body fixed):
/// the actuators produce any shape, so the basic gait gets the torques that drive it, and
/// its limits; the triangular pair's free body cannot be driven into the basic shape.
#[test]
fn a_basic_gait_reports_its_torques_when_the_actuators_produce_its_shape() {
    let src = std::fs::read_to_string("models/high_aspect_single.wing").expect("paper model");
    let src = src.replace("  actuate = spanwise", "  actuate = spanwise\n  torque_limit = 1e-4 [N*m]");
    let tmp = tempfile::tempdir().expect("temporary directory");
    let path = tmp.path().join("limited.wing");
    std::fs::write(&path, &src).expect("write model");
    let g = json(&wingc(&["gait", "basic", path.to_str().expect("path"), "--omega", "10", "--json"]));
    assert!(num(&g["basic"]["torque_residual"]) <= 1e-9, "{}", g["basic"]);
    // the inputs drive the shape: A(w)^{-1} B z by the sparse solver equals the basic shape
    let model = wing_dsl::compile_source("limited.wing", &src).expect("model checks");
    let b = wing_compiler::build_bilinear(&model).expect("compiles");
    let sys = GaitSystem::new(&b).expect("gait system");
    let z: Vec<faer::c64> =
        g["inputs"].as_array().expect("inputs").iter().map(|e| faer::c64::new(num(&e["re"]), num(&e["im"]))).collect();
    assert_eq!(z.len(), sys.n_inputs);
    let fac = wing_runtime::gait::Factored::new(&sys, 10.0).expect("factors");
    let th = fac.response(&sys, &z);
    let shape: Vec<faer::c64> = g["theta"]["masses"]
        .as_array()
        .expect("masses")
        .iter()
        .map(|e| faer::c64::new(num(&e["re"]), num(&e["im"])))
        .collect();
    let err = th.iter().zip(&shape).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    let top = shape.iter().map(|x| x.norm()).fold(0.0, f64::max);
    assert!(err <= 1e-7 * top, "driven shape off by {err:e} of {top:e}");
    let amps = input_amplitudes(&g);
    let peak = amps.iter().copied().fold(0.0, f64::max);
    assert!(rel(num(&g["limits"]["worst_ratio"]), peak / 1e-4) < 1e-12, "{}", g["limits"]);
    // six free body coordinates take the shape's reaction: no torques of the triangular pair make it
    let t = json(&wingc(&["gait", "basic", "triangular", "--omega", "20", "--json"]));
    assert!(num(&t["basic"]["torque_residual"]) > 1e-9, "{}", t["basic"]);
    assert!(t["inputs"].as_array().is_none_or(|a| a.is_empty()));
}
