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

/// Writes `src` to a fresh file in the temp directory and returns its path.
fn temp_model(name: &str, src: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("wingc-cli-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, src).unwrap();
    path
}

const SMALL_BODY: &str = "body { size = (0.06, 0.2, 0.06); density = 1000 }\n";
const SMALL_WING: &str = "wing right { side = right; spacing = d; planform = rectangle(0.1, 0.2); mass = 0.001; \
                          stiffness = 0.05; drag = (normal: c_n, tangential: 0.0004) }\n";

#[test]
fn parameters_are_shown_in_the_unit_they_were_written_in() {
    let src = format!("model m\nparam d = 12.5 [mm]\nparam c_n = 0.015 [N*s/m]\n{SMALL_BODY}{SMALL_WING}");
    let out = wingc().arg("check").arg(temp_model("units.wing", &src)).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("param   d   = 12.5 [mm] = 0.0125 [m]\n"), "{text}");
    assert!(text.contains("param   c_n = 0.015 [N*s/m]\n"), "an SI unit is shown once:\n{text}");
}

#[test]
fn check_json_summarizes_the_model() {
    let out = wingc().args(["check", "--json", "triangular"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    assert_eq!(doc["status"], "ok");
    assert_eq!(doc["model"], "triangular");
    assert_eq!(doc["masses"], 400);
    let wings = doc["wings"].as_array().unwrap();
    assert_eq!(wings.len(), 2);
    assert_eq!((wings[0]["name"].as_str(), wings[0]["masses"].as_u64()), (Some("right"), Some(200)));
    assert_eq!(wings[1]["mirror_of"], "right");
    // 200 point masses of rho d^2 t_w = 1e-3 kg each.
    assert!((wings[0]["mass_kg"].as_f64().unwrap() - 0.2).abs() < 1e-12, "{}", wings[0]);
    assert_eq!(doc["joints"]["actuated"], doc["actuators"]);
    assert_eq!(doc["coordinates"]["total"], 406);
    let params = doc["parameters"].as_array().unwrap();
    let k = params.iter().find(|p| p["name"] == "k").expect("k");
    assert_eq!((k["kind"].as_str(), k["unit"].as_str()), (Some("tunable"), Some("N*m/rad")));
    assert!((k["value"].as_f64().unwrap() - 5.692090731e-3).abs() < 1e-15, "{k}");
}

#[test]
fn check_json_reports_diagnostics_and_exits_1() {
    // `c_n` is declared in m/s, so its use as a drag is a unit error that points back at the declaration.
    let src = format!("model m\nparam d = 0.01 [m]\nparam c_n = 0.4 [m/s]\n{SMALL_BODY}{SMALL_WING}");
    let path = temp_model("bad_unit.wing", &src);
    let out = wingc().args(["check", "--json"]).arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    assert_eq!(doc["status"], "error");
    let d = &doc["diagnostics"][0];
    assert_eq!(d["message"], "unit mismatch: found [m/s], expected [N*s/m]");
    assert_eq!(d["file"].as_str(), path.to_str());
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(5), Some(src.lines().nth(4).unwrap().find("c_n").unwrap() as u64 + 1))
    );
    assert_eq!(d["hint"], "`drag` is in [N*s/m] = [kg/s]");
    let labels = d["labels"].as_array().unwrap();
    assert_eq!(labels.len(), 2);
    assert_eq!((labels[1]["primary"].as_bool(), labels[1]["start"]["line"].as_u64()), (Some(false), Some(3)));
    assert_eq!(labels[1]["message"], "`c_n` is declared here as [m/s]");
    // An unknown model is a diagnostic without a place.
    let out = wingc().args(["check", "--json", "no/such/file.wing"]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    assert!(doc["diagnostics"][0]["message"].as_str().unwrap().contains("no such file"), "{doc}");
    assert!(doc["diagnostics"][0]["line"].is_null());
}

#[test]
fn unit_errors_show_the_declaration_in_the_terminal() {
    let src = format!("model m\nparam d = 0.01 [m]\nparam c_n = 0.4 [m/s]\n{SMALL_BODY}{SMALL_WING}");
    let out = wingc().args(["check", "--no-color"]).arg(temp_model("bad_unit_text.wing", &src)).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr.contains("3 │ param c_n = 0.4 [m/s]"), "{stderr}");
    assert!(stderr.contains("----- `c_n` is declared here as [m/s]"), "{stderr}");
}

/// Files that are no model text: a byte that is not UTF-8 is located like any error, a
/// device that never ends is refused at the size limit (not read into memory), and a
/// name longer than the formatter's widths does not panic the summary.
#[test]
fn files_that_are_no_model_text_are_refused_with_their_place() {
    let dir = tempfile::tempdir().expect("tmp");
    let bad = dir.path().join("bad.wing");
    std::fs::write(&bad, b"model m\nparam a = 1\xff\n").expect("write");
    for cmd in ["check", "fmt"] {
        let out = wingc().arg(cmd).arg(&bad).output().expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{cmd}: {err}");
        assert!(err.contains("bad.wing:2:12") && err.contains("not valid UTF-8"), "{cmd}: {err}");
    }
    if Path::new("/dev/zero").exists() {
        let out = wingc().args(["check", "/dev/zero"]).output().expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains("more than 1048576 bytes"), "{err}");
    }
    let name = "a".repeat(70_000);
    let long = dir.path().join("long.wing");
    let text = format!(
        "model m\nparam {name} = 1\nbody {{ size = (0.06, 0.2, 0.06); density = 1000 }}\nwing w {{ side = right; \
         spacing = 0.05; planform = rectangle(0.1, 0.2); mass = 0.001; stiffness = 0.05; drag = (normal: 0.015, \
         tangential: 0.0004) }}\n"
    );
    std::fs::write(&long, text).expect("write");
    let out = wingc().arg("check").arg(&long).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains(&format!("param   {name} = 1")));
}

/// A UTF-8 byte-order mark before `model` is skipped (it used to make `model NAME` "not
/// first").
#[test]
fn a_byte_order_mark_before_the_model_line_is_skipped() {
    let dir = tempfile::tempdir().expect("tmp");
    let src =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/triangular.wing")).expect("model");
    let path = dir.path().join("bom.wing");
    std::fs::write(&path, format!("\u{feff}{src}")).expect("write");
    let out = wingc().arg("check").arg(&path).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}
