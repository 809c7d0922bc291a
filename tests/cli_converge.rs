//! `wingc converge` (docs/convergence.md): the JSON and files of a three-level study, the
//! search at every level against `wingc gait optimal --search` of that level, and the bad
//! requests refused before any solve.

mod common;
use common::{code, json, num, read_json, stderr, wingc};

/// The triangular model at spacing `d` as a file in `dir`.
fn triangular_file(dir: &std::path::Path, d: f64) -> String {
    let text = wing_models::source("triangular").expect("built-in source");
    let text = text.replacen("param d = 0.01 [m]", &format!("param d = {d:?} [m]"), 1);
    let path = dir.join(format!("triangular_{d}.wing"));
    std::fs::write(&path, text).expect("written");
    path.to_string_lossy().into_owned()
}

#[test]
fn a_three_level_study_writes_its_json_and_figures() {
    let dir = tempfile::tempdir().expect("temp dir");
    // from twice the paper's spacing: 100, 400 and 1600 masses
    let coarse = triangular_file(dir.path(), 0.02);
    let out = dir.path().join("conv");
    let o = wingc(&[
        "converge",
        &coarse,
        "--levels",
        "3",
        "--search",
        "2..50",
        "--omega",
        "4",
        "--out",
        out.to_str().expect("utf-8"),
        "--json",
    ]);
    let j = json(&o);
    let levels = j["levels"].as_array().expect("levels");
    assert_eq!(levels.iter().map(|l| num(&l["masses"]) as usize).collect::<Vec<_>>(), vec![100, 400, 1600]);
    for l in levels {
        assert_eq!(l["modes"].as_array().expect("modes").len(), 6);
        assert!(num(&l["gamma"][0]["gamma"]) > 0.0);
        assert!(num(&l["optimum"]["omega"]) > 2.0);
    }
    // the middle level is the paper model: its optimum is the one `wingc gait optimal` finds
    let paper = json(&wingc(&["gait", "optimal", "triangular", "--search", "2..50", "--json"]));
    let (w, g) = (num(&levels[1]["optimum"]["omega"]), num(&levels[1]["optimum"]["gamma"]));
    assert!((w / num(&paper["omega"]) - 1.0).abs() < 1e-5, "{w} vs {}", paper["omega"]);
    assert!((g / num(&paper["gamma"]) - 1.0).abs() < 1e-9, "{g} vs {}", paper["gamma"]);
    let e = j["estimates"].as_array().expect("estimates");
    assert!(e.iter().any(|q| q["quantity"] == "mode 1 w [rad/s]" && q["order"].is_number()), "{e:?}");
    assert!(j["statement"].as_str().expect("statement").contains("coarsest level (100 masses)"));
    for f in ["converge.json", "convergence.csv", "convergence.svg", "convergence.png"] {
        assert!(out.join(f).exists(), "{f}");
    }
    assert_eq!(read_json(&out.join("converge.json")), j);
}

#[test]
fn bad_requests_exit_2_before_any_solve() {
    let o = wingc(&["converge", "triangular", "--levels", "12", "--no-search"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("the language allows"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("level 0:"), "no level may start: {}", stderr(&o));
    let o = wingc(&["converge", "triangular", "--levels", "3", "--scaling", "plate"]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("expected paper or continuum"), "{}", stderr(&o));
    let o = wingc(&["converge", "triangular", "--levels", "2", "--spacing-param", "nope"]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("declares no parameter `nope`"), "{}", stderr(&o));
}

/// The continuum scaling keeps the coarsest level and softens the finer levels' root joints
/// (half the stiffness at d/2), so their lowest elastic frequency falls below the paper
/// scaling's; converge.json names the scaling.
#[test]
fn the_continuum_scaling_softens_the_finer_roots() {
    let run = |scaling: &str| {
        json(&wingc(&["converge", "triangular", "--levels", "2", "--no-search", "--scaling", scaling, "--json"]))
    };
    let (paper, continuum) = (run("paper"), run("continuum"));
    assert_eq!((paper["scaling"].as_str(), continuum["scaling"].as_str()), (Some("paper"), Some("continuum")));
    let mode1 = |j: &serde_json::Value, k: usize| num(&j["levels"][k]["modes"][0]);
    assert_eq!(mode1(&paper, 0), mode1(&continuum, 0));
    assert!(mode1(&continuum, 1) < mode1(&paper, 1), "{} vs {}", mode1(&continuum, 1), mode1(&paper, 1));
    let gamma = |j: &serde_json::Value, k: usize| num(&j["levels"][k]["gamma"][0]["gamma"]);
    assert_eq!(gamma(&paper, 0), gamma(&continuum, 0));
    assert_ne!(gamma(&paper, 1), gamma(&continuum, 1));
}
