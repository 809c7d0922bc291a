//! `wingc gait refine` end to end on a coarse triangular model (docs/refinement.md):
//! gait.json carries `harmonics`, `refinement` and the provenance, a simulation from rest
//! swims at the refined speed, and bad requests fail saying what was reached.

use serde_json::Value;
use std::path::{Path, PathBuf};

mod common;
use common::{code, num, read_json, stderr, wingc};

/// The paper's triangular model at a coarse spacing (cheap periodic states).
fn small_model(dir: &Path) -> String {
    let src = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/triangular.wing"))
        .expect("models/triangular.wing");
    let coarse = src.replace("param d = 0.01 [m]", "param d = 0.04 [m]");
    assert_ne!(coarse, src, "the spacing line of triangular.wing changed");
    let path = dir.join("small.wing");
    std::fs::write(&path, coarse).expect("write the model");
    path.to_str().expect("utf-8").to_string()
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8")
}

fn refine(model: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["gait", "refine", model, "--out", s(out), "--json"];
    args.extend_from_slice(extra);
    wingc(&args)
}

#[test]
fn refined_gait_json_and_a_simulation_from_rest_agree() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let model = small_model(tmp.path());
    let out: PathBuf = tmp.path().join("r");
    let o = refine(&model, &out, &["--omega", "4", "--harmonics", "3"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let printed: Value = serde_json::from_slice(&o.stdout).expect("gait.json on stdout");
    let written = read_json(&out.join("gait.json"));
    assert_eq!(printed, written);
    assert_eq!(written["kind"], "refined");
    assert!(written["model_hash"].as_str().is_some_and(|h| h.starts_with("0x")));
    assert!(written["tunables"]["v_y"].is_number());
    let hs = written["harmonics"].as_array().expect("harmonics");
    assert_eq!(hs.iter().map(|h| h["order"].as_u64().unwrap_or(0)).collect::<Vec<_>>(), vec![1, 3]);
    let n_inputs = written["inputs"].as_array().map_or(0, Vec::len);
    assert!(hs.iter().all(|h| h["inputs"].as_array().map_or(0, Vec::len) == n_inputs));
    // the first harmonic is also `inputs`
    let (h1, i1) = (&hs[0]["inputs"][3], &written["inputs"][3]);
    assert!((num(&h1["re"]) - num(&i1["re"])).abs() < 1e-12 && (num(&h1["im"]) - num(&i1["im"])).abs() < 1e-12);
    let r = &written["refinement"];
    assert_eq!(r["reached"], true);
    let (v, target) = (num(&r["nonlinear_mean_velocity"]), num(&r["target_velocity"]));
    assert!((v - target).abs() < 5e-3 * target, "{v} against {target}");
    assert!(num(&r["periodic_residual"]) < 1e-9);
    // scaling alone turns over below v_y on this model (the start comes from the fastest-gait
    // search); where it does reach v_y, the refined effort is at most its effort
    match r["amplitude_only_effort"].as_f64() {
        Some(base) => assert!(num(&r["effort"]) <= base * (1.0 + 1e-9)),
        None => {
            assert!(r["amplitude_only_why"].is_string() && !r["fastest_search"].as_array().expect("rings").is_empty())
        }
    }
    assert!(num(&r["floquet_max"]) < 1.0);
    for key in ["bilinear_gamma", "theorem1_nonlinear_velocity", "floquet_max", "wall_s"] {
        assert!(num(&r[key]).is_finite(), "{key}");
    }
    assert!(r["iterations"].as_u64().is_some());
    assert!(!out.join("gait_table.h").exists(), "a two-harmonic gait has no one-harmonic C table");

    // from rest, with both harmonics, the simulation settles at the refined speed
    let sim = tmp.path().join("sim");
    let gait = out.join("gait.json");
    let args = ["simulate", &model, "--gait", s(&gait), "--model", "nonlinear", "--periods", "80"];
    let o = wingc(
        &[&args[..], &["--average-periods", "4", "--initial-velocity", "0", "--out", s(&sim), "--json"]].concat(),
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let summary: Value = serde_json::from_slice(&o.stdout).expect("summary.json");
    // the speed over the last 4 periods from the recorded positions (the world-y share of
    // the velocity depends on the pitch the run settles at; the speed does not)
    let speed = speed_over_last(&sim.join("timeseries.csv"), 4.0 * 2.0 * std::f64::consts::PI / 4.0);
    assert!(num(&summary["mean_velocity"]) > 0.0);
    assert!((speed - v).abs() < 5e-3 * v, "simulated {speed} m/s against the periodic {v} m/s");
}

/// `|r(t_end) - r(t_end - span)| / span` from timeseries.csv's `t, x, y, z` columns.
fn speed_over_last(csv: &Path, span: f64) -> f64 {
    let text = std::fs::read_to_string(csv).expect("timeseries.csv");
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let (ct, cx, cy, cz) = (col("t"), col("x"), col("y"), col("z"));
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|v| v.parse::<f64>().expect("a number")).collect()).collect();
    let last = rows.last().expect("rows");
    let t0 = last[ct] - span;
    let first = rows.iter().min_by(|a, b| (a[ct] - t0).abs().total_cmp(&(b[ct] - t0).abs())).expect("rows");
    let d: f64 = [cx, cy, cz].iter().map(|&c| (last[c] - first[c]).powi(2)).sum::<f64>().sqrt();
    d / (last[ct] - first[ct])
}

#[test]
fn refine_refuses_a_gait_of_other_tunables() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let model = small_model(tmp.path());
    let g = tmp.path().join("g");
    let o = wingc(&["gait", "optimal", &model, "--omega", "8", "--set", "k=0.006", "--out", s(&g)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = wingc(&["gait", "refine", &model, "--from", s(&g.join("gait.json")), "--out", s(&tmp.path().join("r"))]);
    assert_eq!(code(&o), 1);
    let e = stderr(&o);
    assert!(e.contains("foreign") && e.contains("k=0.006"), "{e}");
    // the way out named is refine's own, not simulate's flag
    assert!(e.contains("leave out --from") && !e.contains("--allow-foreign-gait"), "{e}");
    assert!(!tmp.path().join("r").exists(), "nothing is written for a foreign gait");
    // a --between that would overflow (or run for ever) is a usage error before any work
    let o = refine(&model, &tmp.path().join("b"), &["--search", "1..10", "--between", "18446744073709551615"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("--between may be at most 1000"), "{}", stderr(&o));
    assert!(!tmp.path().join("b").exists());
}

#[test]
fn an_unreachable_speed_writes_the_fastest_gait_and_fails() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let model = small_model(tmp.path());
    let out = tmp.path().join("r");
    // ten times the paper's speed: far beyond what any gait of the space reaches nonlinearly
    let o = refine(&model, &out, &["--omega", "4", "--set", "v_y=4"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("was not reached") && e.contains("fastest gait found swims at"), "{e}");
    let r = read_json(&out.join("gait.json"));
    let ref_ = &r["refinement"];
    assert_eq!(ref_["reached"], false);
    assert!(ref_["amplitude_only_effort"].is_null());
    let v = num(&ref_["nonlinear_mean_velocity"]);
    assert!(v > 0.0 && v < num(&ref_["target_velocity"]));
    // the fastest gait is at least as fast as the start gait (when that has a periodic state)
    if let Some(v1) = ref_["theorem1_nonlinear_velocity"].as_f64() {
        assert!(v >= v1 - 1e-12, "{v} < {v1}");
    }
    assert!(!ref_["fastest_search"].as_array().expect("the search's evidence").is_empty());
}
