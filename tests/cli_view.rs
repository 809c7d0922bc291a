//! `wingc view` on the command line (docs/view.md): the files it writes for a gait, a mode
//! and a model at rest, and its refusals (a gait of other tunables, a mode that does not
//! exist, a bad factor) with nothing written. The .glb structure is tested in
//! report/tests/view.rs; CI runs Khronos' validator and a browser on these outputs.

use std::path::Path;

mod common;
use common::{code, stderr, wingc};

/// The GLB container: magic, version 2, the length field, and the JSON chunk parsed.
fn glb_json(path: &Path) -> serde_json::Value {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let word = |i: usize| u32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]) as usize;
    assert_eq!(&b[..4], b"glTF");
    assert_eq!(word(4), 2, "container version");
    assert_eq!(word(8), b.len(), "length field");
    let n = word(12);
    assert_eq!(&b[16..20], b"JSON");
    serde_json::from_slice(&b[20..20 + n]).expect("the JSON chunk")
}

#[test]
fn view_of_a_gait_and_of_a_mode() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let t = |p: &str| tmp.path().join(p).to_str().expect("utf-8").to_string();
    let o = wingc(&["gait", "optimal", "triangular", "--omega", "4", "--out", &t("gait")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let gait = t("gait/gait.json");
    let o = wingc(&["view", "triangular", "--gait", &gait, "--out", &t("g")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("displacements and body angles x"), "the factor is printed:\n{text}");
    let doc = glb_json(&tmp.path().join("g/view.glb"));
    assert_eq!(doc["asset"]["version"], "2.0");
    assert_eq!(doc["asset"]["extras"]["provenance"]["model"], "triangular");
    assert_eq!(doc["asset"]["extras"]["provenance"]["gait"], gait.as_str());
    assert_eq!(doc["animations"].as_array().map(Vec::len), Some(1));
    let page = std::fs::read_to_string(tmp.path().join("g/view.html")).expect("view.html");
    assert!(page.contains("optimal gait of triangular at w = 4 rad/s"));

    let o = wingc(&["view", "high_aspect_single", "--mode", "2", "--exaggerate", "0.02", "--out", &t("m")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let doc = glb_json(&tmp.path().join("m/view.glb"));
    assert_eq!(doc["asset"]["extras"]["exaggeration"], 0.02);
    assert_eq!(doc["asset"]["extras"]["provenance"]["mode"], 2);

    let o = wingc(&["view", "low_aspect_single", "--out", &t("r")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(glb_json(&tmp.path().join("r/view.glb")).get("animations").is_none(), "at rest nothing moves");
}

#[test]
fn refusals_write_nothing() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let t = |p: &str| tmp.path().join(p).to_str().expect("utf-8").to_string();
    let o = wingc(&["gait", "optimal", "triangular", "--omega", "4", "--out", &t("gait")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let gait = t("gait/gait.json");
    // the gait was solved at the default stiffness: not for these tunables
    let o = wingc(&["view", "triangular", "--set", "k=1e-2", "--gait", &gait, "--out", &t("a")]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("foreign"), "{}", stderr(&o));
    // another model's gait
    let o = wingc(&["view", "high_aspect_pair", "--gait", &gait, "--out", &t("b")]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("is for model `triangular`"), "{}", stderr(&o));
    // not a gait.json
    let o = wingc(&["view", "triangular", "--gait", &t("gait/theta.csv"), "--out", &t("c")]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("is not a gait.json"), "{}", stderr(&o));
    // a mode that does not exist, a gait and a mode at once, a bad factor: usage errors
    let o = wingc(&["view", "triangular", "--mode", "0", "--out", &t("d")]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("has elastic modes 1 to"), "{}", stderr(&o));
    let o = wingc(&["view", "triangular", "--mode", "1", "--gait", &gait, "--out", &t("e")]);
    assert_eq!(code(&o), 2);
    let o = wingc(&["view", "triangular", "--mode", "1", "--exaggerate", "-3", "--out", &t("f")]);
    assert_eq!(code(&o), 2);
    // a period single precision cannot key (all times 0): refused, not an invalid glTF
    let mut fast: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&gait).expect("gait.json")).expect("json");
    fast["omega"] = serde_json::json!(1e50);
    std::fs::write(t("fast.json"), fast.to_string()).expect("write");
    let o = wingc(&["view", "triangular", "--gait", &t("fast.json"), "--out", &t("g")]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("single-precision key times"), "{}", stderr(&o));
    for d in ["a", "b", "c", "d", "e", "f", "g"] {
        assert!(!tmp.path().join(d).join("view.glb").exists(), "{d}: a file was written");
    }
}
