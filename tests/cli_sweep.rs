//! `wingc sweep`: the table against `wingc check --json` of each point's edited model and
//! `wingc gait optimal` of each point, resuming, stale points after a change, and bad files
//! (docs/sweeps.md).

use std::path::Path;
use std::process::Command;

fn wingc() -> Command {
    Command::new(env!("CARGO_BIN_EXE_wingc"))
}

fn run_ok(args: &[&str]) -> String {
    let out = wingc().args(args).output().expect("wingc runs");
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).expect("utf-8")
}

/// The built-in single wing at a coarse spacing, written beside the sweep file.
fn coarse_model(dir: &Path) {
    let src = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/high_aspect_single.wing"))
        .expect("model");
    let coarse = src.replacen("param d = 0.01 [m]", "param d = 0.02 [m]", 1);
    assert_ne!(coarse, src);
    std::fs::write(dir.join("wing.wing"), coarse).expect("write");
}

const SWEEP: &str = r#"
model = "wing.wing"
record = ["check.n_masses", "gait.gamma", "gait.omega"]
[vary]
l_w = [0.10, 0.16]
k = { from = 4e-3, to = 8e-3, n = 3, log = true }
[compute]
kind = "gait"
omega = 4.0
"#;

fn table(dir: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(dir.join("table.csv")).expect("table.csv");
    text.lines().map(|l| l.split(',').map(String::from).collect()).collect()
}

#[test]
fn every_row_is_the_command_line_result_of_its_point() {
    let dir = tempfile::tempdir().expect("tmp");
    coarse_model(dir.path());
    let file = dir.path().join("s.toml");
    std::fs::write(&file, SWEEP).expect("write");
    let out = dir.path().join("out");
    let text = run_ok(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "2"]);
    assert!(text.contains("6 points") && text.contains("6 computed, 0 already finished, 0 failed"), "{text}");
    let rows = table(&out);
    assert_eq!(rows[0], ["index", "l_w", "k", "ok", "check.n_masses", "gait.gamma", "gait.omega"]);
    assert_eq!(rows.len(), 7);
    for row in &rows[1..] {
        // the point's model by hand: the span edited in the text, k set as a tunable
        let src = std::fs::read_to_string(dir.path().join("wing.wing")).expect("model");
        let edited = src.replacen("param l_w = 0.14 [m]", &format!("param l_w = {} [m]", row[1]), 1);
        let model = dir.path().join(format!("point{}.wing", row[0]));
        std::fs::write(&model, edited).expect("write");
        let m = model.to_str().unwrap();
        let check: serde_json::Value = serde_json::from_str(&run_ok(&["check", m, "--json"])).expect("json");
        assert_eq!(check["masses"].as_u64().map(|n| n.to_string()), Some(row[4].clone()), "{check}");
        let gait: serde_json::Value = serde_json::from_str(&run_ok(&[
            "gait",
            "optimal",
            m,
            "--omega",
            "4",
            "--set",
            &format!("k={}", row[2]),
            "--json",
        ]))
        .expect("json");
        assert_eq!(gait["gamma"].as_f64(), row[5].parse::<f64>().ok(), "row {row:?}");
        assert_eq!(row[3], "1");
    }
    // two varied parameters: a heat map per numeric record
    for name in ["heatmap-gait.gamma.svg", "heatmap-gait.gamma.png", "heatmap-check.n_masses.png"] {
        assert!(out.join(name).exists(), "{name}");
    }
    let npy = std::fs::read(out.join("table.npy")).expect("npy");
    assert!(npy.starts_with(b"\x93NUMPY"));

    // a second run keeps everything; a stale point (another hash) is computed again
    let again = run_ok(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(again.contains("0 computed, 6 already finished"), "{again}");
    let p3 = out.join("points/000003.json");
    let text = std::fs::read_to_string(&p3).expect("point");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let stale = text.replace(v["point_hash"].as_str().unwrap(), "0x0000000000000000");
    std::fs::write(&p3, stale).expect("write");
    let again = run_ok(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(again.contains("1 computed, 5 already finished"), "{again}");
    assert_eq!(std::fs::read_to_string(&p3).expect("point"), text);
    // a changed computation makes every point stale
    std::fs::write(&file, SWEEP.replace("omega = 4.0", "omega = 5.0")).expect("write");
    let again = run_ok(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(again.contains("6 computed, 0 already finished"), "{again}");
    // a smaller sweep of one parameter into the same directory: the earlier sweep's heat
    // maps and its points past the new last one go
    let one_axis = SWEEP.replace("l_w = [0.10, 0.16]\n", "").replace("n = 3,", "n = 2,");
    std::fs::write(&file, one_axis).expect("write");
    let again = run_ok(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(again.contains("2 points"), "{again}");
    let mut left: Vec<String> =
        std::fs::read_dir(&out).expect("out").map(|e| e.expect("entry").file_name().into_string().unwrap()).collect();
    left.sort();
    assert_eq!(left, ["points", "sweep.json", "table.csv", "table.npy"]);
    let points = std::fs::read_dir(out.join("points")).expect("points").count();
    assert_eq!(points, 2);
}

#[test]
fn a_failed_point_is_recorded_and_the_others_go_on() {
    let dir = tempfile::tempdir().expect("tmp");
    coarse_model(dir.path());
    let file = dir.path().join("s.toml");
    // a negative span cannot make a planform
    std::fs::write(&file, SWEEP.replace("[0.10, 0.16]", "[-0.10, 0.16]")).expect("write");
    let out = dir.path().join("out");
    let text = run_ok(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(text.contains("3 failed"), "{text}");
    let p0: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("points/000000.json")).expect("point")).expect("json");
    assert_eq!(p0["status"], "failed");
    assert!(p0["error"].as_str().unwrap().contains("error"), "{p0}");
    assert_eq!(table(&out)[1][3], "0");
}

#[test]
fn a_bad_sweep_file_names_the_key_and_writes_nothing() {
    let dir = tempfile::tempdir().expect("tmp");
    coarse_model(dir.path());
    for (bad, key) in [
        (SWEEP.replace("l_w = [0.10, 0.16]", "span = [0.10, 0.16]"), "`span` is not a parameter"),
        (SWEEP.replace("omega = 4.0", "omega = 0.0"), "omega"),
        (SWEEP.replace("n = 3", "n = 0"), "vary.k.n"),
        (SWEEP.replace("wing.wing", "nowhere.wing"), "nowhere.wing"),
        (SWEEP.replace("[compute]", "[compute\n"), "line"),
    ] {
        let file = dir.path().join("bad.toml");
        std::fs::write(&file, &bad).expect("write");
        let out = dir.path().join("bad-out");
        let r = wingc().args(["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap()]).output().unwrap();
        assert_eq!(r.status.code(), Some(1), "{bad}");
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.contains(key), "{key}: {err}");
        assert!(!out.exists(), "{bad}");
    }
}
