//! `wingc reduce --out --state-space`, `wingc compile --modes / --plant` and
//! `wingc simulate --modes`: the files, the plant header from a plant file equal to the one
//! `reduce` writes, and bad input (a zero or too large R, a non-positive sample time, a
//! plant of another model, --modes with the bilinear equations) failing with exit status 1
//! and nothing written.

mod common;

use common::{code, read_json, stderr, wingc};

fn s(p: &std::path::Path) -> &str {
    p.to_str().expect("utf-8 path")
}

#[test]
fn reduce_writes_the_plant_and_the_state_space_and_compile_reads_the_plant_back() {
    let tmp = tempfile::tempdir().expect("tmp");
    let dir = tmp.path().join("r8");
    let o = wingc(&[
        "reduce",
        "triangular",
        "--modes",
        "8",
        "--basis",
        "modal",
        "--omega",
        "4",
        "--out",
        s(&dir),
        "--state-space",
        "0.02",
        "--real",
        "float",
        "-q",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    for f in [
        "plant.json",
        "triangular_plant.h",
        "state_space.json",
        "triangular_ss.h",
        "ss_A.npy",
        "ss_B.npy",
        "ss_C.npy",
        "ss_D.npy",
    ] {
        assert!(dir.join(f).is_file(), "{f} written");
    }
    let ss = read_json(&dir.join("state_space.json"));
    assert_eq!(ss["nx"], 17);
    assert_eq!(ss["outputs"][0]["name"], "forward_velocity");
    assert_eq!(ss["outputs"][1]["name"], "joint_angle_0");
    let outputs = ss["outputs"].as_array().expect("outputs");
    assert!(outputs.iter().any(|o| o["name"] == "z_right_tip") && outputs.iter().any(|o| o["name"] == "z_left_root"));
    let plant = read_json(&dir.join("plant.json"));
    assert_eq!(plant["r"], 8);
    let header = tmp.path().join("p.h");
    let o =
        wingc(&["compile", "triangular", "--plant", s(&dir.join("plant.json")), "--c", s(&header), "--real", "float"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let a = std::fs::read_to_string(&header).expect("header");
    let b = std::fs::read_to_string(dir.join("triangular_plant.h")).expect("header");
    assert_eq!(a, b, "compile --plant emits what reduce wrote");
    assert!(a.contains("#define TRIANGULAR_PLANT_R 8") && a.contains("typedef float triangular_plant_real;"));
    // a plant file edited to another model hash, and a plant of another model
    let text = std::fs::read_to_string(dir.join("plant.json")).expect("plant");
    let hash = plant["model_hash"].as_str().expect("hash");
    let foreign = tmp.path().join("foreign.json");
    std::fs::write(&foreign, text.replace(hash, "0x0123456789abcdef")).expect("write");
    let out = tmp.path().join("never.h");
    let o = wingc(&["compile", "triangular", "--plant", s(&foreign), "--c", s(&out)]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("model hash 0x0123456789abcdef"), "{}", stderr(&o));
    let o = wingc(&["compile", "high_aspect_single", "--plant", s(&dir.join("plant.json")), "--c", s(&out)]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("not of `high_aspect_single`"), "{}", stderr(&o));
    // the plant was made at the defaults: compiling it for other values is refused, and
    // the same values given explicitly are accepted
    let k = plant["tunables"]["k"].as_f64().expect("k recorded");
    let other = format!("k={}", k * 1.01);
    let o = wingc(&["compile", "triangular", "--set", &other, "--plant", s(&dir.join("plant.json")), "--c", s(&out)]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("made with tunables") && stderr(&o).contains(&other), "{}", stderr(&o));
    assert!(!stderr(&o).contains("error: error:"), "one prefix: {}", stderr(&o));
    assert!(!out.exists(), "nothing written");
    let same = format!("k={k}");
    let o = wingc(&["compile", "triangular", "--set", &same, "--plant", s(&dir.join("plant.json")), "--c", s(&out)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // a plant edited to other values than the defaults is refused at the defaults
    let edited = tmp.path().join("edited.json");
    let mut p = plant.clone();
    p["tunables"]["k"] = serde_json::json!(k * 2.0);
    std::fs::write(&edited, serde_json::to_string(&p).expect("json")).expect("write");
    let never = tmp.path().join("never2.h");
    let o = wingc(&["compile", "triangular", "--plant", s(&edited), "--c", s(&never)]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains(&format!("k={}", k * 2.0)), "{}", stderr(&o));
    assert!(!never.exists(), "nothing written");
}

#[test]
fn bad_sizes_sample_times_and_equations_fail_before_writing() {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("out");
    let header = tmp.path().join("x.h");
    for dt in ["--state-space=0", "--state-space=-0.5"] {
        let o = wingc(&["reduce", "triangular", "--modes", "8", "--out", s(&out), dt, "-q"]);
        assert_eq!(code(&o), 1, "dt = {dt}");
        assert!(stderr(&o).contains("positive sample time"), "{}", stderr(&o));
    }
    for r in ["0", "404"] {
        let o = wingc(&["compile", "triangular", "--modes", r, "--c", s(&header)]);
        assert_eq!(code(&o), 1, "compile --modes {r}");
        assert!(stderr(&o).contains("--modes must be between 1 and"), "{}", stderr(&o));
    }
    let o = wingc(&["compile", "triangular", "--modes", "8", "--rust", s(&header)]);
    assert_eq!(code(&o), 2, "the reduced plant is C only");
    // a gait to simulate
    let gdir = tmp.path().join("g");
    let o = wingc(&["gait", "optimal", "triangular", "--omega", "4", "--out", s(&gdir), "-q"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let gait = gdir.join("gait.json");
    let o = wingc(&[
        "simulate",
        "triangular",
        "--gait",
        s(&gait),
        "--model",
        "bilinear",
        "--modes",
        "24",
        "--out",
        s(&out),
    ]);
    assert_eq!(code(&o), 2, "a combination of flags that cannot go together");
    assert!(stderr(&o).contains("needs --model reduced"), "{}", stderr(&o));
    for r in ["0", "404"] {
        let o = wingc(&[
            "simulate",
            "triangular",
            "--gait",
            s(&gait),
            "--model",
            "reduced",
            "--modes",
            r,
            "--out",
            s(&out),
        ]);
        assert_eq!(code(&o), 1, "simulate --modes {r}: {}", stderr(&o));
        assert!(stderr(&o).contains("--modes must be between 1 and"), "{}", stderr(&o));
    }
    assert!(!out.exists() && !header.exists(), "nothing written");
    // and a good run: the plant on R = 24 swims at the full-coordinate reduced speed
    let runs: Vec<f64> = [Some("24"), None]
        .iter()
        .map(|r| {
            let dir = tmp.path().join(format!("sim{}", r.unwrap_or("full")));
            let mut args = vec![
                "simulate",
                "triangular",
                "--gait",
                s(&gait),
                "--model",
                "reduced",
                "--periods",
                "6",
                "--out",
                s(&dir),
                "--json",
            ];
            if let Some(r) = r {
                args.extend(["--modes", r]);
            }
            let o = wingc(&args);
            assert_eq!(code(&o), 0, "{}", stderr(&o));
            common::num(&common::json(&o)["mean_velocity"])
        })
        .collect();
    assert!((runs[0] / runs[1] - 1.0).abs() < 1e-3, "R = 24 {} vs full {}", runs[0], runs[1]);
}

/// In double the plant file must read back to the last bit (serde_json's default parser
/// rounds some numbers an ulp off): the header made from plant.json is the one `reduce`
/// wrote from the numbers in memory.
#[test]
fn a_double_plant_header_from_the_plant_file_is_byte_identical() {
    let tmp = tempfile::tempdir().expect("tmp");
    let dir = tmp.path().join("r24");
    let o = wingc(&["reduce", "triangular", "--modes", "24", "--omega", "4", "--out", s(&dir), "-q"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let header = tmp.path().join("p.h");
    let o = wingc(&["compile", "triangular", "--plant", s(&dir.join("plant.json")), "--c", s(&header)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let a = std::fs::read_to_string(&header).expect("header");
    let b = std::fs::read_to_string(dir.join("triangular_plant.h")).expect("header");
    assert!(a.contains("typedef double triangular_plant_real;"), "a double header");
    assert!(a == b, "compile --plant differs from what reduce wrote in double");
}
