//! The reduced plant in C (`<model>_plant.h`) against the Rust reference stepper
//! (`wing_runtime::reduce::Plant`): the triangular model's optimal gait at w = 4 on the
//! R = 24 gait basis, 20 periods of 200 steps from the same input sequence; 1e-10 relative
//! in double, 1e-4 in float. The plant and state-space headers compile with the strict flags
//! in both precisions, with gcc and (when installed) arm-none-eabi-gcc, alongside the full
//! model header; a gait table made for the model compiles against the plant header and one
//! for another model does not. Prints `arm-none-eabi-size` of a program stepping the plant.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use wing_compiler::emit::c::{gait_table, plant_header, GaitTable};
use wing_compiler::emit::Real;
use wing_runtime::gait::{solve_at, Branch, Cost, GaitSystem, Method};
use wing_runtime::reduce::{BasisKind, Plant, ReducedModel};
use wing_runtime::simulate::Drive;

const FLAGS: [&str; 8] =
    ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-Wdouble-promotion", "-Wconversion", "-O2"];
const ARM_FLAGS: [&str; 4] = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"];
const PERIODS: usize = 20;
const STEPS: usize = 200;
const R: usize = 24;
const OMEGA: f64 = 4.0;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Whether `compiler` runs; `WINGC_REQUIRE_GCC` / `WINGC_REQUIRE_ARM_GCC=1` make a missing one a failure.
fn available(compiler: &str) -> bool {
    let found = Command::new(compiler).arg("--version").output().is_ok_and(|o| o.status.success());
    let required = if compiler == "gcc" {
        std::env::var_os("WINGC_REQUIRE_GCC").is_some()
    } else {
        std::env::var("WINGC_REQUIRE_ARM_GCC").is_ok_and(|v| v == "1")
    };
    assert!(found || !required, "{compiler} not found but it is required");
    found
}

fn run(cmd: &mut Command) -> std::process::Output {
    let out = cmd.output().expect("the compiler runs");
    assert!(out.status.success(), "{:?} failed:\n{}", cmd, String::from_utf8_lossy(&out.stderr));
    out
}

struct Setup {
    plant: Plant,
    drive: Drive,
    v0: f64,
    hash: u64,
    n_inputs: usize,
}

fn setup() -> Setup {
    let m = wing_models::bilinear("triangular").expect("model");
    let sys = GaitSystem::new(&m).expect("system");
    let kind = BasisKind::Gait { extra: 14, omegas: vec![OMEGA] };
    let red = ReducedModel::new(&m, &sys, R, &kind).expect("reduced");
    let p = solve_at(&sys, OMEGA, &Cost::effort(), Branch::Symmetric, Method::Auto).expect("gait");
    let plant = Plant::new(red.plant(&m, &[])).expect("plant");
    Setup { plant, drive: Drive::new(OMEGA, p.z, 1.0), v0: m.parts.v_y, hash: m.model_hash, n_inputs: m.n_inputs() }
}

/// The Rust reference: `[v, th...]` at the end of every period.
fn reference(s: &Setup) -> Vec<Vec<f64>> {
    let h = s.drive.period() / STEPS as f64;
    let mut st = s.plant.init(s.v0);
    let mut out = Vec::new();
    for step in 0..STEPS * PERIODS {
        let t = (step as f64 + 0.5) * h;
        s.plant.step(h, &s.drive.input(t), &mut st).expect("steps");
        if (step + 1) % STEPS == 0 {
            out.push(std::iter::once(st.v).chain(st.theta.iter().copied()).collect());
        }
    }
    out
}

fn drive_header(s: &Setup) -> String {
    let h = s.drive.period() / STEPS as f64;
    let mut t = format!(
        "#define H {h:.17e}\n#define STEPS {STEPS}\n#define PERIODS {PERIODS}\n#define OMEGA {OMEGA:.17e}\n\
         #define RAMP_LEN {:.17e}\n#define V0 {:.17e}\n",
        s.drive.ramp_periods * s.drive.period(),
        s.v0
    );
    for (name, part) in [("ZRE", 0), ("ZIM", 1)] {
        let _ = write!(t, "static const double {name}[{}] = {{", s.drive.z.len());
        for z in &s.drive.z {
            let _ = write!(t, "{:.17e},", if part == 0 { z.re } else { z.im });
        }
        t.push_str("};\n");
    }
    t
}

/// Largest difference of C from Rust relative to the largest |value|, for v and for th.
fn compare(c: &str, rust: &[Vec<f64>]) -> (f64, f64) {
    let rows: Vec<Vec<f64>> =
        c.lines().map(|l| l.split_whitespace().map(|x| x.parse::<f64>().expect("a number")).collect()).collect();
    assert_eq!(rows.len(), rust.len(), "one line per period:\n{c}");
    let (mut ev, mut eth) = (0.0f64, 0.0f64);
    for (a, b) in rows.iter().zip(rust) {
        assert_eq!(a.len(), b.len());
        ev = ev.max((a[0] - b[0]).abs() / b[0].abs());
        let scale = b[1..].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        eth = eth.max(a[1..].iter().zip(&b[1..]).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale);
    }
    (ev, eth)
}

fn write_headers(s: &Setup, dir: &Path, real: Real) {
    std::fs::write(dir.join("triangular_plant.h"), plant_header(s.plant.file(), real, "test")).expect("write");
    std::fs::write(dir.join("drive.h"), drive_header(s)).expect("write");
}

#[test]
fn the_c_plant_steps_as_the_rust_one_in_double_and_float() {
    if !available("gcc") {
        return;
    }
    let s = setup();
    let rust = reference(&s);
    let tmp = tempfile::tempdir().expect("tmp");
    for (real, tol) in [(Real::Double, 1e-10), (Real::Float, 1e-4)] {
        let dir = tmp.path().join(real.c_type());
        std::fs::create_dir_all(&dir).expect("dir");
        write_headers(&s, &dir, real);
        let exe = dir.join("plant_check");
        run(Command::new("gcc")
            .args(FLAGS)
            .arg("-I")
            .arg(&dir)
            .arg(root().join("tests/c/plant_check.c"))
            .arg("-o")
            .arg(&exe)
            .arg("-lm"));
        let out = run(&mut Command::new(&exe));
        let (ev, eth) = compare(&String::from_utf8_lossy(&out.stdout), &rust);
        eprintln!("{real}: C against Rust over {PERIODS} periods: v {ev:.1e}, th {eth:.1e} (relative)");
        assert!(ev <= tol && eth <= tol, "{real}: v {ev:e}, th {eth:e} above {tol:e}");
    }
}

/// `arm-none-eabi-size` of the plant program in `real`: (text, data, bss).
fn arm_size(s: &Setup, dir: &Path, real: Real) -> (u64, u64, u64) {
    write_headers(s, dir, real);
    let obj = dir.join("plant_arm.o");
    let c = root().join("tests/c/plant_arm.c");
    run(Command::new("arm-none-eabi-gcc")
        .args(FLAGS)
        .args(ARM_FLAGS)
        .arg("-I")
        .arg(dir)
        .arg("-c")
        .arg(&c)
        .arg("-o")
        .arg(&obj));
    let out = run(Command::new("arm-none-eabi-size").arg(&obj));
    let text = String::from_utf8_lossy(&out.stdout);
    let nums: Vec<u64> =
        text.lines().nth(1).unwrap_or("").split_whitespace().take(3).filter_map(|x| x.parse().ok()).collect();
    assert_eq!(nums.len(), 3, "size output: {text}");
    (nums[0], nums[1], nums[2])
}

#[test]
fn the_headers_compile_everywhere_and_a_foreign_gait_table_does_not() {
    if !available("gcc") {
        return;
    }
    let s = setup();
    let tmp = tempfile::tempdir().expect("tmp");
    let full = root().join("generated");
    let table = |hash: u64| {
        gait_table(&GaitTable {
            model: "triangular",
            description: "test gait".into(),
            omega: OMEGA,
            v_y: s.v0,
            n_model_inputs: s.n_inputs,
            gamma: None,
            amplitudes: vec![1e-3; s.n_inputs],
            phases: vec![0.0; s.n_inputs],
            wingc_version: "test",
            model_hash: Some(hash),
            real: Real::Double,
        })
    };
    for real in [Real::Double, Real::Float] {
        let dir = tmp.path().join(real.c_type());
        std::fs::create_dir_all(&dir).expect("dir");
        write_headers(&s, &dir, real);
        let m = wing_models::bilinear("triangular").expect("model");
        let sys = GaitSystem::new(&m).expect("system");
        let red = ReducedModel::new(&m, &sys, 8, &BasisKind::Modal).expect("reduced");
        let ss = wing_runtime::reduce::state_space(&red, &m, s.v0, 0.01).expect("ss");
        let rm = wing_runtime::reduce::state_space::row_major;
        let ss_header = wing_compiler::emit::c::state_space_header(&wing_compiler::emit::c::StateSpaceTable {
            model: "triangular",
            description: "test".into(),
            model_hash: s.hash,
            r: ss.r,
            nu: ss.b.ncols(),
            dt: ss.dt,
            v0: ss.v0,
            a: rm(&ss.a),
            b: rm(&ss.b),
            c: rm(&ss.c),
            groups: vec![wing_compiler::emit::c::OutputGroup {
                name: "all".into(),
                first: 0,
                count: ss.c.nrows(),
                doc: "every output".into(),
            }],
            wingc_version: "test",
            real,
        });
        std::fs::write(dir.join("triangular_ss.h"), ss_header).expect("write");
        std::fs::write(dir.join("gait_ok.h"), table(s.hash)).expect("write");
        std::fs::write(dir.join("gait_foreign.h"), table(s.hash ^ 1)).expect("write");
        let tu = |name: &str, includes: &[&str]| {
            let path = dir.join(name);
            let inc: String = includes.iter().map(|h| format!("#include \"{h}\"\n")).collect();
            std::fs::write(
                &path,
                format!("{inc}int main(void) {{ return (int)triangular_ss_a[0] + (int)triangular_plant_b[0]; }}\n"),
            )
            .expect("write");
            path
        };
        // the plant and state-space headers together with the full model header (double)
        let both =
            tu("both.c", &["triangular.h", "triangular_plant.h", "triangular_ss.h", "triangular_plant.h", "gait_ok.h"]);
        let compile = |compiler: &str, extra: &[&str], file: &Path| {
            Command::new(compiler)
                .args(FLAGS)
                .args(extra)
                .arg("-I")
                .arg(&dir)
                .arg("-I")
                .arg(&full)
                .arg("-c")
                .arg(file)
                .arg("-o")
                .arg(dir.join("tu.o"))
                .output()
                .expect("compiler runs")
        };
        let mut compilers: Vec<(&str, Vec<&str>)> = vec![("gcc", vec![])];
        if available("arm-none-eabi-gcc") {
            compilers.push(("arm-none-eabi-gcc", ARM_FLAGS.to_vec()));
        }
        for (cc, extra) in &compilers {
            let out = compile(cc, extra, &both);
            assert!(out.status.success(), "{cc} {real}:\n{}", String::from_utf8_lossy(&out.stderr));
        }
        let foreign = tu("foreign.c", &["triangular_plant.h", "triangular_ss.h", "gait_foreign.h"]);
        let out = compile("gcc", &[], &foreign);
        assert!(!out.status.success(), "a gait table of another model must not compile ({real})");
        assert!(String::from_utf8_lossy(&out.stderr).contains("triangular_gait_is_for_this_model"));
        // a model header of other parameter defaults beside the plant, in either order: an
        // #error naming the mix-up (the macros were silently redefined before)
        let source = wing_models::source("triangular").expect("source");
        let edited = source.replace("tunable k = 5.692090731e-3", "tunable k = 6e-3");
        assert_ne!(edited, source);
        let other =
            wing_compiler::compile(&wing_dsl::compile_source("t.wing", &edited).expect("parses")).expect("compiles");
        std::fs::create_dir_all(dir.join("other")).expect("dir");
        std::fs::write(dir.join("other/triangular.h"), wing_compiler::emit::c::emit(&other)).expect("write");
        for (name, order) in [
            ("after.c", ["other/triangular.h", "triangular_plant.h"]),
            ("before.c", ["triangular_ss.h", "other/triangular.h"]),
        ] {
            let out =
                compile("gcc", &[], &tu(name, &[&order[..], &["triangular_plant.h", "triangular_ss.h"]].concat()));
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(!out.status.success(), "{name}: headers of two models compiled ({real})");
            assert!(err.contains("of other parameter defaults"), "{name}: {err}");
        }
        if compilers.len() == 2 {
            let plant_only = tmp.path().join(format!("size_{}", real.c_type()));
            std::fs::create_dir_all(&plant_only).expect("dir");
            let (text, data, bss) = arm_size(&s, &plant_only, real);
            eprintln!("arm-none-eabi-size, plant_arm.o, R = {R}, {real}: text {text} data {data} bss {bss} (flash {}, RAM {})", text + data, data + bss);
        }
    }
}
