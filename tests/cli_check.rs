//! `wingc check` on valid and invalid models: summaries, diagnostics and exit codes.

use std::path::Path;
use std::process::Command;

fn wingc() -> Command {
    Command::new(env!("CARGO_BIN_EXE_wingc"))
}

fn expectation(src: &str) -> Option<String> {
    src.lines().next()?.strip_prefix("# expect:").map(|s| s.trim().to_string())
}

#[test]
fn paper_models_report_their_masses() {
    for (file, per_wing, wings) in [
        ("models/triangular.wing", 200, 2),
        ("models/high_aspect_single.wing", 196, 1),
        ("models/low_aspect_single.wing", 208, 1),
        ("models/high_aspect_pair.wing", 196, 2),
        ("models/low_aspect_pair.wing", 208, 2),
    ] {
        let out = wingc().arg("check").arg(Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).output().unwrap();
        assert!(out.status.success(), "{file}: {}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8(out.stdout).unwrap();
        let rows = text.lines().filter(|l| l.contains(&format!(" {per_wing} masses"))).count();
        assert_eq!(rows, wings, "{file}:\n{text}");
        assert!(text.contains(&format!("masses:      {} in all", per_wing * wings)), "{text}");
        assert!(text.contains("tunable k"), "{text}");
    }
}

#[test]
fn builtin_names_work_too() {
    let out = wingc().args(["check", "triangular"]).output().unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("400 in all"));
}

#[test]
fn every_invalid_file_exits_1_with_its_message() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/invalid");
    let mut files = Vec::new();
    for dir in [root.clone(), root.join("lattice")] {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "wing") {
                files.push(p);
            }
        }
    }
    files.sort();
    let mut failures = Vec::new();
    for p in &files {
        let src = std::fs::read_to_string(p).unwrap();
        let expected = expectation(&src).unwrap_or_else(|| panic!("{}: no `# expect:` line", p.display()));
        let out = wingc().args(["check", "--no-color"]).arg(p).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        if out.status.code() != Some(1) {
            failures.push(format!("{}: exit {:?}, stderr:\n{stderr}", p.display(), out.status.code()));
        } else if !stderr.contains(&expected) {
            failures.push(format!("{}: expected {expected:?} in\n{stderr}", p.display()));
        } else if stderr.contains("panicked") {
            failures.push(format!("{}: panicked", p.display()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn lattice_errors_point_at_the_planform() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/invalid/lattice/unconnected_mass.wing");
    let out = wingc().args(["check", "--no-color"]).arg(&p).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("unconnected_mass.wing:"), "{stderr}");
    assert!(stderr.contains("planform"), "{stderr}");
}

#[test]
fn usage_errors_exit_2() {
    let out = wingc().arg("check").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = wingc().arg("frobnicate").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = wingc().args(["check", "no/such/file.wing"]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no such file"));
}
