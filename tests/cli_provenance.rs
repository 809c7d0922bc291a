//! A gait belongs to one model (docs/gait-json.md#provenance-a-gait-belongs-to-one-model):
//! `wingc gait` records the model hash and the tunable values in gait.json, `wingc
//! simulate` refuses a gait of another hash or other tunable values (exit 1, naming both)
//! unless `--allow-foreign-gait`, and `wingc compile --real float|double` picks the header's
//! precision.

use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

mod common;
use common::{stderr, wingc};

/// `wingc simulate triangular --gait GAIT` with a short run, plus `extra` flags.
fn simulate(gait: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "simulate",
        "triangular",
        "--gait",
        gait.to_str().expect("utf-8"),
        "--model",
        "reduced",
        "--periods",
        "1",
        "--steps-per-period",
        "40",
        "--average-periods",
        "1",
        "--out",
        out.to_str().expect("utf-8"),
    ];
    args.extend_from_slice(extra);
    wingc(&args)
}

#[test]
fn simulate_refuses_a_foreign_gait_unless_allowed() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let gdir = tmp.path().join("g");
    let o = wingc(&["gait", "optimal", "triangular", "--omega", "4", "--out", gdir.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let gait = gdir.join("gait.json");
    let text = std::fs::read_to_string(&gait).expect("gait.json");
    let g: Value = serde_json::from_str(&text).expect("json");
    let hash = format!("0x{:016x}", wing_models::triangular::MODEL_HASH);
    assert_eq!(g["model_hash"], Value::String(hash.clone()));
    let defaults = wing_models::default_params("triangular").expect("defaults");
    for (name, value) in wing_models::tunable_names("triangular").expect("names").iter().zip(&defaults) {
        assert_eq!(g["tunables"][*name].as_f64(), Some(*value), "tunable {name}");
    }
    let table = std::fs::read_to_string(gdir.join("gait_table.h")).expect("gait_table.h");
    assert!(
        table.contains(&format!("#define TRIANGULAR_GAIT_MODEL_HASH {hash}ULL")),
        "the table checks the model hash"
    );

    // the same model at the same values: accepted
    let o = simulate(&gait, &tmp.path().join("s0"), &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    // other tunable values: refused, naming both, and nothing written
    let o = simulate(&gait, &tmp.path().join("s1"), &["--set", "k=0.006"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("k=0.005692090731") && err.contains("k=0.006"), "{err}");
    assert!(err.contains("--allow-foreign-gait"), "{err}");
    assert!(!tmp.path().join("s1").exists(), "a refused run writes nothing");
    // ... unless allowed
    let o = simulate(&gait, &tmp.path().join("s2"), &["--set", "k=0.006", "--allow-foreign-gait"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    // another model hash: refused, naming both hashes
    let foreign = tmp.path().join("foreign.json");
    std::fs::write(&foreign, text.replace(&hash, "0x0000000000000001")).expect("write");
    let o = simulate(&foreign, &tmp.path().join("s3"), &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("0x0000000000000001") && err.contains(&hash), "{err}");
    let o = simulate(&foreign, &tmp.path().join("s4"), &["--allow-foreign-gait"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    // a gait.json written before the fields existed still loads and runs
    let mut old: Value = serde_json::from_str(&text).expect("json");
    let obj = old.as_object_mut().expect("an object");
    obj.remove("model_hash");
    obj.remove("tunables");
    let old_path = tmp.path().join("old.json");
    std::fs::write(&old_path, serde_json::to_string(&old).expect("json")).expect("write");
    let o = simulate(&old_path, &tmp.path().join("s5"), &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // ... but one with only one of the two was edited: refused
    for (kept, cut) in [("model_hash", "tunables"), ("tunables", "model_hash")] {
        let mut edited: Value = serde_json::from_str(&text).expect("json");
        edited.as_object_mut().expect("an object").remove(cut);
        let path = tmp.path().join(format!("only_{kept}.json"));
        std::fs::write(&path, serde_json::to_string(&edited).expect("json")).expect("write");
        let o = simulate(&path, &tmp.path().join(format!("s_{kept}")), &[]);
        assert_eq!(o.status.code(), Some(1), "{kept}: {}", stderr(&o));
        assert!(stderr(&o).contains("foreign"), "{}", stderr(&o));
    }
}

#[test]
fn compile_writes_the_header_in_the_precision_asked() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let float_h = tmp.path().join("f.h");
    let double_h = tmp.path().join("d.h");
    let o = wingc(&["compile", "triangular", "--c", float_h.to_str().expect("utf-8"), "--real", "float"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = wingc(&["compile", "triangular", "--c", double_h.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let f = std::fs::read_to_string(&float_h).expect("float header");
    let d = std::fs::read_to_string(&double_h).expect("double header");
    assert!(f.contains("typedef float triangular_real;") && f.contains("#define TRIANGULAR_REAL_IS_FLOAT 1"));
    assert!(d.contains("typedef double triangular_real;") && d.contains("#define TRIANGULAR_REAL_IS_FLOAT 0"));
    // the default is the checked-in header, byte for byte
    let generated = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/triangular.h");
    assert_eq!(d, std::fs::read_to_string(generated).expect("generated header"));
    // the same model hash in both precisions
    let hash = format!("#define TRIANGULAR_MODEL_HASH 0x{:016x}ULL", wing_models::triangular::MODEL_HASH);
    assert!(f.contains(&hash) && d.contains(&hash));
    let o = wingc(&["compile", "triangular", "--c", float_h.to_str().expect("utf-8"), "--real", "half"]);
    assert_eq!(o.status.code(), Some(2), "an unknown precision is a usage error: {}", stderr(&o));
}

#[test]
fn a_float_gait_table_compiles_with_the_float_model_header() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let gdir = tmp.path().join("g");
    let o = wingc(&["gait", "optimal", "triangular", "--omega", "4", "--real", "float", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "--real without --out is accepted: {}", stderr(&o));
    let o = wingc(&[
        "gait",
        "optimal",
        "triangular",
        "--omega",
        "4",
        "--real",
        "float",
        "--out",
        gdir.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let table = std::fs::read_to_string(gdir.join("gait_table.h")).expect("gait_table.h");
    assert!(
        table.contains("typedef float triangular_gait_real;") && table.contains("#define TRIANGULAR_GAIT_OMEGA 4.0f"),
        "{table}"
    );
    let header = tmp.path().join("triangular.h");
    let o = wingc(&["compile", "triangular", "--c", header.to_str().expect("utf-8"), "--real", "float"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    if !Command::new("gcc").arg("--version").output().is_ok_and(|o| o.status.success()) {
        assert!(std::env::var_os("WINGC_REQUIRE_GCC").is_none(), "gcc not found but WINGC_REQUIRE_GCC is set");
        eprintln!("SKIPPED: gcc not found; the float table was not compiled");
        return;
    }
    let main = tmp.path().join("main.c");
    std::fs::write(
        &main,
        "#include \"triangular.h\"\n#include \"gait_table.h\"\n\
         int main(void) { return triangular_gait_amplitude[0] >= 0.0f ? 0 : 1; }\n",
    )
    .expect("write main.c");
    let o = Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-Wdouble-promotion", "-Wconversion", "-c"])
        .arg("-I")
        .arg(tmp.path())
        .arg("-I")
        .arg(&gdir)
        .arg(&main)
        .arg("-o")
        .arg(tmp.path().join("main.o"))
        .output()
        .expect("gcc runs");
    assert!(o.status.success(), "{}", stderr(&o));
}
