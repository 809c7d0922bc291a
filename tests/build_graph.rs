//! The build-time dependency graph stays lean: what a user's `build.rs` compiles
//! (`wing-compiler`) and what `wing-models` compiles (normal and build edges) never
//! reaches the numerics (faer, nalgebra, rayon), the plotting (plotters, png) or the
//! crates built on them (wing-runtime, wing-report).
//!
//! Runs `cargo tree --offline` (the lockfile and the already downloaded sources are
//! enough; no network) and compares crate names exactly.

use std::collections::BTreeSet;
use std::process::Command;

/// Crates the build-time graph must not reach.
const FORBIDDEN: [&str; 7] = ["faer", "nalgebra", "rayon", "plotters", "png", "wing-runtime", "wing-report"];

/// The crate names in `cargo tree --prefix none` output: the first word of every line
/// (`name vX.Y.Z [(path)] [(*)] [(proc-macro)]`).
fn crate_names(tree: &str) -> BTreeSet<String> {
    tree.lines().filter_map(|l| l.split_whitespace().next()).map(str::to_string).collect()
}

/// The forbidden crates among `names`.
fn forbidden_in(names: &BTreeSet<String>) -> Vec<&'static str> {
    FORBIDDEN.iter().copied().filter(|f| names.contains(*f)).collect()
}

/// The crate names of the normal and build dependency graph of a workspace package.
fn build_graph(package: &str) -> BTreeSet<String> {
    let out = Command::new(env!("CARGO"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["tree", "--offline", "-p", package, "-e", "normal,build", "--prefix", "none"])
        .output()
        .expect("cargo runs");
    assert!(out.status.success(), "cargo tree -p {package} failed:\n{}", String::from_utf8_lossy(&out.stderr));
    let names = crate_names(&String::from_utf8_lossy(&out.stdout));
    assert!(names.contains(package), "the tree of {package} lists {package} itself: {names:?}");
    names
}

#[test]
fn wing_models_and_wing_compiler_build_without_numerics_or_plotting() {
    for package in ["wing-models", "wing-compiler"] {
        let names = build_graph(package);
        assert!(names.contains("wing-model"), "{package} depends on the lean core: {names:?}");
        let bad = forbidden_in(&names);
        assert!(bad.is_empty(), "the build-time graph of {package} reaches {bad:?}; keep it lean");
    }
}

#[test]
fn the_check_recognises_forbidden_crates_by_exact_name() {
    let tree = "wing-models v0.1.0 (/w/models)\nfaer v0.24.4\npng v0.17.16 (*)\npngme v1.0.0\nrayon-core v1.12.1\n";
    let names = crate_names(tree);
    assert_eq!(forbidden_in(&names), vec!["faer", "png"]);
    let runtime = "wing-runtime v0.1.0 (/w/runtime)\nnalgebra v0.35.0\n";
    assert_eq!(forbidden_in(&crate_names(runtime)), vec!["nalgebra", "wing-runtime"]);
    assert!(forbidden_in(&crate_names("serde v1.0.230\nwing-model v0.1.0 (/w/model)\n")).is_empty());
}

#[test]
fn the_runtime_graph_does_reach_the_numerics() {
    // the check is not vacuous: the same query on the runtime finds them
    let bad = forbidden_in(&build_graph("wing-runtime"));
    assert!(bad.contains(&"faer") && bad.contains(&"nalgebra"), "{bad:?}");
}
