//! Every header in `generated/` (double) and the same models emitted in float compile with
//! `gcc -std=c99 -Wall -Wextra -pedantic -Werror -Wdouble-promotion -Wconversion -O2`, also
//! for a Cortex-M4F with `arm-none-eabi-gcc` when it is installed, and `tests/c/check.c`
//! built against them prints the same numbers as the compiler's in-process evaluation, at
//! the default and at changed tunable parameters (1e-12 relative in double, 1e-5 in float),
//! and the same model hash.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;
use wing_compiler::emit::{arrays, ArrayKind, Options, Real};

const FLAGS: [&str; 8] =
    ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-Wdouble-promotion", "-Wconversion", "-O2"];

/// The target flags of a Cortex-M4F (single-precision FPU, hard-float ABI).
const ARM_FLAGS: [&str; 4] = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"];

/// Relative tolerance of C against Rust: double equals to rounding; float holds ~7 digits,
/// and a value computed in float from float parameters differs from the double evaluation
/// at the same (rounded) parameters by a few float roundings.
fn tolerance(real: Real) -> f64 {
    match real {
        Real::Double => 1e-12,
        Real::Float => 1e-5,
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn headers() -> Vec<PathBuf> {
    let mut h: Vec<PathBuf> = std::fs::read_dir(root().join("generated"))
        .expect("generated/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "h"))
        .collect();
    h.sort();
    h
}

/// Every model of `generated/` emitted with float numbers into `dir`, same file names.
fn float_headers(dir: &Path) -> Vec<PathBuf> {
    headers()
        .iter()
        .map(|h| {
            let name = h.file_stem().and_then(|s| s.to_str()).expect("header name");
            let file = format!("{name}.wing");
            let source = wing_models::source(name).unwrap_or_else(|| panic!("no model source for {name}"));
            let model = wing_dsl::compile_source(&file, source).expect("model compiles");
            let symbolic = wing_compiler::compile(&model).expect("model compiles");
            let options = Options::for_source(Path::new(&file)).with_real(Real::Float);
            let out = dir.join(format!("{name}.h"));
            std::fs::write(&out, wing_compiler::emit::c::emit_with(&symbolic, &options)).expect("write header");
            out
        })
        .collect()
}

/// Whether gcc runs; with `WINGC_REQUIRE_GCC` set (as `.ci/run` does) a missing gcc fails the test.
fn gcc_available() -> bool {
    let found = Command::new("gcc").arg("--version").output().is_ok_and(|o| o.status.success());
    assert!(found || std::env::var_os("WINGC_REQUIRE_GCC").is_none(), "gcc not found but WINGC_REQUIRE_GCC is set");
    found
}

/// Whether arm-none-eabi-gcc runs; with `WINGC_REQUIRE_ARM_GCC=1` (as `.ci/run` does) a
/// missing one fails the test.
fn arm_gcc_available() -> bool {
    let found = Command::new("arm-none-eabi-gcc").arg("--version").output().is_ok_and(|o| o.status.success());
    let required = std::env::var("WINGC_REQUIRE_ARM_GCC").is_ok_and(|v| v == "1");
    assert!(found || !required, "arm-none-eabi-gcc not found but WINGC_REQUIRE_ARM_GCC=1");
    found
}

/// The model hash macro of a header, `<PREFIX>_MODEL_HASH` (prefix: the upper-case model name).
fn hash_macro(name: &str) -> String {
    format!("{}_MODEL_HASH", name.to_uppercase())
}

/// Starts `compiler FLAGS extra check.c` against one header (`-c` unless `link`).
fn spawn_check(compiler: &str, extra: &[&str], header: &Path, out: &Path, link: bool) -> std::process::Child {
    let name = header.file_stem().and_then(|s| s.to_str()).expect("header name");
    let up = name.to_uppercase();
    let mut cmd = Command::new(compiler);
    cmd.args(FLAGS)
        .args(extra)
        .arg("-I")
        .arg(header.parent().expect("header dir"))
        .arg(format!("-DWING_MODEL={name}"))
        .arg(format!("-DWING_HEADER=\"{name}.h\""))
        .arg(format!("-DWING_HASH={}", hash_macro(name)))
        .args(["N_MASSES", "N_JOINTS", "N_STENCIL", "N_INPUTS"].map(|m| format!("-DWING_{m}={up}_{m}")))
        .arg(root().join("tests/c/check.c"))
        .arg("-o")
        .arg(out);
    if link {
        cmd.arg("-lm");
    } else {
        cmd.arg("-c");
    }
    cmd.stderr(std::process::Stdio::piped()).spawn().unwrap_or_else(|e| panic!("{compiler} runs: {e}"))
}

/// Builds `check.c` against every header at once (the compiles run in parallel); returns the executables.
fn build_checks(headers: &[PathBuf], dir: &Path) -> Vec<PathBuf> {
    let start = Instant::now();
    let mut jobs = Vec::new();
    for header in headers {
        let name = header.file_stem().and_then(|s| s.to_str()).expect("header name");
        let exe = dir.join(format!("check_{name}"));
        let child = spawn_check("gcc", &[], header, &exe, true);
        jobs.push((header, exe, child));
    }
    let mut exes = Vec::new();
    for (header, exe, child) in jobs {
        let out = child.wait_with_output().expect("gcc finishes");
        assert!(out.status.success(), "gcc failed on {}:\n{}", header.display(), String::from_utf8_lossy(&out.stderr));
        exes.push(exe);
    }
    eprintln!("gcc -O2 check.c against {} headers: {:.1} s", headers.len(), start.elapsed().as_secs_f64());
    exes
}

/// Compiles a translation unit that includes `header` twice (include guard) and uses nothing.
fn compile_alone(compiler: &str, extra: &[&str], header: &Path, dir: &Path) {
    let tu = dir.join("tu.c");
    let inc = header.display().to_string();
    std::fs::write(&tu, format!("#include \"{inc}\"\n#include \"{inc}\"\nint main(void) {{ return 0; }}\n"))
        .expect("write tu");
    let out = Command::new(compiler)
        .args(FLAGS)
        .args(extra)
        .arg("-c")
        .arg(&tu)
        .arg("-o")
        .arg(dir.join("tu.o"))
        .output()
        .unwrap_or_else(|e| panic!("{compiler} runs: {e}"));
    assert!(
        out.status.success(),
        "{} does not compile with {compiler}:\n{}",
        header.display(),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_header_compiles_cleanly_on_its_own() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found (CI installs it); the C headers were not checked");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let hs = headers();
    assert!(!hs.is_empty(), "no header in generated/");
    let float_dir = dir.path().join("float");
    std::fs::create_dir(&float_dir).expect("float dir");
    for h in hs.iter().chain(&float_headers(&float_dir)) {
        compile_alone("gcc", &[], h, dir.path());
    }
}

#[test]
fn every_header_compiles_for_a_cortex_m4f_in_both_precisions() {
    if !arm_gcc_available() {
        eprintln!("SKIPPED: arm-none-eabi-gcc not found (CI installs it); the ARM compile was not checked");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let float_dir = dir.path().join("float");
    std::fs::create_dir(&float_dir).expect("float dir");
    let start = Instant::now();
    let all: Vec<PathBuf> = headers().into_iter().chain(float_headers(&float_dir)).collect();
    for (k, h) in all.iter().enumerate() {
        compile_alone("arm-none-eabi-gcc", &ARM_FLAGS, h, dir.path());
        // check.c instantiates every value function of the header
        let obj = dir.path().join(format!("check_{k}.o"));
        let out = spawn_check("arm-none-eabi-gcc", &ARM_FLAGS, h, &obj, false).wait_with_output().expect("finishes");
        assert!(
            out.status.success(),
            "check.c against {} for the Cortex-M4F:\n{}",
            h.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    eprintln!("arm-none-eabi-gcc: {} headers in {:.1} s", all.len(), start.elapsed().as_secs_f64());
}

/// What check.c printed for one parameter set.
#[derive(Default)]
struct Set {
    params: Vec<f64>,
    values: HashMap<String, Vec<f64>>,
}

/// CSC pattern per array name: `(col_ptr, row_idx)`.
type Patterns = HashMap<String, (Vec<usize>, Vec<usize>)>;

/// What check.c printed: the parameter sets, the patterns, the array names in the order
/// printed, and the model hash macro.
struct Printed {
    sets: Vec<Set>,
    patterns: Patterns,
    order: Vec<String>,
    hash: Option<u64>,
    /// The geometry lines (masses, joints, stencils, actuators) as printed.
    geometry: Vec<String>,
}

fn parse(stdout: &str) -> Printed {
    let mut hash = None;
    let mut sets: Vec<Set> = vec![Set::default(), Set::default()];
    let mut patterns: Patterns = HashMap::new();
    let mut order = Vec::new();
    let mut geometry = Vec::new();
    for line in stdout.lines() {
        let f: Vec<&str> = line.split_whitespace().collect();
        let num = |s: &str| s.parse::<f64>().unwrap_or_else(|_| panic!("bad number in `{line}`"));
        let int = |s: &str| s.parse::<usize>().unwrap_or_else(|_| panic!("bad index in `{line}`"));
        match f.as_slice() {
            ["hash", v] => hash = Some(v.parse::<u64>().unwrap_or_else(|_| panic!("bad hash in `{line}`"))),
            ["param", set, k, v] => {
                let s = &mut sets[int(set)];
                assert_eq!(s.params.len(), int(k));
                s.params.push(num(v));
            }
            ["array", set, name, ..] => {
                if int(set) == 0 {
                    order.push(name.to_string());
                }
                sets[int(set)].values.insert(name.to_string(), Vec::new());
            }
            ["colptr", name, _, v] => patterns.entry(name.to_string()).or_default().0.push(int(v)),
            ["rowidx", name, _, v] => patterns.entry(name.to_string()).or_default().1.push(int(v)),
            ["value", set, name, i, v] => {
                let vals = sets[int(set)].values.get_mut(*name).expect("array line first");
                assert_eq!(vals.len(), int(i));
                vals.push(num(v));
            }
            ["mass" | "joint" | "stencil" | "actuator", ..] => geometry.push(line.to_string()),
            _ => panic!("unexpected line from check.c: `{line}`"),
        }
    }
    Printed { sets, patterns, order, hash, geometry }
}

/// The source of a paper model (compiled in) or of a design (`models/designs/NAME.wing`).
fn model_source(name: &str) -> String {
    match wing_models::source(name) {
        Some(s) => s.to_string(),
        None => std::fs::read_to_string(root().join("models/designs").join(format!("{name}.wing")))
            .unwrap_or_else(|e| panic!("no model source for {name}: {e}")),
    }
}

/// The designs (`models/designs/*.wing`, wings whose properties vary over the planform)
/// emitted as C headers into `dir` in precision `real`.
fn design_headers(dir: &Path, real: Real) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("models/designs"))
        .expect("models/designs exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "wing"))
        .collect();
    files.sort();
    assert!(files.len() >= 2, "the designs are there");
    files
        .iter()
        .map(|path| {
            let name = path.file_stem().and_then(|s| s.to_str()).expect("design name");
            let source = std::fs::read_to_string(path).expect("design source");
            let model = wing_dsl::compile_source(&format!("{name}.wing"), &source).expect("design compiles");
            let symbolic = wing_compiler::compile(&model).expect("design compiles");
            let options = Options::for_source(path).with_real(real);
            let out = dir.join(format!("{name}.h"));
            std::fs::write(&out, wing_compiler::emit::c::emit_with(&symbolic, &options)).expect("write header");
            out
        })
        .collect()
}

/// Builds check.c against `hs` and compares every value with the in-process evaluation.
fn compare_with_rust(hs: &[PathBuf], real: Real) {
    let dir = tempfile::tempdir().expect("temp dir");
    let exes = build_checks(hs, dir.path());
    for (header, exe) in hs.iter().zip(exes) {
        let name = header.file_stem().and_then(|s| s.to_str()).expect("name").to_string();
        let source = model_source(&name);
        let model = wing_dsl::compile_source(&format!("{name}.wing"), &source).expect("model compiles");
        let symbolic = wing_compiler::compile(&model).expect("model compiles");
        let run = Command::new(&exe).output().expect("check runs");
        assert!(run.status.success(), "check_{name} failed");
        let printed = parse(&String::from_utf8_lossy(&run.stdout));
        check_printed(&name, &symbolic, &printed, real);
    }
}

/// Compares what check.c printed for model `name` with the in-process evaluation.
fn check_printed(name: &str, symbolic: &wing_compiler::SymbolicBilinear, printed: &Printed, real: Real) {
    let rtol = tolerance(real);
    let Printed { sets, patterns, order, hash, geometry } = printed;
    let lattice = &symbolic.lattice;
    let expected_lines = lattice.masses.len()
        + lattice.joints.len()
        + lattice.joints.iter().map(|j| j.stencil.len()).sum::<usize>()
        + lattice.joints.iter().filter(|j| j.actuated).count();
    assert_eq!(geometry.len(), expected_lines, "{name}: geometry lines");
    assert_eq!(*hash, Some(symbolic.model_hash()), "{name} ({real}): the header's model hash");
    let expected = arrays(symbolic);
    assert_eq!(*order, expected.iter().map(|a| a.name.clone()).collect::<Vec<_>>(), "{name}: array list");
    let defaults: Vec<f64> = match real {
        Real::Double => symbolic.default_params(),
        // float literals: the defaults rounded to float
        Real::Float => symbolic.default_params().iter().map(|&x| f64::from(x as f32)).collect(),
    };
    assert_eq!(sets[0].params, defaults, "{name}: C defaults");
    assert_ne!(sets[0].params, sets[1].params, "{name}: the changed set must change something");
    let mut compared = 0usize;
    let mut moved = 0usize;
    let mut worst = 0.0f64;
    for (s, set) in sets.iter().enumerate() {
        for a in &expected {
            let got = &set.values[&a.name];
            assert_eq!(got.len(), a.values.len(), "{name}: length of {}", a.name);
            if let ArrayKind::Csc { col_ptr, row_idx, .. } = &a.kind {
                let (cp, ri) = &patterns[&a.name];
                assert_eq!((cp, ri), (col_ptr, row_idx), "{name}: pattern of {}", a.name);
            }
            for (i, (&e, &c)) in a.values.iter().zip(got).enumerate() {
                let r = symbolic.arena.eval(e, &set.params);
                let scale = r.abs().max(c.abs());
                let tol = rtol * scale;
                // NaN stands for "no limit" in the torque limits
                assert!(
                    (r.is_nan() && c.is_nan()) || (r - c).abs() <= tol,
                    "{name} set {s} ({real}): {}[{i}] = {c} in C, {r} in Rust",
                    a.name
                );
                if scale > 0.0 {
                    worst = worst.max((r - c).abs() / scale);
                }
                compared += 1;
                if s == 1 && r != symbolic.arena.eval(e, &sets[0].params) {
                    moved += 1;
                }
            }
        }
    }
    assert!(compared > 1000, "{name}: only {compared} numbers compared");
    assert!(moved > 0, "{name}: no value depends on the tunables");
    eprintln!(
        "{name} ({real}): {compared} C values equal to Rust's ({moved} moved with the tunables), worst {worst:.1e}"
    );
}

#[test]
fn c_numbers_equal_the_in_process_model() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found (CI installs it); the C numbers were not checked");
        return;
    }
    compare_with_rust(&headers(), Real::Double);
}

#[test]
fn float_c_numbers_equal_the_in_process_model_to_float_precision() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found (CI installs it); the float C numbers were not checked");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    compare_with_rust(&float_headers(dir.path()), Real::Float);
}

/// The designs' properties vary over the planform (per-mass and per-joint coefficients):
/// their C headers hold the same numbers as the in-process path, at the defaults and at
/// changed tunables.
#[test]
fn design_headers_with_varying_fields_equal_the_in_process_model() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found (CI installs it); the designs' C numbers were not checked");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    for h in design_headers(dir.path(), Real::Double) {
        compile_alone("gcc", &[], &h, dir.path());
    }
    compare_with_rust(&design_headers(dir.path(), Real::Double), Real::Double);
}

#[test]
fn controller_example_builds_and_prints_torques() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found (CI installs it); examples/c-controller was not built");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let exe = dir.path().join("controller");
    let example = root().join("examples/c-controller");
    let out = Command::new("gcc")
        .args(FLAGS)
        .arg("-I")
        .arg(root().join("generated"))
        .arg(example.join("replay.c"))
        .arg("-o")
        .arg(&exe)
        .arg("-lm")
        .output()
        .expect("gcc runs");
    assert!(out.status.success(), "examples/c-controller:\n{}", String::from_utf8_lossy(&out.stderr));
    let run = Command::new(&exe).arg("3").output().expect("controller runs");
    assert!(run.status.success());
    let text = String::from_utf8_lossy(&run.stdout);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4, "a header and 3 ticks");
    let n_inputs = wing_models::triangular::N_INPUTS;
    assert_eq!(lines[0].split(',').count(), n_inputs + 1);
    // at t = 0 the torque is amp * cos(2 pi phase): bounded by the largest amplitude, not all zero
    let u0: Vec<f64> = lines[1].split(',').skip(1).map(|x| x.parse().expect("number")).collect();
    assert_eq!(u0.len(), n_inputs);
    assert!(u0.iter().all(|u| u.is_finite() && u.abs() <= 2e-3 * (1.0 + 1e-6)));
    assert!(u0.iter().any(|u| *u != 0.0));
    let bad = Command::new(&exe).arg("x").output().expect("controller runs");
    assert_eq!(bad.status.code(), Some(2), "a bad argument is a usage error");
}

/// The data-file layout (docs/generated-code.md#data-files): the triangular model's header
/// with its constants in `triangular.h.data` compiles cleanly (also for a Cortex-M4F), reads
/// and checks the file, prints the same geometry as the inline header and the same values
/// as the in-process model; the file holds the same bytes as the Rust module's data file;
/// a damaged, truncated, foreign or missing file is refused with its reason.
#[test]
fn data_file_header_equals_the_inline_header_and_the_in_process_model() {
    use wing_compiler::emit::DataLayout;
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found (CI installs it); the data-file header was not checked");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let name = "triangular";
    let file = format!("{name}.wing");
    let model = wing_dsl::compile_source(&file, &model_source(name)).expect("model compiles");
    let symbolic = wing_compiler::compile(&model).expect("model compiles");
    let options = Options::for_source(Path::new(&file)).with_data(DataLayout::File);
    let data_name = wing_compiler::emit::c::data_file_name(&format!("{name}.h"));
    let out = wing_compiler::emit::c::emit_files(&symbolic, &options, &data_name);
    let (written_name, bytes) = out.data.expect("the file layout writes a data file");
    assert_eq!(written_name, "triangular.h.data");
    let rust = wing_compiler::emit::rust::emit_files(&symbolic, &options, "triangular.rs.data");
    assert_eq!(rust.data.expect("rust data").1, bytes, "the C and the Rust data files are the same bytes");
    // the header holds no array initializer of the lattice's size: it is small
    let inline = std::fs::read_to_string(root().join("generated/triangular.h")).expect("inline header");
    assert!(out.code.len() * 4 < inline.len(), "{} bytes against {} inline", out.code.len(), inline.len());
    let data_dir = dir.path().join("data");
    std::fs::create_dir(&data_dir).expect("dir");
    let header = data_dir.join(format!("{name}.h"));
    std::fs::write(&header, &out.code).expect("write header");
    let data_path = data_dir.join(&written_name);
    std::fs::write(&data_path, &bytes).expect("write data");
    compile_alone("gcc", &[], &header, dir.path());
    if arm_gcc_available() {
        compile_alone("arm-none-eabi-gcc", &ARM_FLAGS, &header, dir.path());
    }

    let data_defines = ["-DWING_DATA=1", "-DWING_DATA_LEN=TRIANGULAR_DATA_FILE_LEN"];
    let exe = dir.path().join("check_data");
    let built = spawn_check("gcc", &data_defines, &header, &exe, true).wait_with_output().expect("gcc finishes");
    assert!(built.status.success(), "check.c in the data layout:\n{}", String::from_utf8_lossy(&built.stderr));
    let run = Command::new(&exe).arg(&data_path).output().expect("check runs");
    assert!(run.status.success(), "check_data failed: {}", String::from_utf8_lossy(&run.stderr));
    let printed = parse(&String::from_utf8_lossy(&run.stdout));
    check_printed(name, &symbolic, &printed, Real::Double);

    // the inline header prints the same geometry and patterns, line for line
    let inline_exe = dir.path().join("check_inline");
    let built = spawn_check("gcc", &[], &root().join("generated/triangular.h"), &inline_exe, true)
        .wait_with_output()
        .expect("gcc finishes");
    assert!(built.status.success(), "{}", String::from_utf8_lossy(&built.stderr));
    let inline_run = Command::new(&inline_exe).output().expect("inline check runs");
    assert!(inline_run.status.success());
    let inline_printed = parse(&String::from_utf8_lossy(&inline_run.stdout));
    assert_eq!(printed.geometry, inline_printed.geometry, "the geometry tables of both layouts");
    assert_eq!(printed.patterns, inline_printed.patterns, "the matrix patterns of both layouts");

    // refused files: the reason is the status the header documents
    let refused = |bytes: &[u8], what: &str| -> String {
        let path = dir.path().join("refused.data");
        std::fs::write(&path, bytes).expect("write");
        let run = Command::new(&exe).arg(&path).output().expect("check runs");
        assert_eq!(run.status.code(), Some(3), "{what}: refused");
        String::from_utf8_lossy(&run.stderr).into_owned()
    };
    let mut damaged = bytes.clone();
    let last = damaged.len() - 1;
    damaged[last] ^= 1;
    assert!(refused(&damaged, "one bit flipped").contains("refused: 3"), "bad hash");
    assert!(refused(&bytes[..bytes.len() - 8], "truncated").contains("refused: 1"), "bad length");
    let mut magic = bytes.clone();
    magic[0] = b'X';
    assert!(refused(&magic, "not a data file").contains("refused: 2"), "bad magic");
    let missing = Command::new(&exe).arg(dir.path().join("missing.data")).output().expect("check runs");
    assert!(String::from_utf8_lossy(&missing.stderr).contains("refused: 4"), "unreadable");
    // the data file of another model of the same size (another water density) is refused
    let changed = model_source(name).replacen("param rho = 1000 [kg/m^3]", "param rho = 1010 [kg/m^3]", 1);
    assert_ne!(changed, model_source(name), "the density line is in the model");
    let other_model = wing_dsl::compile_source(&file, &changed).expect("compiles");
    let other = wing_compiler::compile(&other_model).expect("compiles");
    let other_bytes = wing_compiler::emit::c::emit_files(&other, &options, &data_name).data.expect("data").1;
    assert_eq!(other_bytes.len(), bytes.len());
    assert_ne!(other_bytes, bytes);
    assert!(refused(&other_bytes, "another model's").contains("refused: 3"));
}
