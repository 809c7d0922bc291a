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
    // the modes command runs at the model file's k: frequencies scale with sqrt(k)
    let k_file = num(&results["calibration"]["default_value"]);
    let elastic: Vec<f64> = modes["modes"]
        .as_array()
        .expect("modes")
        .iter()
        .filter(|m| m["rigid"] == false)
        .map(|m| num(&m["omega"]))
        .collect();
    for (row, w) in results["calibration"]["modes"].as_array().expect("mode rows").iter().zip(&elastic) {
        assert!(close(num(&row["omega"]), w * (k / k_file).sqrt(), 1e-8), "mode {row} vs {w}");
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
        args.extend(["--out", &fresh_s, "--quiet"].iter().filter(|a| **a != "--quiet" || words[2] == "optimal"));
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
    //! A small PNG decoder for the end-to-end tests (8-bit RGB/RGBA/grey, non-interlaced):
    //! chunk CRCs, zlib/DEFLATE (stored, fixed and dynamic Huffman blocks), Adler-32 and the
    //! scanline filters are all checked, so a corrupt figure fails the test.
    //!
    //! It stands in for the `png` crate until that is a dev-dependency of the root package.

    /// A decoded image: width, height, channels per pixel and the pixel bytes.
    pub struct Image {
        pub width: usize,
        pub height: usize,
        pub channels: usize,
        pub pixels: Vec<u8>,
    }

    fn crc32(data: &[u8]) -> u32 {
        let mut c = 0xffff_ffffu32;
        for &b in data {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 { 0xedb8_8320 ^ (c >> 1) } else { c >> 1 };
            }
        }
        !c
    }

    struct Bits<'a> {
        data: &'a [u8],
        pos: usize,
        bit: u32,
    }

    impl Bits<'_> {
        fn get(&mut self, n: u32) -> Result<u32, String> {
            let mut v = 0u32;
            for i in 0..n {
                let byte = *self.data.get(self.pos).ok_or("deflate stream ends early")?;
                v |= (((byte >> self.bit) & 1) as u32) << i;
                self.bit += 1;
                if self.bit == 8 {
                    self.bit = 0;
                    self.pos += 1;
                }
            }
            Ok(v)
        }
    }

    /// Canonical Huffman code: (counts per length, symbols in code order).
    struct Huffman {
        counts: [u16; 16],
        symbols: Vec<u16>,
    }

    impl Huffman {
        fn new(lengths: &[u8]) -> Huffman {
            let mut counts = [0u16; 16];
            for &l in lengths {
                counts[l as usize] += 1;
            }
            counts[0] = 0;
            let mut offs = [0u16; 16];
            for i in 1..16 {
                offs[i] = offs[i - 1] + counts[i - 1];
            }
            let mut symbols = vec![0u16; lengths.len()];
            for (s, &l) in lengths.iter().enumerate() {
                if l != 0 {
                    symbols[offs[l as usize] as usize] = s as u16;
                    offs[l as usize] += 1;
                }
            }
            Huffman { counts, symbols }
        }

        fn decode(&self, b: &mut Bits) -> Result<u16, String> {
            let (mut code, mut first, mut index) = (0i32, 0i32, 0i32);
            for len in 1..16 {
                code |= b.get(1)? as i32;
                let count = self.counts[len] as i32;
                if code - count < first {
                    return Ok(self.symbols[(index + (code - first)) as usize]);
                }
                index += count;
                first += count;
                first <<= 1;
                code <<= 1;
            }
            Err("bad Huffman code".into())
        }
    }

    const LEN_BASE: [u16; 29] = [
        3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227,
        258,
    ];
    const LEN_EXTRA: [u8; 29] = [0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0];
    const DIST_BASE: [u16; 30] = [
        1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129, 193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097,
        6145, 8193, 12289, 16385, 24577,
    ];
    const DIST_EXTRA: [u8; 30] =
        [0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13];

    fn inflate(data: &[u8]) -> Result<Vec<u8>, String> {
        let mut out = Vec::new();
        let mut b = Bits { data, pos: 0, bit: 0 };
        loop {
            let last = b.get(1)?;
            match b.get(2)? {
                0 => {
                    if b.bit != 0 {
                        b.bit = 0;
                        b.pos += 1;
                    }
                    let d = &data[b.pos..];
                    if d.len() < 4 {
                        return Err("stored block header cut".into());
                    }
                    let len = u16::from_le_bytes([d[0], d[1]]) as usize;
                    let nlen = u16::from_le_bytes([d[2], d[3]]);
                    if nlen != !(len as u16) {
                        return Err("stored block length check fails".into());
                    }
                    out.extend_from_slice(d.get(4..4 + len).ok_or("stored block cut")?);
                    b.pos += 4 + len;
                }
                kind @ (1 | 2) => {
                    let (lit, dist) = if kind == 1 {
                        let mut l = [8u8; 288];
                        l[144..256].fill(9);
                        l[256..280].fill(7);
                        (Huffman::new(&l), Huffman::new(&[5u8; 30]))
                    } else {
                        let hlit = b.get(5)? as usize + 257;
                        let hdist = b.get(5)? as usize + 1;
                        let hclen = b.get(4)? as usize + 4;
                        const ORDER: [usize; 19] = [16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15];
                        let mut cl = [0u8; 19];
                        for &o in ORDER.iter().take(hclen) {
                            cl[o] = b.get(3)? as u8;
                        }
                        let clh = Huffman::new(&cl);
                        let mut lengths = Vec::with_capacity(hlit + hdist);
                        while lengths.len() < hlit + hdist {
                            let sym = clh.decode(&mut b)?;
                            match sym {
                                0..=15 => lengths.push(sym as u8),
                                16 => {
                                    let prev = *lengths.last().ok_or("repeat with no previous length")?;
                                    for _ in 0..3 + b.get(2)? {
                                        lengths.push(prev);
                                    }
                                }
                                17 => {
                                    let n = 3 + b.get(3)? as usize;
                                    lengths.resize(lengths.len() + n, 0)
                                }
                                _ => {
                                    let n = 11 + b.get(7)? as usize;
                                    lengths.resize(lengths.len() + n, 0)
                                }
                            }
                        }
                        (Huffman::new(&lengths[..hlit]), Huffman::new(&lengths[hlit..hlit + hdist]))
                    };
                    loop {
                        let sym = lit.decode(&mut b)? as usize;
                        if sym < 256 {
                            out.push(sym as u8);
                        } else if sym == 256 {
                            break;
                        } else {
                            let i = sym - 257;
                            if i >= 29 {
                                return Err("bad length symbol".into());
                            }
                            let len = LEN_BASE[i] as usize + b.get(LEN_EXTRA[i] as u32)? as usize;
                            let di = dist.decode(&mut b)? as usize;
                            if di >= 30 {
                                return Err("bad distance symbol".into());
                            }
                            let d = DIST_BASE[di] as usize + b.get(DIST_EXTRA[di] as u32)? as usize;
                            if d > out.len() {
                                return Err("distance beyond the output".into());
                            }
                            let start = out.len() - d;
                            for k in 0..len {
                                out.push(out[start + k]);
                            }
                        }
                    }
                }
                _ => return Err("reserved block type".into()),
            }
            if last == 1 {
                break;
            }
        }
        Ok(out)
    }

    /// Decodes a PNG file's bytes.
    pub fn decode(bytes: &[u8]) -> Result<Image, String> {
        const SIG: [u8; 8] = [137, 80, 78, 71, 13, 10, 26, 10];
        if bytes.len() < 8 || bytes[..8] != SIG {
            return Err("not a PNG signature".into());
        }
        let mut pos = 8;
        let (mut width, mut height, mut channels) = (0usize, 0usize, 0usize);
        let mut idat = Vec::new();
        let mut seen_end = false;
        while pos + 12 <= bytes.len() {
            let len = u32::from_be_bytes(bytes[pos..pos + 4].try_into().map_err(|_| "chunk")?) as usize;
            let kind = &bytes[pos + 4..pos + 8];
            let body = bytes.get(pos + 8..pos + 8 + len).ok_or("chunk cut")?;
            let crc = u32::from_be_bytes(
                bytes.get(pos + 8 + len..pos + 12 + len).ok_or("crc cut")?.try_into().map_err(|_| "crc")?,
            );
            if crc32(&bytes[pos + 4..pos + 8 + len]) != crc {
                return Err(format!("bad CRC in chunk {}", String::from_utf8_lossy(kind)));
            }
            match kind {
                b"IHDR" => {
                    width = u32::from_be_bytes(body[0..4].try_into().map_err(|_| "ihdr")?) as usize;
                    height = u32::from_be_bytes(body[4..8].try_into().map_err(|_| "ihdr")?) as usize;
                    if body[8] != 8 || body[12] != 0 {
                        return Err("only 8-bit non-interlaced images are supported".into());
                    }
                    channels = match body[9] {
                        0 => 1,
                        2 => 3,
                        4 => 2,
                        6 => 4,
                        c => return Err(format!("colour type {c} not supported")),
                    };
                }
                b"IDAT" => idat.extend_from_slice(body),
                b"IEND" => {
                    seen_end = true;
                    break;
                }
                _ => {}
            }
            pos += 12 + len;
        }
        if !seen_end || width == 0 || height == 0 || idat.len() < 6 {
            return Err("missing IHDR, IDAT or IEND".into());
        }
        if (u16::from_be_bytes([idat[0], idat[1]]) % 31) != 0 || idat[0] & 0x0f != 8 {
            return Err("bad zlib header".into());
        }
        let raw = inflate(&idat[2..])?;
        let (mut a, mut bsum) = (1u32, 0u32);
        for &x in &raw {
            a = (a + x as u32) % 65521;
            bsum = (bsum + a) % 65521;
        }
        let adler = u32::from_be_bytes(idat[idat.len() - 4..].try_into().map_err(|_| "adler")?);
        if adler != (bsum << 16 | a) {
            return Err("bad Adler-32".into());
        }
        let stride = width * channels;
        if raw.len() != height * (stride + 1) {
            return Err(format!("image data has {} bytes, expected {}", raw.len(), height * (stride + 1)));
        }
        let mut pixels = vec![0u8; height * stride];
        for y in 0..height {
            let filter = raw[y * (stride + 1)];
            let line = &raw[y * (stride + 1) + 1..(y + 1) * (stride + 1)];
            for x in 0..stride {
                let left = if x >= channels { pixels[y * stride + x - channels] as i32 } else { 0 };
                let up = if y > 0 { pixels[(y - 1) * stride + x] as i32 } else { 0 };
                let ul = if y > 0 && x >= channels { pixels[(y - 1) * stride + x - channels] as i32 } else { 0 };
                let pred = match filter {
                    0 => 0,
                    1 => left,
                    2 => up,
                    3 => (left + up) / 2,
                    4 => {
                        let p = left + up - ul;
                        let (pa, pb, pc) = ((p - left).abs(), (p - up).abs(), (p - ul).abs());
                        if pa <= pb && pa <= pc {
                            left
                        } else if pb <= pc {
                            up
                        } else {
                            ul
                        }
                    }
                    f => return Err(format!("bad filter type {f}")),
                };
                pixels[y * stride + x] = (line[x] as i32 + pred) as u8;
            }
        }
        Ok(Image { width, height, channels, pixels })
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
