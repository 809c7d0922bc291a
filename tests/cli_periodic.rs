//! `wingc simulate ... --periodic` end to end (docs/simulate.md#periodic-steady-states):
//! periodic.json on stdout equals the file, its figures are consistent, and bad requests
//! fail with a message.

use serde_json::Value;
use std::path::Path;

mod common;
use common::{code, stderr, wingc};

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("periodic.json lacks the number {key}: {v}"))
}

fn gait(dir: &Path) -> String {
    let o = wingc(&["gait", "optimal", "triangular", "--omega", "8", "--out", dir.to_str().expect("utf-8")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    dir.join("gait.json").to_str().expect("utf-8").to_string()
}

#[test]
fn periodic_nonlinear_state_is_printed_and_written() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let g = gait(&tmp.path().join("g"));
    let out = tmp.path().join("p");
    let o = wingc(&[
        "simulate",
        "triangular",
        "--gait",
        &g,
        "--model",
        "nonlinear",
        "--periodic",
        "--amplitude-scale",
        "0.25",
        "--json",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let printed: Value = serde_json::from_slice(&o.stdout).expect("periodic.json on stdout");
    let text = std::fs::read_to_string(out.join("periodic.json")).expect("periodic.json written");
    let written: Value = serde_json::from_str(&text).expect("periodic.json parses");
    assert_eq!(printed, written);
    assert_eq!(written["equations"], "nonlinear");
    // without --scheme the nonlinear periodic state takes the L-stable rule
    assert_eq!(written["scheme"], "sdirk2");
    for key in ["floquet_max", "target_velocity", "effort", "dissipated_power", "wall_s"] {
        assert!(num(&written, key).is_finite(), "{key}");
    }
    assert!(num(&written, "residual") < 1e-9);
    assert!(written["iterations"].as_u64().is_some());
    let (v, target) = (num(&written, "mean_velocity"), num(&written, "target_velocity"));
    assert!(v > 0.0 && v < target, "mean velocity {v}, target {target}");
    // the periodic state balances the actuator power and the dissipation
    let (p_a, p_d) = (num(&written, "actuator_power"), num(&written, "dissipated_power"));
    assert!((p_a - p_d).abs() < 1e-3 * p_d, "actuator {p_a} W, dissipated {p_d} W");
    let n_theta = written["state"]["theta"].as_array().map_or(0, Vec::len);
    assert_eq!(written["state"]["theta_dot"].as_array().map_or(0, Vec::len), n_theta);
    assert!(n_theta > 0);
}

#[test]
fn periodic_table_and_bad_requests() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let g = gait(&tmp.path().join("g"));
    let base = ["simulate", "triangular", "--gait", g.as_str(), "--model", "reduced"];
    let o = wingc(&[&base[..], &["--periodic", "--amplitude-scale", "0.25"]].concat());
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("residual") && table.contains("Floquet"), "{table}");
    // a plain run still needs --out; a bad step count is a usage error before any work
    assert_eq!(code(&wingc(&base)), 2);
    let o = wingc(&[&base[..], &["--periodic", "--steps-per-period", "2"]].concat());
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(!stderr(&o).trim().is_empty());
}

#[test]
fn periodic_state_on_a_reduced_model() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let g = gait(&tmp.path().join("g"));
    let base = ["simulate", "triangular", "--gait", g.as_str(), "--model", "reduced", "--periodic", "--json"];
    let out = tmp.path().join("p24");
    // a time run in the same directory first: the periodic run replaces its result
    let time_run = ["simulate", "triangular", "--gait", g.as_str(), "--model", "reduced", "--periods", "2"];
    let time_run = [&time_run[..], &["--average-periods", "1", "--out", out.to_str().expect("utf-8")]].concat();
    let o = wingc(&time_run);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(out.join("summary.json").exists() && out.join("timeseries.csv").exists());
    let o = wingc(&[&base[..], &["--modes", "24", "--out", out.to_str().expect("utf-8")]].concat());
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    for name in ["summary.json", "timeseries.csv", "timeseries.npy", "velocity.svg", "velocity.png"] {
        assert!(!out.join(name).exists(), "{name}: the earlier time run's file is left");
    }
    let printed: Value = serde_json::from_slice(&o.stdout).expect("periodic.json on stdout");
    let text = std::fs::read_to_string(out.join("periodic.json")).expect("periodic.json written");
    let written: Value = serde_json::from_str(&text).expect("periodic.json parses");
    assert_eq!(printed, written);
    assert_eq!(written["equations"], "reduced");
    assert_eq!(written["reduction"]["modes"], 24);
    assert_eq!(written["reduction"]["basis"], "gait");
    assert_eq!(written["state"]["theta"].as_array().map_or(0, Vec::len), 24, "the state is over R coordinates");
    assert!(num(&written, "residual") < 1e-9, "{}", written["residual"]);
    for key in ["floquet_max", "effort", "dissipated_power", "actuator_power", "speed"] {
        assert!(num(&written, key).is_finite(), "{key}");
    }
    let (p_a, p_d) = (num(&written, "actuator_power"), num(&written, "dissipated_power"));
    assert!((p_a - p_d).abs() < 1e-6 * p_d, "actuator {p_a} W, dissipated {p_d} W");
    // the reduced equations keep the energy-exact midpoint rule unless told; told, the
    // reduced coordinates take the rule asked for: another discretization of the same state
    assert_eq!(written["scheme"], "midpoint");
    let o = wingc(&[&base[..], &["--modes", "24", "--scheme", "sdirk2"]].concat());
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let sdirk: Value = serde_json::from_slice(&o.stdout).expect("periodic.json on stdout");
    assert_eq!(sdirk["scheme"], "sdirk2");
    assert!(num(&sdirk, "residual") < 1e-9, "{}", sdirk["residual"]);
    assert_ne!(sdirk["state"], written["state"], "the rule was used");
    let (a, b) = (num(&sdirk, "mean_velocity"), num(&written, "mean_velocity"));
    assert!((a / b - 1.0).abs() < 1e-3, "sdirk2 {a} m/s, midpoint {b} m/s");
    // the full-coordinate periodic state of the same equations: within the reduction's 1 %
    let full: Value = serde_json::from_slice(&wingc(&base).stdout).expect("full-coordinate periodic.json");
    assert!(full["reduction"].is_null());
    let (v24, v) = (num(&written, "mean_velocity"), num(&full, "mean_velocity"));
    assert!((v24 / v - 1.0).abs() < 0.01, "R = 24: {v24} m/s, full coordinates {v} m/s");
    assert_eq!(num(&written, "effort"), num(&full, "effort"), "the same input");
    // and a time run after it replaces the periodic state
    let o = wingc(&time_run);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(out.join("summary.json").exists() && !out.join("periodic.json").exists());
    // bad sizes (exit 1: checked against the model) and flags that do not go together
    // (exit 2): nothing written
    let never = tmp.path().join("never");
    for (r, eq, want) in [("0", "reduced", 1), ("404", "reduced", 1), ("24", "bilinear", 2)] {
        let args = ["simulate", "triangular", "--gait", &g, "--model", eq, "--periodic", "--modes", r];
        let o = wingc(&[&args[..], &["--out", never.to_str().expect("utf-8")]].concat());
        assert_eq!(code(&o), want, "--modes {r} --model {eq}: {}", stderr(&o));
        assert!(!never.exists(), "nothing written");
    }
}

#[test]
fn both_time_stepping_rules_find_the_same_periodic_state() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let g = gait(&tmp.path().join("g"));
    let run = |scheme: &str| -> Value {
        let args =
            ["simulate", "triangular", "--gait", &g, "--model", "nonlinear", "--periodic", "--amplitude-scale", "0.25"];
        let o = wingc(&[&args[..], &["--scheme", scheme, "--json"]].concat());
        assert_eq!(code(&o), 0, "{scheme}: {}", stderr(&o));
        serde_json::from_slice(&o.stdout).expect("periodic.json on stdout")
    };
    let (mid, sdirk) = (run("midpoint"), run("sdirk2"));
    assert_eq!(mid["scheme"], "midpoint");
    assert_eq!(sdirk["scheme"], "sdirk2");
    assert!(num(&sdirk, "residual") < 1e-9);
    // two second-order rules at 200 steps per period: the same speed to well below 0.1 %
    let (a, b) = (num(&mid, "mean_velocity"), num(&sdirk, "mean_velocity"));
    assert!((a - b).abs() < 1e-3 * a.abs(), "midpoint {a} m/s, sdirk2 {b} m/s");
    let bad = wingc(&["simulate", "triangular", "--gait", &g, "--model", "nonlinear", "--scheme", "euler", "-o", "x"]);
    assert_eq!(code(&bad), 2, "an unknown rule is a usage error");
    assert!(stderr(&bad).contains("midpoint or sdirk2"), "{}", stderr(&bad));
}
