//! Every header in `generated/` compiles with `gcc -std=c99 -Wall -Wextra -pedantic -Werror -O2`,
//! and `tests/c/check.c` built against it prints the same numbers as the compiler's
//! in-process evaluation, at the default and at changed tunable parameters (1e-12 relative).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;
use wing_compiler::emit::{arrays, ArrayKind};

const FLAGS: [&str; 6] = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O2"];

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

/// Whether gcc runs; with `WINGC_REQUIRE_GCC` set (as `.ci/run` does) a missing gcc fails the test.
fn gcc_available() -> bool {
    let found = Command::new("gcc").arg("--version").output().is_ok_and(|o| o.status.success());
    assert!(found || std::env::var_os("WINGC_REQUIRE_GCC").is_none(), "gcc not found but WINGC_REQUIRE_GCC is set");
    found
}

/// Builds `check.c` against every header at once (the compiles run in parallel); returns the executables.
fn build_checks(headers: &[PathBuf], dir: &Path) -> Vec<PathBuf> {
    let start = Instant::now();
    let mut jobs = Vec::new();
    for header in headers {
        let name = header.file_stem().and_then(|s| s.to_str()).expect("header name");
        let exe = dir.join(format!("check_{name}"));
        let child = Command::new("gcc")
            .args(FLAGS)
            .arg("-I")
            .arg(root().join("generated"))
            .arg(format!("-DWING_MODEL={name}"))
            .arg(format!("-DWING_HEADER=\"{name}.h\""))
            .arg(root().join("tests/c/check.c"))
            .arg("-o")
            .arg(&exe)
            .arg("-lm")
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("gcc runs");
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

#[test]
fn every_header_compiles_cleanly_on_its_own() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found (CI installs it); the C headers were not checked");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let hs = headers();
    assert!(!hs.is_empty(), "no header in generated/");
    for h in hs {
        // the header included twice (include guard) into a translation unit that uses nothing
        let tu = dir.path().join("tu.c");
        let inc = h.display().to_string();
        std::fs::write(&tu, format!("#include \"{inc}\"\n#include \"{inc}\"\nint main(void) {{ return 0; }}\n"))
            .expect("write tu");
        let out = Command::new("gcc")
            .args(FLAGS)
            .arg("-c")
            .arg(&tu)
            .arg("-o")
            .arg(dir.path().join("tu.o"))
            .output()
            .expect("gcc runs");
        assert!(out.status.success(), "{} does not compile:\n{}", h.display(), String::from_utf8_lossy(&out.stderr));
    }
}

/// What check.c printed for one parameter set.
#[derive(Default)]
struct Set {
    params: Vec<f64>,
    values: HashMap<String, Vec<f64>>,
}

/// CSC pattern per array name: `(col_ptr, row_idx)`.
type Patterns = HashMap<String, (Vec<usize>, Vec<usize>)>;

/// The parameter sets, the patterns, and the array names in the order printed.
fn parse(stdout: &str) -> (Vec<Set>, Patterns, Vec<String>) {
    let mut sets: Vec<Set> = vec![Set::default(), Set::default()];
    let mut patterns: Patterns = HashMap::new();
    let mut order = Vec::new();
    for line in stdout.lines() {
        let f: Vec<&str> = line.split_whitespace().collect();
        let num = |s: &str| s.parse::<f64>().unwrap_or_else(|_| panic!("bad number in `{line}`"));
        let int = |s: &str| s.parse::<usize>().unwrap_or_else(|_| panic!("bad index in `{line}`"));
        match f.as_slice() {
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
            _ => panic!("unexpected line from check.c: `{line}`"),
        }
    }
    (sets, patterns, order)
}

#[test]
fn c_numbers_equal_the_in_process_model() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found (CI installs it); the C numbers were not checked");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let hs = headers();
    let exes = build_checks(&hs, dir.path());
    for (header, exe) in hs.iter().zip(exes) {
        let name = header.file_stem().and_then(|s| s.to_str()).expect("name").to_string();
        let source = wing_models::source(&name).unwrap_or_else(|| panic!("no model source for generated/{name}.h"));
        let model = wing_dsl::compile_source(&format!("{name}.wing"), source).expect("model compiles");
        let symbolic = wing_compiler::compile(&model).expect("model compiles");
        let run = Command::new(&exe).output().expect("check runs");
        assert!(run.status.success(), "check_{name} failed");
        let (sets, patterns, order) = parse(&String::from_utf8_lossy(&run.stdout));
        let expected = arrays(&symbolic);
        assert_eq!(order, expected.iter().map(|a| a.name.clone()).collect::<Vec<_>>(), "{name}: array list");
        assert_eq!(sets[0].params, symbolic.default_params(), "{name}: C defaults");
        assert_ne!(sets[0].params, sets[1].params, "{name}: the changed set must change something");
        let mut compared = 0usize;
        let mut moved = 0usize;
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
                    let tol = 1e-12 * r.abs().max(c.abs());
                    assert!((r - c).abs() <= tol, "{name} set {s}: {}[{i}] = {c} in C, {r} in Rust", a.name);
                    compared += 1;
                    if s == 1 && r != symbolic.arena.eval(e, &sets[0].params) {
                        moved += 1;
                    }
                }
            }
        }
        assert!(compared > 1000, "{name}: only {compared} numbers compared");
        assert!(moved > 0, "{name}: no value depends on the tunables");
        eprintln!("{name}: {compared} C values equal to Rust's ({moved} moved with the tunables)");
    }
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
        .arg(example.join("main.c"))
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
