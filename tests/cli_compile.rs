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

/// Runs `wingc compile FILE --rust DIR/m.rs` with `extra` arguments; the files it wrote.
fn compile_rust(file: &Path, dir: &Path, extra: &[&str]) -> Vec<String> {
    let out = Command::new(env!("CARGO_BIN_EXE_wingc"))
        .arg("compile")
        .arg(file)
        .arg("--rust")
        .arg(dir.join("m.rs"))
        .args(extra)
        .output()
        .expect("wingc runs");
    assert!(out.status.success(), "wingc compile failed:\n{}", String::from_utf8_lossy(&out.stderr));
    let mut names: Vec<String> =
        std::fs::read_dir(dir).expect("dir").map(|e| e.expect("entry").file_name().to_string_lossy().into()).collect();
    names.sort();
    names
}

#[test]
fn a_large_model_gets_a_data_file_beside_its_module_and_a_paper_model_does_not() {
    let dir = tempfile::tempdir().expect("temp dir");
    let paper = root().join("models/triangular.wing");
    let plain = dir.path().join("plain");
    std::fs::create_dir(&plain).expect("mkdir");
    assert_eq!(compile_rust(&paper, &plain, &[]), ["m.rs"], "the paper's model stays plain code");

    // the same model at half the spacing holds about 2.4e5 constant numbers
    let text = std::fs::read_to_string(&paper).expect("model").replace("param d = 0.01 [m]", "param d = 0.005 [m]");
    assert!(text.contains("param d = 0.005 [m]"), "the spacing line was found");
    let refined = dir.path().join("refined.wing");
    std::fs::write(&refined, text).expect("write");
    let big = dir.path().join("big");
    std::fs::create_dir(&big).expect("mkdir");
    assert_eq!(compile_rust(&refined, &big, &[]), ["m.rs", "m.rs.data"]);
    let code = std::fs::read_to_string(big.join("m.rs")).expect("module");
    assert!(code.contains("include_bytes!(\"m.rs.data\")"), "the module embeds its data file by its own name");
    let data = std::fs::read(big.join("m.rs.data")).expect("data");
    assert_eq!(&data[..8], b"WINGDAT1");
    assert!(code.contains(&format!("DATA.len() == {}", data.len())), "the module records the data file's length");
    assert!(code.len() < 100_000, "only code is left in the module: {} bytes", code.len());

    let forced = dir.path().join("forced");
    std::fs::create_dir(&forced).expect("mkdir");
    assert_eq!(compile_rust(&paper, &forced, &["--data", "file"]), ["m.rs", "m.rs.data"]);
    let inline = dir.path().join("inline");
    std::fs::create_dir(&inline).expect("mkdir");
    assert_eq!(compile_rust(&refined, &inline, &["--data", "inline"]), ["m.rs"]);
}

#[test]
fn a_large_model_gets_a_c_data_file_with_the_rust_module_s_bytes() {
    let dir = tempfile::tempdir().expect("temp dir");
    let paper = root().join("models/triangular.wing");
    let text = std::fs::read_to_string(&paper).expect("model").replace("param d = 0.01 [m]", "param d = 0.005 [m]");
    let refined = dir.path().join("refined.wing");
    std::fs::write(&refined, text).expect("write");
    let out_dir = dir.path().join("out");
    std::fs::create_dir(&out_dir).expect("mkdir");
    let h = out_dir.join("m.h");
    let names = compile_rust(&refined, &out_dir, &["--c", h.to_str().expect("utf-8")]);
    assert_eq!(names, ["m.h", "m.h.data", "m.rs", "m.rs.data"]);
    let c_data = std::fs::read(out_dir.join("m.h.data")).expect("C data");
    assert_eq!(c_data, std::fs::read(out_dir.join("m.rs.data")).expect("Rust data"), "one layout, the same bytes");
    let header = std::fs::read_to_string(&h).expect("header");
    assert!(header.contains("`m.h.data`"), "the header names its data file");
    assert!(header.contains(&format!("#define TRIANGULAR_DATA_FILE_LEN {}UL", c_data.len())));
    assert!(header.len() < 150_000, "only code is left in the header: {} bytes", header.len());
    // the paper's model stays a plain header unless asked
    let plain = dir.path().join("plain");
    std::fs::create_dir(&plain).expect("mkdir");
    let ph = plain.join("m.h");
    assert_eq!(compile_rust(&paper, &plain, &["--c", ph.to_str().expect("utf-8")]), ["m.h", "m.rs"]);
    let forced = dir.path().join("forced");
    std::fs::create_dir(&forced).expect("mkdir");
    let fh = forced.join("m.h");
    let names = compile_rust(&paper, &forced, &["--c", fh.to_str().expect("utf-8"), "--data", "file"]);
    assert_eq!(names, ["m.h", "m.h.data", "m.rs", "m.rs.data"]);
}
