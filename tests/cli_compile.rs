//! `wingc compile FILE` writes exactly what the build (`wing_compiler::build::Config`)
//! writes for the same file, header comment included, for a path and for a built-in name.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `wingc compile SPEC --rust OUT.rs --c OUT.h`; returns the two texts.
fn wingc_compile(spec: &str, dir: &Path) -> (String, String) {
    let (rs, h) = (dir.join("cli.rs"), dir.join("cli.h"));
    let out = Command::new(env!("CARGO_BIN_EXE_wingc"))
        .arg("compile")
        .arg(spec)
        .arg("--rust")
        .arg(&rs)
        .arg("--c")
        .arg(&h)
        .output()
        .expect("wingc runs");
    assert!(out.status.success(), "wingc compile {spec} failed:\n{}", String::from_utf8_lossy(&out.stderr));
    let read = |p: &Path| std::fs::read_to_string(p).expect("wingc wrote it");
    (read(&rs), read(&h))
}

#[test]
fn wingc_compile_writes_what_the_build_writes() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = root().join("models/triangular.wing");
    let build_dir = dir.path().join("build");
    wing_compiler::build::Config::new()
        .out_dir(&build_dir)
        .quiet(true)
        .c_header(true)
        .file(&file)
        .compile()
        .expect("the build compiles it");
    let built_rs = std::fs::read_to_string(build_dir.join("triangular.rs")).expect("build output");
    let built_h = std::fs::read_to_string(build_dir.join("triangular.h")).expect("build output");
    assert!(built_rs.contains("from `triangular.wing`"), "the build names its source");
    let file_spec = file.to_str().expect("utf-8 path");
    for spec in [file_spec, "triangular"] {
        let (rs, h) = wingc_compile(spec, dir.path());
        assert!(rs == built_rs, "Rust output of `wingc compile {spec}` differs from the build's");
        assert!(h == built_h, "C output of `wingc compile {spec}` differs from the build's");
    }
}
