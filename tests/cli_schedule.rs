//! `wingc gait schedule`: schedule.json with its provenance, the grid gaits, the midpoint
//! errors and the C header; bad requests (empty or inverted speed range, too few speeds, a
//! frequency with no gait) fail with exit status 1 and write nothing.

mod common;

use common::{code, json, num, read_json, stderr, wingc};

#[test]
fn a_schedule_writes_json_and_header_with_provenance() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("s");
    let o = out.to_str().expect("utf-8");
    let printed = json(&wingc(&[&common::SMALL_SCHEDULE[..], &[o, "--json"]].concat()));
    let file = read_json(&out.join("schedule.json"));
    assert_eq!(printed, file, "--json prints schedule.json");
    assert_eq!(file["model"], "triangular");
    assert!(file["model_hash"].as_str().is_some_and(|h| h.starts_with("0x") && h.len() == 18));
    assert!(num(&file["tunables"]["k"]) > 0.0);
    assert_eq!(file["real"], "double");
    assert_eq!(file["frequency"]["fixed"], 4.0);
    let points = file["points"].as_array().expect("points");
    assert_eq!(points.len(), 4);
    let speeds: Vec<f64> = points.iter().map(|p| num(&p["speed"])).collect();
    for (k, v) in speeds.iter().enumerate() {
        assert!((v - (0.1 + 0.1 * k as f64)).abs() < 1e-12, "grid {speeds:?}");
        let p = &points[k];
        assert_eq!(p["z"].as_array().expect("z").len(), 400);
        assert_eq!(p["joints"].as_array().expect("joints").len(), 400);
        // the grid gait swims at its design speed in the averaged equation (10)
        assert!((num(&p["speed_check"]) / v - 1.0).abs() < 1e-9);
        assert!(p["validity"]["warnings"].is_array());
    }
    let mids = file["midpoints"].as_array().expect("midpoints");
    assert_eq!(mids.len(), 3);
    for m in mids {
        assert!(num(&m["effort_error"]).is_finite() && num(&m["speed_error"]).is_finite());
        assert!((num(&m["speed_solved"]) / num(&m["speed"]) - 1.0).abs() < 1e-9);
    }
    let header = std::fs::read_to_string(out.join("triangular_schedule.h")).expect("header");
    assert!(header.contains("#define TRIANGULAR_SCHEDULE_N 4 "));
    assert!(header.contains(&format!(
        "#define TRIANGULAR_SCHEDULE_MODEL_HASH {}ULL",
        file["model_hash"].as_str().expect("hash")
    )));
    // the table names the interpolation and the clamping
    let table = wingc(&[
        "gait",
        "schedule",
        "triangular",
        "--speeds",
        "0.1..0.4",
        "--n",
        "2",
        "--omega",
        "4",
        "--real",
        "float",
    ]);
    assert_eq!(code(&table), 0, "{}", stderr(&table));
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.contains("midpoint errors") && text.contains("clamped"), "{text}");
}

#[test]
fn bad_requests_fail_and_write_nothing() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("s");
    let o = out.to_str().expect("utf-8");
    for (args, says) in [
        (vec!["--speeds", "0.4..0.1", "--omega", "4"], "0 < LO < HI"),
        (vec!["--speeds", "0.2..0.2", "--omega", "4"], "0 < LO < HI"),
        (vec!["--speeds", "fast", "--omega", "4"], "LO..HI"),
        (vec!["--speeds", "0.1..0.4", "--n", "1", "--omega", "4"], "2 to 10000 grid speeds"),
        // a grid of a trillion speeds would allocate hundreds of terabytes: refused first
        (vec!["--speeds", "0.1..0.4", "--n", "1000000000000", "--omega", "4"], "2 to 10000 grid speeds"),
        (vec!["--speeds", "0.1..0.4", "--omega=-1"], "positive frequency"),
        (vec!["--speeds", "0.1..0.4", "--search", "5..1"], "--search"),
        (vec!["--speeds", "0.1..0.4", "--omega", "4", "--modes", "0"], "--modes"),
        (vec!["--speeds", "0.1..0.4", "--omega", "4", "--modes", "404"], "--modes must be between 1 and"),
        // a speed no gait reaches at this frequency: K + v Lambda makes A(w) singular
        (vec!["--speeds", "1000..2000", "--n", "2", "--omega", "4"], "no gait for the speed"),
        // K + v Lambda is singular at w = 0: no gait swims at w = 1e-9 rad/s
        (vec!["--speeds", "0.1..0.4", "--n", "2", "--omega", "1e-9"], "no gait for the speed 0.1 m/s"),
    ] {
        let mut all = vec!["gait", "schedule", "triangular", "--out", o];
        all.extend(args.iter().copied());
        let r = wingc(&all);
        assert_eq!(code(&r), 1, "{args:?}: {}", stderr(&r));
        assert!(stderr(&r).contains(says), "{args:?}: {}", stderr(&r));
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

#[test]
fn eight_grid_speeds_interpolate_within_one_percent_on_the_full_and_the_reduced_model() {
    let dir = tempfile::tempdir().expect("temp dir");
    for modes in [None, Some("24")] {
        let out = dir.path().join(format!("s{}", modes.unwrap_or("full")));
        let mut args = vec!["gait", "schedule", "triangular", "--speeds", "0.1..0.4", "--n", "8", "--omega", "4"];
        args.extend(modes.map(|r| ["--modes", r]).iter().flatten());
        args.extend(["--json", "--out", out.to_str().expect("utf-8")]);
        let file = json(&wingc(&args));
        let mids = file["midpoints"].as_array().expect("midpoints");
        assert_eq!(mids.len(), 7);
        for m in mids {
            // the interpolated gait against the gait solved at the midpoint speed
            let (e, s) = (num(&m["effort_error"]), num(&m["speed_error"]));
            assert!(e.abs() < 0.01 && s.abs() < 0.01, "{modes:?} at {}: effort {e}, speed {s}", m["speed"]);
        }
    }
}
