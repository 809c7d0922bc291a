//! `wingc gait basic|optimal` on the command line: exit codes, the files of the result
//! directory, the JSON fields of gait.json (docs/gait-json.md), and the gait table that
//! examples/c-controller compiles.

use std::path::Path;
use std::process::Command;

mod common;
use common::{code, json, num, read_json, stderr, wingc};

/// Rows of a CSV file without its header, and the header.
fn csv(p: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(p).expect("CSV file");
    let mut lines = text.lines();
    let header = lines.next().expect("header").split(',').map(String::from).collect();
    (header, lines.map(|l| l.split(',').map(String::from).collect()).collect())
}

/// The NPY header's shape, e.g. `(400, 8)`.
fn npy_shape(p: &Path) -> String {
    let bytes = std::fs::read(p).expect("NPY file");
    assert_eq!(&bytes[..6], b"\x93NUMPY");
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = String::from_utf8_lossy(&bytes[10..10 + len]).into_owned();
    let start = header.find("'shape': (").expect("shape") + 10;
    let end = start + header[start..].find(')').expect("shape end");
    header[start..end].replace(' ', "")
}

/// `dir/stem.png` decodes as a PNG of a readable size with some content, and
/// `dir/stem.svg` is an SVG document.
fn assert_figure(dir: &Path, stem: &str) {
    let png_path = dir.join(format!("{stem}.png"));
    let bytes = std::fs::read(&png_path).unwrap_or_else(|e| panic!("{}: {e}", png_path.display()));
    let mut decoder = png::Decoder::new(bytes.as_slice());
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().unwrap_or_else(|e| panic!("{stem}.png does not decode: {e}"));
    let mut pixels = vec![0u8; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut pixels).unwrap_or_else(|e| panic!("{stem}.png does not decode: {e}"));
    assert!(frame.width >= 300 && frame.height >= 200, "{stem}.png is {}x{}", frame.width, frame.height);
    let px = &pixels[..frame.buffer_size()];
    assert!(px.iter().any(|&c| c < 128), "{stem}.png has no dark pixel");
    let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).expect("SVG beside the PNG");
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{stem}.svg is not an SVG");
}

#[test]
fn optimal_gait_at_a_fixed_frequency_writes_every_file() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let dir = tmp.path().join("w4");
    let o = wingc(&["gait", "optimal", "triangular", "--omega", "4", "--out", dir.to_str().expect("utf-8")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    for key in ["gamma", "v_y", "sym / anti fraction", "body amplitudes", "chordwise waves", "check z^H Y z"] {
        assert!(table.contains(key), "the table lacks `{key}`:\n{table}");
    }
    let g = read_json(&dir.join("gait.json"));
    assert_eq!(g["kind"], "optimal");
    assert_eq!(num(&g["omega"]), 4.0);
    let gamma = num(&g["gamma"]);
    assert!(gamma > 0.0);
    // the residual checks of docs/gait-json.md, as written
    let c = &g["checks"];
    assert!((num(&c["z_y_z"]) - 1.0).abs() < 1e-10);
    assert!((num(&c["mean_u_u"]) - gamma).abs() < 1e-10 * gamma);
    assert!((num(&c["speed"]) - num(&g["v_y"])).abs() < 1e-8 * num(&g["v_y"]));
    let n_masses = g["theta"]["masses"].as_array().expect("masses").len();
    let n_inputs = g["inputs"].as_array().expect("inputs").len();
    assert_eq!((n_masses, n_inputs), (400, 400));
    assert_eq!(g["theta"]["angles"].as_array().expect("angles").len(), 3);
    let sym = num(&g["theta"]["symmetric_fraction"]);
    let anti = num(&g["theta"]["antisymmetric_fraction"]);
    assert!((sym + anti - 1.0).abs() < 1e-9);
    assert!(g["branches"]["gamma_sym"].is_number() && g["branches"]["gamma_anti"].is_number());
    assert_eq!(g["theta"]["snapshots"].as_array().expect("snapshots").len(), 4);

    // arrays beside gait.json agree with it
    let (h, rows) = csv(&dir.join("theta.csv"));
    assert_eq!(h, ["index", "wing", "row", "span_index", "x", "y", "z", "amplitude", "phase", "re", "im"]);
    assert_eq!(rows.len(), n_masses);
    for (row, m) in rows.iter().zip(g["theta"]["masses"].as_array().expect("masses")) {
        let a: f64 = row[7].parse().expect("amplitude");
        assert!((a - num(&m["amplitude"])).abs() <= 1e-15 * a.abs().max(1e-300));
        assert_eq!(row[3], m["span_index"].to_string());
    }
    let (h, rows) = csv(&dir.join("inputs.csv"));
    assert_eq!(h[..6], ["index", "joint", "mass", "wing", "amplitude", "phase"]);
    assert_eq!(rows.len(), n_inputs);
    let (h, rows) = csv(&dir.join("angles.csv"));
    assert_eq!(h[0], "name");
    assert_eq!(rows.iter().map(|r| r[0].as_str()).collect::<Vec<_>>(), ["yaw", "roll", "pitch"]);
    assert_eq!(npy_shape(&dir.join("theta.npy")), "400,11");
    assert_eq!(npy_shape(&dir.join("theta_amplitude.npy")), "403,");
    assert_eq!(npy_shape(&dir.join("inputs.npy")), "400,8");
    assert_eq!(npy_shape(&dir.join("z_phase.npy")), "400,");
    assert_eq!(npy_shape(&dir.join("snapshots.npy")), "4,403");
    // the figures that fit an optimal gait of a free-body model
    for stem in ["contours", "snapshots", "body_angles"] {
        assert_figure(&dir, stem);
    }
    assert!(!dir.join("gamma_curve.png").exists(), "a fixed frequency has no cost curve");

    // the gait table: the format examples/c-controller reads, same numbers as gait.json
    let h = std::fs::read_to_string(dir.join("gait_table.h")).expect("gait_table.h");
    assert!(h.contains("#define TRIANGULAR_GAIT_MODEL \"triangular\""));
    assert!(h.contains("#define TRIANGULAR_GAIT_OMEGA 4.0"));
    assert!(h.contains("#define TRIANGULAR_GAIT_N 400"));
    let first_amp = num(&g["inputs"][0]["amplitude"]);
    assert!(h.contains(&format!("{first_amp:.17e}")), "gait_table.h lacks the first amplitude");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let main_c = root.join("examples/c-controller/replay.c");
    assert!(main_c.is_file(), "the replay example {} is missing", main_c.display());
    {
        // the C controller compiles against it and prints one period of torques
        std::fs::copy(&main_c, tmp.path().join("main.c")).expect("copy replay.c");
        std::fs::copy(dir.join("gait_table.h"), tmp.path().join("gait_table.h")).expect("copy table");
        let exe = tmp.path().join("controller");
        let cc = Command::new("gcc")
            .args(["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-I"])
            .arg(root.join("generated"))
            .arg("-I")
            .arg(tmp.path())
            .arg(tmp.path().join("main.c"))
            .arg("-o")
            .arg(&exe)
            .arg("-lm")
            .output()
            .expect("gcc runs");
        assert!(cc.status.success(), "the controller does not compile: {}", stderr(&cc));
        let run = Command::new(&exe).arg("2").output().expect("controller runs");
        assert!(run.status.success());
        let out = String::from_utf8_lossy(&run.stdout);
        let line: Vec<&str> = out.lines().nth(1).expect("first tick").split(',').collect();
        // u_0(0) = amplitude cos(2 pi phase)
        let u0: f64 = line[1].parse().expect("torque");
        let expect = first_amp * (2.0 * std::f64::consts::PI * num(&g["inputs"][0]["phase"])).cos();
        assert!((u0 - expect).abs() <= 1e-6 * first_amp, "u_0(0) = {u0}, expected {expect}");
    }
}

#[test]
fn json_output_and_branches() {
    let full = json(&wingc(&["gait", "optimal", "triangular", "--omega", "8", "--json"]));
    let anti = json(&wingc(&["gait", "optimal", "triangular", "--omega", "8", "--branch", "anti", "--json"]));
    let sym = json(&wingc(&["gait", "optimal", "triangular", "--omega", "8", "--branch", "sym", "--json"]));
    assert_eq!(anti["branch"], "antisymmetric");
    assert_eq!(sym["branch"], "symmetric");
    // both branches give the better gait
    let best = num(&anti["gamma"]).min(num(&sym["gamma"]));
    assert!((num(&full["gamma"]) - best).abs() <= 1e-9 * best);
    assert!(num(&sym["theta"]["symmetric_fraction"]) > 1.0 - 1e-9);
    assert!(num(&anti["theta"]["antisymmetric_fraction"]) > 1.0 - 1e-9);
    // weighted costs: the criterion is recorded, and adding power can only raise gamma
    let mixed =
        json(&wingc(&["gait", "optimal", "triangular", "--omega", "8", "--cost", "1*effort+0.1*power", "--json"]));
    assert_eq!(mixed["cost_criterion"], "effort,power=0.1");
    assert!(num(&mixed["gamma"]) > num(&full["gamma"]));
    let same =
        json(&wingc(&["gait", "optimal", "triangular", "--omega", "8", "--cost", "effort=1,power=0.1", "--json"]));
    assert_eq!(num(&same["gamma"]), num(&mixed["gamma"]));
    // a tunable override changes the model
    let stiff = json(&wingc(&["gait", "optimal", "triangular", "--omega", "8", "--set", "k=0.05", "--json"]));
    assert!((num(&stiff["gamma"]) - num(&full["gamma"])).abs() > 1e-6 * num(&full["gamma"]));
}

#[test]
fn search_gives_the_curve_and_its_minimum() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let dir = tmp.path().join("s");
    let o = wingc(&[
        "gait",
        "optimal",
        "triangular",
        "--search",
        "2..12",
        "--grid",
        "16",
        "--quiet",
        "--out",
        dir.to_str().expect("utf-8"),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let g = read_json(&dir.join("gait.json"));
    let curve = &g["curve"];
    let points = curve["points"].as_array().expect("points");
    assert_eq!(points.len(), 16);
    let w = num(&g["omega"]);
    assert!((2.0..=12.0).contains(&w));
    let gamma = num(&g["gamma"]);
    for p in points {
        for key in ["gamma_sym", "gamma_anti"] {
            if let Some(v) = p[key].as_f64() {
                assert!(v >= gamma * (1.0 - 1e-9), "grid point {p} below the optimum {gamma}");
            }
        }
    }
    assert!(!curve["crossings"].as_array().expect("crossings").is_empty());
    let (h, rows) = csv(&dir.join("curve.csv"));
    assert_eq!(h, ["omega", "gamma", "gamma_sym", "gamma_anti"]);
    assert_eq!(rows.len(), 16);
    // gamma is the optimum of the two branches at each frequency, NaN only where both are infeasible
    let parse = |s: &str| -> f64 { s.parse().unwrap_or(f64::NAN) };
    for row in &rows {
        let (g, gs, ga) = (parse(&row[1]), parse(&row[2]), parse(&row[3]));
        let best = gs.min(ga);
        assert!(g == best || (g.is_nan() && best.is_nan()), "curve.csv row {row:?}: gamma is not min(sym, anti)");
    }
    assert!(rows.iter().any(|r| parse(&r[1]).is_finite()), "the gamma column is all NaN");
    assert_eq!(npy_shape(&dir.join("curve.npy")), "16,4");
    for stem in ["gamma_curve", "contours", "snapshots", "body_angles"] {
        assert_figure(&dir, stem);
    }
    // the model's gait block gives the range when no flag does
    let o = wingc(&["gait", "optimal", "triangular", "--grid", "8", "--quiet", "--json"]);
    let g = json(&o);
    assert_eq!((num(&g["curve"]["lo"]), num(&g["curve"]["hi"])), (0.2, 50.0));
}

/// `--surrogate` reports the grid search's optimum, says how it sampled, marks the minima
/// it left unrefined, and writes the same files (the curve is its samples).
#[test]
fn surrogate_search_reports_the_grid_optimum_and_how_it_sampled() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let dir = tmp.path().join("s");
    let out = dir.to_str().expect("utf-8");
    let o = wingc(&["gait", "optimal", "triangular", "--search", "0.2..50", "--surrogate", "--quiet", "--out", out]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let s = read_json(&dir.join("gait.json"));
    let g = json(&wingc(&["gait", "optimal", "triangular", "--search", "0.2..50", "--json"]));
    assert!((num(&s["gamma"]) / num(&g["gamma"]) - 1.0).abs() <= 1e-9);
    assert!((num(&s["omega"]) / num(&g["omega"]) - 1.0).abs() <= 4e-6);
    assert_eq!(s["branch"], g["branch"]);
    let curve = &s["curve"];
    let summary = &curve["surrogate"];
    let points = curve["points"].as_array().expect("points");
    assert_eq!(summary["samples"].as_u64(), Some(points.len() as u64));
    assert_eq!(summary["options"]["coarse"].as_u64(), Some(24));
    assert!(g["curve"].get("surrogate").is_none(), "a grid search has no surrogate object");
    assert!(num(&curve["evaluations"]) < num(&g["curve"]["evaluations"]));
    assert!(curve["crossings"].as_array().expect("crossings").is_empty());
    let minima = curve["local_minima"].as_array().expect("minima");
    assert!(minima.iter().any(|m| m["refined"] == false), "the triangular curve has minima far above the best");
    assert!(minima[0].get("refined").is_none(), "the optimum is refined (the field is only written when false)");
    let (_, rows) = csv(&dir.join("curve.csv"));
    assert_eq!(rows.len(), points.len());
    assert_figure(&dir, "gamma_curve");
    let table = wingc(&["gait", "optimal", "triangular", "--search", "0.2..50", "--surrogate"]);
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.contains("surrogate samples") && text.contains("not refined"), "{text}");
}

#[test]
fn basic_gait_scaled_unit_and_infeasible() {
    let g = json(&wingc(&["gait", "basic", "high_aspect_single", "--omega", "20", "--json"]));
    assert_eq!(g["kind"], "basic");
    let b = &g["basic"];
    assert!(num(&b["lambda_o"]) > 0.0);
    assert!((num(&b["speed"]) - num(&g["v_y"])).abs() < 1e-9 * num(&g["v_y"]));
    // every spanwise joint actuated and the body fixed: the actuators produce the shape
    assert!(num(&b["torque_residual"]) <= 1e-9, "{b}");
    assert_eq!(g["inputs"].as_array().expect("inputs").len(), g["theta"]["masses"].as_array().expect("masses").len());
    let w = g["theta"]["wave_counts"].as_array().expect("waves");
    assert_eq!(w.len(), 2);
    // without a frequency: the unit shape, largest amplitude 1
    let u = json(&wingc(&["gait", "basic", "high_aspect_single", "--json"]));
    let amax =
        u["theta"]["masses"].as_array().expect("masses").iter().map(|m| num(&m["amplitude"])).fold(0.0, f64::max);
    assert!((amax - 1.0).abs() < 1e-12);
    assert!(u["basic"]["scale"].is_null());
    // below the minimum frequency no amplitude reaches v_y: a clear message, exit 1
    let min_w = num(&u["basic"]["min_omega"]);
    let below = format!("{}", 0.5 * min_w);
    let o = wingc(&["gait", "basic", "high_aspect_single", "--omega", &below]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("no amplitude of the basic gait"), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
}

#[test]
fn basic_gait_takes_the_same_output_flags_and_writes_its_figures() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let dir = tmp.path().join("b");
    let o =
        wingc(&["gait", "basic", "high_aspect_single", "--omega", "20", "-q", "--out", dir.to_str().expect("utf-8")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("basic gait (8)"), "{out}");
    assert!(!out.contains("wrote"), "-q still reports the files: {out}");
    for stem in ["contours", "snapshots"] {
        assert_figure(&dir, stem);
    }
    // a single wing with its rotation fixed has no body angles to draw
    assert!(!dir.join("body_angles.png").exists());
    // the long forms of the branch names are accepted as well
    let sym = json(&wingc(&["gait", "optimal", "triangular", "--omega", "8", "--branch", "symmetric", "--json"]));
    assert_eq!(sym["branch"], "symmetric");
}

#[test]
fn usage_and_model_errors_have_their_exit_codes() {
    for (args, want) in [
        (&["gait", "optimal", "triangular", "--omega", "4", "--search", "1..2"][..], 2),
        (&["gait", "optimal", "triangular", "--search", "5..1"][..], 2),
        (&["gait", "optimal", "triangular", "--search", "0..1"][..], 2),
        (&["gait", "optimal", "triangular", "--omega", "-1"][..], 2),
        (&["gait", "optimal", "triangular", "--omega", "4", "--cost", "speed"][..], 2),
        (&["gait", "optimal", "triangular", "--omega", "4", "--branch", "left"][..], 2),
        (&["gait", "optimal", "triangular", "--omega", "4", "--surrogate"][..], 2),
        (&["gait", "optimal", "triangular", "--search", "1..50", "--surrogate", "--grid", "12"][..], 2),
        (&["gait", "optimal", "triangular", "--omega", "4", "--set", "k"][..], 2),
        (&["gait", "optimal", "high_aspect_single"][..], 2),
        (&["gait", "optimal", "triangular", "--omega", "4", "--set", "nope=1"][..], 1),
        (&["gait", "optimal", "high_aspect_single", "--omega", "4", "--branch", "sym"][..], 1),
        (&["gait", "optimal", "no_such_model", "--omega", "4"][..], 1),
        (&["gait", "basic", "triangular", "--set", "v_y=-1"][..], 1),
    ] {
        let o = wingc(args);
        assert_eq!(code(&o), want, "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).trim().is_empty(), "{args:?} says nothing");
    }
    // a tunable set where the model has no physical meaning is refused before any solve
    // (the compiler checks the defaults only); zero stiffness is a model, negative is not
    let o = wingc(&["gait", "optimal", "triangular", "--omega", "4", "--set", "k=-5e-3"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let says = stderr(&o);
    assert!(says.contains("stiffness") && says.contains("zero or positive") && says.contains("k = -0.005"), "{says}");
}

#[test]
fn frequencies_with_no_usable_gait_fail_and_write_nothing() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let out = tmp.path().join("never");
    let o = out.to_str().expect("utf-8");
    for (args, says) in [
        // K + v_y Lambda is singular at w = 0: the solve at w = 1e-9 does not swim at v_y
        (&["gait", "optimal", "triangular", "--omega", "1e-9", "--out", o][..], "numerically singular"),
        (&["gait", "optimal", "triangular", "--omega", "1e-9", "--modes", "24", "--out", o][..], "is singular at w"),
        // the antisymmetric inputs alone reach no speed at w = 1e-9
        (&["gait", "optimal", "triangular", "--omega", "1e-9", "--branch", "anti", "--out", o][..], "infeasible"),
        // below min_omega no amplitude of the basic shape reaches v_y
        (&["gait", "basic", "triangular", "--omega", "4", "--out", o][..], "no amplitude"),
        (&["gait", "basic", "triangular", "--omega", "4", "--modes", "24", "--out", o][..], "no amplitude"),
    ] {
        let r = wingc(args);
        assert_eq!(code(&r), 1, "{args:?}: {}", stderr(&r));
        assert!(stderr(&r).contains(says), "{args:?}: {}", stderr(&r));
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

#[test]
fn simulate_writes_series_summary_and_plot() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let gdir = tmp.path().join("g");
    let o = wingc(&["gait", "optimal", "triangular", "--omega", "4", "--out", gdir.to_str().expect("utf-8")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let gait = gdir.join("gait.json");
    let sdir = tmp.path().join("sim");
    let o = wingc(&[
        "simulate",
        "triangular",
        "--gait",
        gait.to_str().expect("utf-8"),
        "--model",
        "reduced",
        "--periods",
        "3",
        "--steps-per-period",
        "60",
        "--average-periods",
        "1",
        "--amplitude-scale",
        "0.5",
        "--out",
        sdir.to_str().expect("utf-8"),
        "--json",
    ]);
    let summary = json(&o);
    assert_eq!(summary, read_json(&sdir.join("summary.json")));
    for key in ["mean_velocity", "target_velocity", "predicted_velocity", "ratio", "step"] {
        assert!(summary[key].is_number(), "summary.json lacks {key}");
    }
    assert_eq!(summary["equations"], "reduced");
    assert_eq!(num(&summary["target_velocity"]), 0.4);
    assert!((num(&summary["predicted_velocity"]) - 0.25 * 0.4).abs() < 1e-15);
    let e = &summary["energy"];
    let balance =
        num(&e["actuator_work"]) - num(&e["dissipated"]) - (num(&e["stored_final"]) - num(&e["stored_initial"]));
    assert!(balance.abs() <= 1e-9 * num(&e["actuator_work"]).abs(), "energy balance {e}");
    assert!(num(&summary["mean_velocity"]) > 0.0);
    let (h, rows) = csv(&sdir.join("timeseries.csv"));
    assert_eq!(h[..10], ["t", "v_x", "v_y", "v_z", "x", "y", "z", "yaw", "roll", "pitch"]);
    assert_eq!(rows.len(), 3 * 60 + 1);
    assert_eq!(npy_shape(&sdir.join("timeseries.npy")), format!("{},{}", 3 * 60 + 1, h.len()));
    for f in ["velocity.svg", "velocity.png"] {
        assert!(std::fs::metadata(sdir.join(f)).map(|m| m.len() > 1000).unwrap_or(false), "{f}");
    }
    assert_figure(&sdir, "velocity");
    // --record-every thins the series, not the summary's means (the stepper's own sums)
    let run = |every: &str, periods: &str, steps: &str, out: &Path| {
        let g = gait.to_str().expect("utf-8");
        let common = ["simulate", "triangular", "--gait", g, "--model", "reduced", "--amplitude-scale", "0.5"];
        let rest =
            ["--periods", periods, "--steps-per-period", steps, "--average-periods", "1", "--record-every", every];
        let mut args: Vec<&str> = common.iter().chain(&rest).copied().collect();
        args.extend(["--out", out.to_str().expect("utf-8"), "--json"]);
        wingc(&args)
    };
    let thin = tmp.path().join("thin");
    let thinned = json(&run("5", "3", "60", &thin));
    assert_eq!(thinned["mean_velocity"], summary["mean_velocity"]);
    assert_eq!(csv(&thin.join("timeseries.csv")).1.len(), 3 * 60 / 5 + 1);
    // a series past the row limit is refused before any work, naming the N that fits
    let long = tmp.path().join("long");
    let o = run("1", "100", "20000", &long);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("--record-every 3"), "{}", stderr(&o));
    assert!(!long.exists());
    // the recorded masses are named by wing and station, and summary.json says which they are
    assert_eq!(h[10..], ["z_right_root", "z_right_tip", "z_left_root", "z_left_tip"]);
    let recorded = summary["recorded"].as_array().expect("recorded");
    assert_eq!(recorded.len(), 4);
    for (m, (col, id)) in recorded.iter().zip(h[10..].iter().zip(summary["recorded_masses"].as_array().expect("ids"))) {
        assert_eq!(m["column"].as_str(), Some(col.as_str()));
        assert_eq!(&m["index"], id);
    }
    let span = |i: usize| num(&recorded[i]["span_index"]);
    assert!(span(0) < span(1) && span(2) < span(3), "root is nearer the body than tip: {recorded:?}");
    // errors: a basic gait has no inputs, a gait of another model, an unknown equation set
    let bdir = tmp.path().join("b");
    let o = wingc(&["gait", "basic", "triangular", "--omega", "20", "--out", bdir.to_str().expect("utf-8")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = tmp.path().join("x");
    let out_s = out.to_str().expect("utf-8");
    let basic = bdir.join("gait.json");
    for (args, want) in [
        (
            vec![
                "simulate",
                "triangular",
                "--gait",
                basic.to_str().expect("utf-8"),
                "--model",
                "reduced",
                "--out",
                out_s,
            ],
            1,
        ),
        (
            vec![
                "simulate",
                "high_aspect_single",
                "--gait",
                gait.to_str().expect("utf-8"),
                "--model",
                "reduced",
                "--out",
                out_s,
            ],
            1,
        ),
        (
            vec!["simulate", "triangular", "--gait", gait.to_str().expect("utf-8"), "--model", "exact", "--out", out_s],
            2,
        ),
        (vec!["simulate", "triangular", "--gait", "/no/such/gait.json", "--model", "reduced", "--out", out_s], 1),
        (
            vec![
                "simulate",
                "triangular",
                "--gait",
                gait.to_str().expect("utf-8"),
                "--model",
                "reduced",
                "--periods",
                "0",
                "--out",
                out_s,
            ],
            2,
        ),
    ] {
        let o = wingc(&args);
        assert_eq!(code(&o), want, "{args:?}: {}", stderr(&o));
    }
    assert!(!out.join("summary.json").exists());
}
