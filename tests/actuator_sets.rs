//! Models with a few actuators (a sparse, partial `B`) through every solver: the basic
//! gait, Theorem 1, modes and the simulators on the command line, and Theorem 1 in
//! process, where the fully actuated gamma bounds every subset from below
//! (docs/model.md#fields-over-the-planform, docs/language.md#actuator-sets).

use std::path::{Path, PathBuf};

mod common;
use common::{code, read_json, stderr, wingc};
use wing_runtime::gait::{solve_at, Branch, Cost, GaitSystem, Method};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn design(name: &str) -> String {
    root().join("models/designs").join(format!("{name}.wing")).display().to_string()
}

/// The Theorem-1 gamma at `w` (effort) of a model source.
fn gamma(src: &str, w: f64) -> Option<f64> {
    let m = wing_dsl::compile_source("t.wing", src).expect("parses");
    let b = wing_compiler::build_bilinear(&m).expect("compiles");
    let sys = GaitSystem::new(&b).expect("a gait system");
    solve_at(&sys, w, &Cost::effort(), Branch::Full, Method::Dense).expect("solves").gamma
}

#[test]
fn the_fully_actuated_gamma_bounds_every_subset_from_below() {
    let full = std::fs::read_to_string(root().join("models/triangular.wing")).expect("paper model");
    let few = full.replace("actuate = spanwise", "actuate = (root, spanwise(sp >= 0.15 [m]))");
    let roots = full.replace("actuate = spanwise", "actuate = root");
    assert_ne!(full, few);
    let g_full = gamma(&full, 4.0).expect("the fully actuated model swims at w = 4");
    let g_few = gamma(&few, 4.0).expect("root and tip actuators swim at w = 4");
    assert!(g_few >= g_full * (1.0 - 1e-9), "subset {g_few:e} below full {g_full:e}");
    // a subset of a subset is no cheaper either
    if let Some(g_roots) = gamma(&roots, 4.0) {
        assert!(g_roots >= g_few * (1.0 - 1e-9), "roots only {g_roots:e} below root and tip {g_few:e}");
    }
}

/// `wingc ARGS` succeeds.
fn ok(args: &[&str]) {
    let o = wingc(args);
    assert_eq!(code(&o), 0, "wingc {}: {}", args.join(" "), stderr(&o));
}

fn out_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wingc-actuator-sets-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn every_solver_runs_on_the_designs_with_few_actuators() {
    for name in ["manta", "graded_fin"] {
        let model = design(name);
        ok(&["check", &model]);
        ok(&["modes", &model]);
        let basic = out_dir(&format!("{name}-basic"));
        ok(&["gait", "basic", &model, "--out", &basic.display().to_string()]);
        let opt = out_dir(&format!("{name}-optimal"));
        ok(&["gait", "optimal", &model, "--omega", "4", "--out", &opt.display().to_string()]);
        let gait = read_json(&opt.join("gait.json"));
        let inputs = gait["inputs"].as_array().map_or(0, Vec::len);
        let (m, _) = (wing_dsl::compile_file(Path::new(&model)).expect("parses"), ());
        let l = wing_compiler::build_bilinear(&m).expect("compiles").parts.b.ncols;
        assert_eq!(inputs, l, "{name}: one input per actuator");
        let gait_file = opt.join("gait.json").display().to_string();
        for equations in ["reduced", "bilinear"] {
            let sim = out_dir(&format!("{name}-{equations}"));
            // a small amplitude: the bilinear model is the small-amplitude expansion
            let sim_dir = sim.display().to_string();
            let args = ["simulate", &model, "--gait", &gait_file, "--model", equations, "--periods", "2"];
            ok(&[&args[..], &["--amplitude-scale", "0.1", "--out", &sim_dir]].concat());
            let _ = std::fs::remove_dir_all(&sim);
        }
        for d in [basic, opt] {
            let _ = std::fs::remove_dir_all(Path::new(&d));
        }
    }
}
