//! End-to-end test of `wingc reproduce` (docs/reproduce.md): every file exists, every PNG decodes and
//! is not blank, report.md has a row per claim of the paper (docs/model.md#paper-targets-and-calibration), report.html is
//! self-contained, and the numbers of the report equal those of the individual subcommands
//! (each "how to rerun" command is run and its output compared).

use serde_json::Value;
use std::process::Command;

fn wingc(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wingc")).args(args).output().expect("wingc runs")
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

/// The formatting of `wingc reproduce`'s report for numbers (claims::num).
fn fmt(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e4).contains(&a) {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}

/// The paper's claims (docs/model.md#paper-targets-and-calibration), split as the report judges them.
const CLAIMS: [&str; 15] = [
    "7.1a", "7.1b", "7.1c", "7.1d", "7.2a", "7.2b", "7.2c", "7.2d", "7.2e", "7.2f", "7.2g", "7.2h", "7.3", "7.4a",
    "7.4b",
];

#[test]
fn reproduce_writes_a_complete_consistent_report() {
    let tmp = tempfile::tempdir().expect("temporary directory");
    let out = tmp.path().join("paper");
    let o = wingc(&["reproduce", "--out", out.to_str().expect("utf-8 path")]);
    assert!(o.status.success(), "reproduce failed: {}", String::from_utf8_lossy(&o.stderr));
    let results: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("results.json")).expect("JSON");

    // every figure: PNG and SVG exist, the PNG decodes and is not blank
    let figures = results["figures"].as_array().expect("figures");
    assert!(figures.len() >= 10, "only {} figures", figures.len());
    for f in figures {
        let png_rel = f["png"].as_str().expect("png path");
        let png_path = out.join(png_rel);
        let bytes = std::fs::read(&png_path).unwrap_or_else(|e| panic!("{png_rel}: {e}"));
        let img = png::decode(&bytes).unwrap_or_else(|e| panic!("{png_rel} does not decode: {e}"));
        assert!(img.width >= 300 && img.height >= 200, "{png_rel} is {}x{}", img.width, img.height);
        assert!(img.distinct_colors() >= 16, "{png_rel} has {} colours", img.distinct_colors());
        let ink = img.inked_fraction();
        assert!(ink > 0.02, "{png_rel} is nearly blank ({ink})");
        let svg = std::fs::read_to_string(png_path.with_extension("svg")).expect("SVG beside the PNG");
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{png_rel}: bad SVG");
        assert!(!f["caption"].as_str().unwrap_or("").is_empty(), "{png_rel} has no caption");
    }
    // the result directories of each part
    for d in ["basic_high_aspect_single", "basic_low_aspect_single", "optimal_w4", "optimal_w8", "search"] {
        for file in ["gait.json", "theta.csv", "theta.npy", "theta_amplitude.npy", "theta_phase.npy"] {
            assert!(out.join(d).join(file).is_file(), "missing {d}/{file}");
        }
    }
    for d in ["optimal_w4", "optimal_w8", "search"] {
        for file in ["inputs.csv", "z_amplitude.npy", "z_phase.npy", "gait_table.h"] {
            assert!(out.join(d).join(file).is_file(), "missing {d}/{file}");
        }
    }
    assert!(out.join("search/curve.csv").is_file() && out.join("search/curve.npy").is_file());

    // report.md: a row per claim with a verdict, every figure referenced with a caption
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    // without --deep the mesh convergence section says how to get it, and results.json has none
    assert!(md.contains("## Mesh convergence") && md.contains("wingc reproduce --deep"), "convergence section");
    assert!(results["convergence"].is_null());
    for id in CLAIMS {
        let row = md.lines().find(|l| l.starts_with(&format!("| {id} |"))).unwrap_or_else(|| panic!("no row for {id}"));
        assert!(
            ["| holds |", "| differs |", "| cannot be judged |"].iter().any(|v| row.contains(v)),
            "claim {id} has no verdict: {row}"
        );
    }
    assert_eq!(results["claims"].as_array().expect("claims").len(), CLAIMS.len());
    for (i, f) in figures.iter().enumerate() {
        let png_rel = f["png"].as_str().unwrap_or("");
        assert!(md.contains(&format!("![Figure {}]({png_rel})", i + 1)), "report.md lacks figure {png_rel}");
    }
    // report.html: self-contained, every figure inlined
    let html = std::fs::read_to_string(out.join("report.html")).expect("report.html");
    assert_eq!(html.matches("src=\"data:image/png;base64,").count(), figures.len());
    assert!(!html.contains("src=\"figures/"), "report.html links files instead of inlining them");
    for id in CLAIMS {
        assert!(html.contains(&format!("<td>{id}</td>")), "report.html has no row for {id}");
    }

    // the animated views of the optimal gaits (docs/view.md): GIF inline, glTF binary and player linked
    let anims = results["animations"].as_array().expect("animations");
    assert_eq!(anims.len(), 2, "one view per optimal gait");
    for (i, a) in anims.iter().enumerate() {
        let rel = |k: &str| a[k].as_str().unwrap_or_else(|| panic!("animation {k}")).to_string();
        let gif = std::fs::read(out.join(rel("gif"))).expect("the GIF");
        assert!(gif.starts_with(b"GIF89a") && gif.len() > 10_000, "{} is not an animated GIF", rel("gif"));
        let glb = std::fs::read(out.join(rel("glb"))).expect("the glTF binary");
        assert_eq!(&glb[..4], b"glTF");
        assert_eq!(u32::from_le_bytes([glb[8], glb[9], glb[10], glb[11]]) as usize, glb.len(), "GLB length field");
        let page = std::fs::read_to_string(out.join(rel("html"))).expect("the player");
        assert!(page.contains("<script id=\"glb\""), "the player embeds the binary");
        assert!(md.contains(&format!("![Animation {}]({})", i + 1, rel("gif"))), "report.md lacks animation {i}");
        assert!(a["caption"].as_str().unwrap_or("").contains("displacements and body angles x"));
    }
    assert_eq!(html.matches("src=\"data:image/gif;base64,").count(), anims.len());

    // numbers of the report = numbers of the subcommands
    let k = num(&results["calibration"]["value"]);
    let cal = wingc(&["calibrate", "triangular"]);
    assert!(cal.status.success());
    let text = String::from_utf8_lossy(&cal.stdout).to_string();
    let k_cal: f64 = text
        .split_whitespace()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("cannot read k from `wingc calibrate`: {text}"));
    assert!(close(k, k_cal, 1e-8), "calibrated k: report {k}, calibrate {k_cal}");
    let modes = wingc(&["modes", "triangular", "--json"]);
    assert!(modes.status.success());
    let modes: Value = serde_json::from_slice(&modes.stdout).expect("modes JSON");
    // the modes command runs at the model file's k, as the study's table does
    let k_file = num(&results["calibration"]["default_value"]);
    // the shipped files hold the calibrated k, so the study runs at their value: its gaits
    // are the built-in models' and its rerun commands (simulate included) need no --set
    let k_used = num(&results["calibration"]["used_value"]);
    assert!(close(k, k_file, 1e-9) && k_used == k_file, "calibrated {k}, file {k_file}, used {k_used}");
    let rerun_commands = results["rerun"].as_array().expect("rerun");
    assert!(rerun_commands.iter().all(|e| !e[1].as_str().unwrap_or("").contains("--set")), "{rerun_commands:?}");
    let elastic: Vec<f64> = modes["modes"]
        .as_array()
        .expect("modes")
        .iter()
        .filter(|m| m["rigid"] == false)
        .map(|m| num(&m["omega"]))
        .collect();
    for (row, w) in results["calibration"]["modes"].as_array().expect("mode rows").iter().zip(&elastic) {
        assert!(close(num(&row["omega"]), *w, 1e-12), "mode {row} vs {w}");
        assert!(
            md.contains(&format!("| {} | {} |", row["order"], fmt(num(&row["omega"])))),
            "mode row {row} not in report"
        );
    }

    let rerun = results["rerun"].as_array().expect("rerun");
    let mut checked = 0;
    let mut checked_sims = 0;
    for entry in rerun {
        let cmd = entry[1].as_str().expect("command");
        let words: Vec<&str> = cmd.split_whitespace().collect();
        assert_eq!(words[0], "wingc", "{cmd}");
        if words.get(1) == Some(&"simulate") {
            check_simulation(&out, tmp.path(), &words, &results, cmd);
            checked_sims += 1;
            continue;
        }
        if words.get(1) != Some(&"gait") {
            continue;
        }
        let pos = words.iter().position(|w| *w == "--out").expect("--out in the command");
        let sub = words[pos + 1];
        let fresh = tmp.path().join("rerun").join(sub);
        let mut args: Vec<&str> = words[1..pos].to_vec();
        let fresh_s = fresh.to_str().expect("utf-8 path").to_string();
        // both gait commands take the same output flags
        args.extend(["--out", &fresh_s, "--quiet"]);
        let o = wingc(&args);
        assert!(o.status.success(), "`{cmd}` failed: {}", String::from_utf8_lossy(&o.stderr));
        let a: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join(sub).join("gait.json")).expect("gait.json"))
                .expect("JSON");
        let b: Value =
            serde_json::from_str(&std::fs::read_to_string(fresh.join("gait.json")).expect("rerun gait.json"))
                .expect("JSON");
        compare_gaits(&a, &b, cmd);
        checked += 1;
    }
    assert_eq!(checked, 5, "expected 2 basic, 2 optimal and 1 search command");
    // S = 1 for three models at two frequencies (the bilinear one may diverge: no command then)
    assert!(checked_sims >= 4, "only {checked_sims} simulation commands");
    let sims = results["simulation"].as_array().expect("simulation rows");
    assert_eq!(sims.len(), 3 * 4 + 3, "3 models x 4 scales at w = 4, 3 models at w = 8");
    for r in sims {
        if r["error"].is_null() {
            let ratio = num(&r["ratio"]);
            let s = num(&r["amplitude_scale"]);
            assert!(close(ratio, num(&r["mean_velocity"]) / (s * s * num(&r["target_velocity"])), 1e-12));
        }
    }

    // the report's tables carry the same numbers as the gait files
    for o in results["optimal"].as_array().expect("optimal") {
        let w = num(&o["omega"]);
        let g: Value = serde_json::from_str(
            &std::fs::read_to_string(out.join(o["dir"].as_str().expect("dir")).join("gait.json")).expect("gait.json"),
        )
        .expect("JSON");
        assert!(close(num(&g["omega"]), w, 1e-12));
        assert!(close(num(&g["gamma"]), num(&o["gamma"]), 1e-12));
        assert!(close(num(&g["theta"]["pitch"]), num(&o["pitch"]), 1e-12));
        assert!(close(num(&g["theta"]["roll"]), num(&o["roll"]), 1e-12));
        let row = format!("| {} | {} | {} |", fmt(w), o["branch"].as_str().unwrap_or(""), fmt(num(&o["gamma"])));
        assert!(md.contains(&row), "report.md lacks the row starting {row}");
    }
    let s = &results["search"];
    let g: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("search/gait.json")).expect("gait.json")).expect("JSON");
    assert!(close(num(&g["omega"]), num(&s["optimum_omega"]), 1e-12));
    assert!(md.contains(&fmt(num(&s["optimum_omega"]))) && md.contains(&fmt(num(&s["optimum_gamma"]))));
}

/// Runs a `wingc simulate` rerun command (its gait path taken inside the report's directory)
/// and compares its summary with the report's simulation row.
fn check_simulation(out: &std::path::Path, tmp: &std::path::Path, words: &[&str], results: &Value, cmd: &str) {
    let mut args: Vec<String> = words[1..].iter().map(|w| w.to_string()).collect();
    let g = args.iter().position(|w| w == "--gait").expect("--gait") + 1;
    args[g] = out.join(&args[g]).to_str().expect("utf-8").to_string();
    let o = args.iter().position(|w| w == "--out").expect("--out") + 1;
    let sub = args[o].clone();
    let fresh = tmp.join("rerun").join(&sub);
    args[o] = fresh.to_str().expect("utf-8").to_string();
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = wingc(&refs);
    assert!(run.status.success(), "`{cmd}` failed: {}", String::from_utf8_lossy(&run.stderr));
    let mine: Value = serde_json::from_str(&std::fs::read_to_string(fresh.join("summary.json")).expect("summary.json"))
        .expect("JSON");
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join(&sub).join("summary.json")).expect("summary.json"))
            .expect("JSON");
    let kind = mine["equations"].as_str().expect("equations");
    let w = num(&mine["omega"]);
    assert!(close(num(&mine["mean_velocity"]), num(&report["mean_velocity"]), 1e-9), "{cmd}");
    let row = results["simulation"]
        .as_array()
        .expect("rows")
        .iter()
        .find(|r| r["model"] == kind && close(num(&r["omega"]), w, 1e-12) && num(&r["amplitude_scale"]) == 1.0)
        .unwrap_or_else(|| panic!("no report row for {cmd}"));
    assert!(close(num(&row["mean_velocity"]), num(&mine["mean_velocity"]), 1e-9), "{cmd}: report row differs");
    let e = num(&mine["energy"]["relative_residual"]);
    // rounding-level residuals differ run to run in their digits, not in their size
    let r = num(&row["energy_residual"]);
    assert!((r - e).abs() <= 1e-6 * r.max(e) + 1e-10, "{cmd}: energy residual {e} vs the report's {r}");
}

/// The same gait: frequency, cost, body angles, fractions and every amplitude, to rounding.
fn compare_gaits(a: &Value, b: &Value, cmd: &str) {
    let tol = 1e-9;
    for key in ["omega", "v_y"] {
        assert!(close(num(&a[key]), num(&b[key]), tol), "{cmd}: {key} {} vs {}", a[key], b[key]);
    }
    assert_eq!(a["kind"], b["kind"], "{cmd}");
    assert_eq!(a["branch"], b["branch"], "{cmd}");
    // the study's gaits record what they were solved for, as the rerun's do
    assert!(a["model_hash"].is_string(), "{cmd}: the study's gait.json has no model_hash");
    assert_eq!(a["model_hash"], b["model_hash"], "{cmd}");
    assert_eq!(a["tunables"], b["tunables"], "{cmd}");
    if !a["gamma"].is_null() {
        assert!(close(num(&a["gamma"]), num(&b["gamma"]), tol), "{cmd}: gamma {} vs {}", a["gamma"], b["gamma"]);
    }
    for key in ["roll", "pitch", "symmetric_fraction"] {
        if let (Some(x), Some(y)) = (a["theta"][key].as_f64(), b["theta"][key].as_f64()) {
            assert!((x - y).abs() <= tol * x.abs().max(y.abs()).max(1e-12), "{cmd}: {key} {x} vs {y}");
        }
    }
    let ma = a["theta"]["masses"].as_array().expect("masses");
    let mb = b["theta"]["masses"].as_array().expect("masses");
    assert_eq!(ma.len(), mb.len());
    let amax = ma.iter().map(|m| num(&m["amplitude"])).fold(0.0, f64::max);
    for (x, y) in ma.iter().zip(mb) {
        assert!((num(&x["amplitude"]) - num(&y["amplitude"])).abs() <= 1e-8 * amax, "{cmd}: amplitudes differ");
    }
}

mod png {
    //! Decoding the figures with the `png` crate (chunk CRCs, zlib and the scanline filters
    //! are all checked, so a corrupt figure fails the test), plus two measures of content.

    /// A decoded image: width, height, channels per pixel and the 8-bit pixel bytes.
    pub struct Image {
        pub width: usize,
        pub height: usize,
        pub channels: usize,
        pub pixels: Vec<u8>,
    }

    /// Decodes a PNG file's bytes (any bit depth and colour type, expanded to 8 bits).
    pub fn decode(bytes: &[u8]) -> Result<Image, String> {
        let mut decoder = ::png::Decoder::new(bytes);
        decoder.set_transformations(::png::Transformations::EXPAND | ::png::Transformations::STRIP_16);
        let mut reader = decoder.read_info().map_err(|e| e.to_string())?;
        let mut pixels = vec![0u8; reader.output_buffer_size()];
        let frame = reader.next_frame(&mut pixels).map_err(|e| e.to_string())?;
        pixels.truncate(frame.buffer_size());
        let channels = frame.color_type.samples();
        Ok(Image { width: frame.width as usize, height: frame.height as usize, channels, pixels })
    }

    impl Image {
        /// Number of distinct pixel values.
        pub fn distinct_colors(&self) -> usize {
            let mut set = std::collections::HashSet::new();
            for p in self.pixels.chunks_exact(self.channels) {
                set.insert(p.to_vec());
            }
            set.len()
        }

        /// Fraction of pixels that are not white.
        pub fn inked_fraction(&self) -> f64 {
            let n = self.pixels.chunks_exact(self.channels).filter(|p| p.iter().take(3).any(|&c| c < 250)).count();
            n as f64 / (self.width * self.height) as f64
        }
    }
}
