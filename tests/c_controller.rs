//! The closed-loop C example end to end (`examples/c-controller`, docs/controllers.md): its
//! Makefile makes the reduced plant and the speed schedule with this wingc, builds the loop
//! for the host in double and float and for a Cortex-M4F, runs the image under QEMU, checks
//! that QEMU prints the host float build's CSV (to 1e-4) and that the image links no heap
//! allocator. This test then reads the CSVs: the command and its step, and the speed it
//! reaches.
//!
//! It needs make, gcc, arm-none-eabi-gcc (with newlib) and qemu-system-arm; without them it
//! is skipped, unless `WINGC_REQUIRE_QEMU=1` (as `.ci/run` sets) makes that a failure.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The CSV's time step between lines, s (the example prints at 10 Hz).
const PRINT_STEP: f64 = 0.1;
/// When the command steps, and when the run ends, s.
const STEP_TIME: f64 = 30.0;
const END_TIME: f64 = 60.0;
/// The commands before and after the step, m/s.
const V_BEFORE: f64 = 0.2;
const V_AFTER: f64 = 0.4;

fn tools_present() -> bool {
    let runs = |tool: &str, arg: &str| Command::new(tool).arg(arg).output().is_ok_and(|o| o.status.success());
    let found = runs("make", "--version")
        && runs("gcc", "--version")
        && runs("arm-none-eabi-gcc", "--version")
        && runs("qemu-system-arm", "--version");
    let required = std::env::var("WINGC_REQUIRE_QEMU").is_ok_and(|v| v == "1");
    assert!(found || !required, "make, gcc, arm-none-eabi-gcc or qemu-system-arm missing but WINGC_REQUIRE_QEMU=1");
    found
}

/// `(t, v_cmd, v)` rows of a CSV written by the example, after checking its header.
fn rows(path: &Path) -> Vec<(f64, f64, f64)> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,v_cmd,v"), "{}: header", path.display());
    lines
        .map(|l| {
            let f: Vec<f64> =
                l.split(',').map(|x| x.parse().unwrap_or_else(|_| panic!("bad number in `{l}`"))).collect();
            assert_eq!(f.len(), 3, "`{l}`");
            (f[0], f[1], f[2])
        })
        .collect()
}

/// Mean of the printed speeds with `lo <= t < hi`.
fn mean_speed(rows: &[(f64, f64, f64)], lo: f64, hi: f64) -> f64 {
    let v: Vec<f64> = rows.iter().filter(|r| r.0 >= lo - 1e-9 && r.0 < hi - 1e-9).map(|r| r.2).collect();
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn closed_loop_runs_on_the_host_and_under_qemu_with_the_same_output() {
    if !tools_present() {
        eprintln!("SKIPPED: make, gcc, arm-none-eabi-gcc or qemu-system-arm not found (CI installs them)");
        return;
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let build = tempfile::tempdir().expect("temp dir");
    let out = Command::new("make")
        .arg("-C")
        .arg(root.join("examples/c-controller"))
        .arg(format!("BUILD={}", build.path().display()))
        .arg(format!("WINGC={}", env!("CARGO_BIN_EXE_wingc")))
        .args(["check", "size"])
        .output()
        .expect("make runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "make check size failed:\n{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("qemu's CSV equals the host float build's to 1e-4"), "{stdout}");
    assert!(stdout.contains("no malloc, calloc, realloc or free in the image"), "{stdout}");
    // arm-none-eabi-size: text data bss dec hex filename
    let sizes: Vec<u64> = stdout
        .lines()
        .find(|l| l.contains("closed_loop.elf") && l.trim_start().starts_with(char::is_numeric))
        .expect("a size line")
        .split_whitespace()
        .take(3)
        .map(|x| x.parse().expect("a size"))
        .collect();
    eprintln!("image: flash {} B (text + data), RAM {} B (data + bss)", sizes[0] + sizes[1], sizes[1] + sizes[2]);

    let host = rows(&build.path().join("float.csv"));
    let qemu = rows(&build.path().join("qemu.csv"));
    let double = rows(&build.path().join("double.csv"));
    let expected = (END_TIME / PRINT_STEP).round() as usize + 1;
    for (name, r) in [("host float", &host), ("qemu", &qemu), ("host double", &double)] {
        assert_eq!(r.len(), expected, "{name}: one line per 0.1 s from 0 to 60 s");
        for (k, row) in r.iter().enumerate() {
            assert!((row.0 - k as f64 * PRINT_STEP).abs() < 1e-9, "{name}: time of line {k}");
            let v_cmd = if row.0 < STEP_TIME - 1e-9 { V_BEFORE } else { V_AFTER };
            assert_eq!(row.1, v_cmd, "{name}: the command at t = {}", row.0);
            assert!(row.2.is_finite() && row.2 >= 0.0, "{name}: speed at t = {}", row.0);
        }
    }
    // the two precisions agree closely (the float run is what the board runs)
    let worst = double.iter().zip(&host).map(|(a, b)| (a.2 - b.2).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-3 * V_AFTER, "double and float runs differ by {worst} m/s");
    // the speed settles at each command: within 2 % at the end of the run (instantaneous),
    // and its mean over the last 5 s within 1 %; likewise before the step
    for r in [&double, &qemu] {
        let last = r.last().expect("rows").2;
        assert!((last / V_AFTER - 1.0).abs() < 0.02, "speed at t = 60 s: {last}");
        let tail = mean_speed(r, END_TIME - 5.0, END_TIME);
        assert!((tail / V_AFTER - 1.0).abs() < 0.01, "mean speed over the last 5 s: {tail}");
        let before = mean_speed(r, STEP_TIME - 5.0, STEP_TIME);
        assert!((before / V_BEFORE - 1.0).abs() < 0.01, "mean speed before the step: {before}");
    }
}
