//! `wingc reduce` and `wingc gait optimal --modes R` on the command line: the accuracy JSON
//! and its values, the files of the result directory, the reduced gait against the full one,
//! and bad sizes refused with exit status 1 before anything is written (docs/reduction.md).

use std::path::Path;

mod common;
use common::{code, json, num, read_json, stderr, wingc};

/// Coordinates of the triangular model (400 masses and three rotations).
const TRIANGULAR_N_THETA: usize = 403;
/// Actuated joints of the triangular model.
const TRIANGULAR_INPUTS: usize = 400;

/// The NPY header's shape without parentheses, e.g. `403,24`.
fn npy_shape(p: &Path) -> String {
    let bytes = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    assert_eq!(&bytes[..6], b"\x93NUMPY");
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = String::from_utf8_lossy(&bytes[10..10 + len]).into_owned();
    let start = header.find("'shape': (").expect("shape") + 10;
    let end = start + header[start..].find(')').expect("shape end");
    header[start..end].replace(' ', "")
}

/// `gamma_R / gamma - 1` at `w` of a `wingc reduce --json` run.
fn rel_error_at(r: usize, basis: &str, w: &str) -> f64 {
    let v =
        json(&wingc(&["reduce", "triangular", "--modes", &r.to_string(), "--basis", basis, "--omega", w, "--json"]));
    num(&v["accuracy"][0]["rel_error"])
}

#[test]
fn reduce_json_has_the_reduction_and_the_accuracy() {
    let v = json(&wingc(&["reduce", "triangular", "--modes", "32", "--basis", "modal", "--json"]));
    assert_eq!(v["model"], "triangular");
    assert!((num(&v["v_y"]) - 0.4).abs() < 1e-12, "{}", v["v_y"]);
    let red = &v["reduction"];
    assert_eq!(red["modes"], 32);
    assert_eq!(red["basis"], "modal");
    assert_eq!((red["n_modes"].as_u64(), red["extra"].as_u64()), (Some(32), Some(0)));
    assert_eq!(red["frequencies"].as_array().map(Vec::len), Some(0), "a modal basis has no frequencies");
    assert_eq!(red["n_theta_full"].as_u64(), Some(TRIANGULAR_N_THETA as u64));
    let classes = red["classes"].as_array().expect("classes");
    assert_eq!(classes.len(), 32);
    assert!(classes.iter().all(|c| c == "symmetric" || c == "antisymmetric"), "{classes:?}");
    assert!(classes.iter().any(|c| c == "symmetric") && classes.iter().any(|c| c == "antisymmetric"));
    // the default frequencies: 4, 8 and the full model's global optimum over its search range
    let acc = v["accuracy"].as_array().expect("accuracy");
    let omegas: Vec<f64> = acc.iter().map(|p| num(&p["omega"])).collect();
    assert_eq!(omegas.len(), 3, "{omegas:?}");
    assert_eq!((omegas[0], omegas[1]), (4.0, 8.0));
    assert!((omegas[2] - 39.88).abs() < 0.1, "global optimum at {}", omegas[2]);
    for p in acc {
        let (g, gr, e) = (num(&p["gamma_full"]), num(&p["gamma_reduced"]), num(&p["rel_error"]));
        assert!(g > 0.0 && gr > 0.0);
        assert!((gr / g - 1.0 - e).abs() < 1e-12, "rel_error is gamma_R / gamma - 1");
        assert!(e.abs() < 0.01, "R = 32 modal within a few per mille, got {e} at w = {}", p["omega"]);
        let (v_full, ve) = (num(&p["speed_full"]), num(&p["speed_error"]));
        assert!((v_full / 0.4 - 1.0 - ve).abs() < 1e-12);
        assert!(ve.abs() < 0.01, "full-model speed under the reduced input: {ve}");
        assert!(p["branch"] == "symmetric" || p["branch"] == "antisymmetric", "{}", p["branch"]);
    }
}

#[test]
fn the_error_shrinks_with_the_number_of_modes() {
    let e16 = rel_error_at(16, "modal", "4");
    let e48 = rel_error_at(48, "modal", "4");
    assert!(e48.abs() < e16.abs(), "|error| at R = 48 ({e48}) not below R = 16 ({e16})");
    assert!(e16.abs() > 1e-3, "R = 16 modal is not that accurate: {e16}");
}

#[test]
fn the_gait_basis_beats_modal_truncation_at_its_frequencies() {
    let v = json(&wingc(&["reduce", "triangular", "--modes", "24", "--omega", "4,8", "--json"]));
    assert_eq!(v["reduction"]["basis"], "gait", "the default basis");
    assert_eq!(v["reduction"]["frequencies"], serde_json::json!([4.0, 8.0]));
    for p in v["accuracy"].as_array().expect("accuracy") {
        assert!(num(&p["rel_error"]).abs() < 5e-3, "gait basis R = 24: {p}");
        assert!(num(&p["speed_error"]).abs() < 1e-2, "gait basis R = 24: {p}");
    }
    assert!(rel_error_at(24, "modal", "4").abs() > 5e-3, "modal R = 24 misses 0.5 % at w = 4");
}

#[test]
fn reduce_out_writes_the_basis_the_matrices_and_reduced_json() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let dir = tmp.path().join("red");
    let d = dir.to_str().expect("utf-8 path");
    let o = wingc(&["reduce", "triangular", "--modes", "24", "--basis", "static", "--omega", "4", "--out", d]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("gamma_R/gamma-1") && text.contains("wrote"), "{text}");
    assert_eq!(npy_shape(&dir.join("basis.npy")), format!("{TRIANGULAR_N_THETA},24"));
    for m in ["j0", "k", "d", "lambda", "q_y", "y_c"] {
        assert_eq!(npy_shape(&dir.join(format!("{m}.npy"))), "24,24", "{m}");
    }
    assert_eq!(npy_shape(&dir.join("b.npy")), format!("24,{TRIANGULAR_INPUTS}"));
    assert_eq!(npy_shape(&dir.join("g.npy")), "24,");
    let reduced = read_json(&dir.join("reduced.json"));
    assert_eq!(reduced["model"], "triangular");
    assert_eq!((reduced["modes"].as_u64(), reduced["basis"].as_str()), (Some(24), Some("static")));
    assert_eq!(reduced["extra"].as_u64(), Some(6), "R/4 static vectors by default");
    assert_eq!(reduced["classes"].as_array().map(Vec::len), Some(24));
    assert!(reduced["arrays"].as_array().expect("arrays").iter().any(|a| a == "basis.npy"));
    let acc = read_json(&dir.join("accuracy.json"));
    assert_eq!(acc["accuracy"][0]["omega"], 4.0);
    let csv = std::fs::read_to_string(dir.join("accuracy.csv")).expect("accuracy.csv");
    assert_eq!(csv.lines().next(), Some("omega,gamma_full,gamma_reduced,rel_error,speed_full,speed_error"));
    assert_eq!(csv.lines().count(), 2);
}

#[test]
fn gait_optimal_on_a_reduced_model_matches_the_full_gait() {
    let full = json(&wingc(&["gait", "optimal", "triangular", "--omega", "4", "--json"]));
    let g = num(&full["gamma"]);
    for basis in ["gait", "modal"] {
        let red = json(&wingc(&[
            "gait",
            "optimal",
            "triangular",
            "--omega",
            "4",
            "--modes",
            "32",
            "--basis",
            basis,
            "--json",
        ]));
        let gr = num(&red["gamma"]);
        assert!((gr / g - 1.0).abs() < 0.01, "{basis}: gamma_R {gr} vs gamma {g}");
        let r = &red["reduction"];
        assert_eq!((r["modes"].as_u64(), r["basis"].as_str()), (Some(32), Some(basis)));
        assert!(num(&r["speed_error"]).abs() < 0.01, "{basis}: {}", r["speed_error"]);
        // the lifted shape is reported over the full lattice
        assert_eq!(red["theta"]["masses"].as_array().map(Vec::len), full["theta"]["masses"].as_array().map(Vec::len));
        assert_eq!(red["inputs"].as_array().map(Vec::len), Some(TRIANGULAR_INPUTS));
        assert_eq!(red["branch"], full["branch"]);
    }
}

#[test]
fn gait_basic_on_a_reduced_model_lifts_the_shape_and_swims_at_v_y_on_the_full_model() {
    let full = json(&wingc(&["gait", "basic", "triangular", "--omega", "20", "--json"]));
    let lambda = num(&full["basic"]["lambda_o"]);
    let mut errors = Vec::new();
    for (r, basis) in [("8", "modal"), ("24", "modal"), ("24", "gait")] {
        let red =
            json(&wingc(&["gait", "basic", "triangular", "--omega", "20", "--modes", r, "--basis", basis, "--json"]));
        // the lifted shape is scaled on the full model: it swims at v_y there
        assert!(num(&red["reduction"]["speed_error"]).abs() < 1e-9, "R = {r}: {}", red["reduction"]);
        assert_eq!(red["reduction"]["modes"].as_u64(), r.parse().ok());
        assert_eq!(red["theta"]["masses"].as_array().map(Vec::len), full["theta"]["masses"].as_array().map(Vec::len));
        // a Rayleigh quotient of the full problem: at most the full model's largest ratio
        let lr = num(&red["basic"]["lambda_o"]);
        assert!(lr <= lambda * (1.0 + 1e-9), "R = {r}: lambda_o {lr} above the full {lambda}");
        errors.push(1.0 - lr / lambda);
    }
    assert!(errors[1] <= errors[0] && errors[1] < 0.02, "the ratio does not approach the full one: {errors:?}");
    assert!(errors[2] < 0.02, "gait basis R = 24: {errors:?}");
    // bad sizes: exit 1 before anything is written
    let tmp = tempfile::tempdir().expect("temporary directory");
    let out = tmp.path().join("never");
    for r in ["0", "404"] {
        let o = wingc(&[
            "gait",
            "basic",
            "triangular",
            "--omega",
            "4",
            "--modes",
            r,
            "--out",
            out.to_str().expect("utf-8"),
        ]);
        assert_eq!(code(&o), 1, "--modes {r}: {}", stderr(&o));
        assert!(stderr(&o).contains("--modes must be between 1 and"), "{}", stderr(&o));
        assert!(!out.exists(), "nothing written");
    }
}

#[test]
fn gait_out_on_a_reduced_model_records_the_reduction() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let dir = tmp.path().join("g");
    let d = dir.to_str().expect("utf-8 path");
    let o = wingc(&["gait", "optimal", "triangular", "--omega", "8", "--modes", "24", "--out", d, "-q"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("reduced model"));
    let gait = read_json(&dir.join("gait.json"));
    assert_eq!(gait["reduction"]["modes"], 24);
    assert_eq!(gait["reduction"]["basis"], "gait");
    assert_eq!(gait["reduction"]["frequencies"], serde_json::json!([8.0]));
    assert_eq!(gait["omega"], 8.0);
    assert!(dir.join("contours.svg").exists() && dir.join("gait_table.h").exists());
}

#[test]
fn bad_sizes_exit_1_and_write_nothing() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let too_many = (TRIANGULAR_N_THETA + 1).to_string();
    for (i, modes) in ["0", too_many.as_str()].into_iter().enumerate() {
        let dir = tmp.path().join(format!("reduce{i}"));
        let o = wingc(&["reduce", "triangular", "--modes", modes, "--out", dir.to_str().expect("path")]);
        assert_eq!(code(&o), 1, "reduce --modes {modes}: {}", stderr(&o));
        assert!(stderr(&o).contains("--modes must be between 1 and"), "{}", stderr(&o));
        assert!(!dir.exists(), "reduce --modes {modes} wrote {}", dir.display());
        let dir = tmp.path().join(format!("gait{i}"));
        let args = ["gait", "optimal", "triangular", "--omega", "4", "--modes", modes, "--out"];
        let o = wingc(&[&args[..], &[dir.to_str().expect("path")]].concat());
        assert_eq!(code(&o), 1, "gait --modes {modes}: {}", stderr(&o));
        assert!(stderr(&o).contains(&format!("({TRIANGULAR_N_THETA})")), "{}", stderr(&o));
        assert!(!dir.exists(), "gait --modes {modes} wrote {}", dir.display());
    }
    assert_eq!(std::fs::read_dir(tmp.path()).expect("dir").count(), 0);
}

#[test]
fn basis_flags_without_modes_are_usage_errors() {
    let o = wingc(&["gait", "optimal", "triangular", "--omega", "4", "--basis", "modal"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    let o = wingc(&["reduce", "triangular", "--modes", "24", "--basis", "gait", "--extra", "24", "--omega", "4"]);
    assert_eq!(code(&o), 1, "no room for modes: {}", stderr(&o));
    // a modal basis has no enrichment vectors: --extra is refused, not ignored
    let o = wingc(&["reduce", "triangular", "--modes", "4", "--basis", "modal", "--extra", "3", "--omega", "4"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("--extra applies to"), "{}", stderr(&o));
}
