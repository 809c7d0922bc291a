//! The speed-schedule header (`<model>_schedule.h`) against the Rust evaluation
//! (`wing_runtime::schedule::ScheduleTables::eval`): the same commanded-speed sequence (a
//! step, speeds below and above the grid, a frequency that changes with the speed) gives
//! the same phase, inputs and joint references, to 1e-12 relative in double and to float
//! rounding in float; the phase stays continuous across the step; the header compiles
//! cleanly with gcc and arm-none-eabi-gcc in both precisions and refuses another model's
//! header.

use std::f64::consts::TAU;
use std::path::Path;
use std::process::{Command, Output};
use wing_compiler::emit::{Options, Real};
use wing_report::schedule::{header_text, ScheduleFile};
use wing_runtime::gait::{BranchChoice, GaitSystem};
use wing_runtime::schedule::{solve_schedule, FrequencyMode, Schedule, ScheduleOptions, ScheduleTables};

const FLAGS: [&str; 8] =
    ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-Wdouble-promotion", "-Wconversion", "-O2"];
const ARM_FLAGS: [&str; 4] = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"];
/// Control period of the command sequence, s.
const DT: f64 = 0.01;
/// Relative agreement of C and Rust in double.
const DOUBLE_TOL: f64 = 1e-12;
/// Relative agreement in float: the tables and the phase are held in float (about 6e-8
/// relative each) and over the 320 steps the phase accumulates float rounding (measured 7e-6).
const FLOAT_TOL: f64 = 2e-5;

/// Whether a compiler runs; with its `WINGC_REQUIRE_*` variable set a missing one fails the test.
fn available(compiler: &str, require: &str) -> bool {
    let found = Command::new(compiler).arg("--version").output().is_ok_and(|o| o.status.success());
    let required = std::env::var(require).is_ok_and(|v| !v.is_empty() && v != "0");
    assert!(found || !required, "{compiler} not found but {require} is set");
    found
}

fn symbolic(edit: (&str, &str)) -> wing_compiler::ir::SymbolicBilinear {
    let source = wing_models::source("triangular").expect("source");
    assert!(source.contains(edit.0), "the triangular source changed");
    let model = wing_dsl::compile_source("triangular.wing", &source.replace(edit.0, edit.1)).expect("compiles");
    wing_compiler::compile(&model).expect("compiles")
}

/// A schedule of the triangular model at w = 4 on 4 speeds, with the frequencies then set to
/// change along the grid so that the evaluation's frequency interpolation is exercised.
fn schedule() -> (Schedule, u64) {
    let model = wing_models::bilinear("triangular").expect("model");
    let sys = GaitSystem::new(&model).expect("system");
    let opts =
        ScheduleOptions { lo: 0.1, hi: 0.4, n: 4, frequency: FrequencyMode::Fixed(4.0), choice: BranchChoice::Both };
    let mut s = solve_schedule(sys, None, &opts).expect("schedule");
    for (k, p) in s.points.iter_mut().enumerate() {
        p.omega = 4.0 + 1.5 * k as f64;
    }
    (s, model.model_hash)
}

/// Commanded speeds: in range, a step up, below the grid, above it.
fn commands() -> Vec<f64> {
    (0..320)
        .map(|k| match k {
            0..=99 => 0.15,
            100..=199 => 0.35,
            200..=259 => 0.05,
            _ => 0.5,
        })
        .collect()
}

fn program(real: Real, cmds: &[f64]) -> String {
    let list: Vec<String> = cmds.iter().map(|v| real.literal(*v)).collect();
    format!(
        r#"#include <stdio.h>
#include "triangular.h"
#include "triangular_schedule.h"
static const triangular_schedule_real cmds[{n}] = {{ {list} }};
int main(void) {{
    triangular_schedule_real phase = {zero};
    triangular_schedule_real u[TRIANGULAR_SCHEDULE_NU];
    triangular_schedule_real joint[TRIANGULAR_SCHEDULE_NJ];
    int k, j;
    for (k = 0; k < {n}; k++) {{
        int status = triangular_schedule_eval(cmds[k], {dt}, &phase, u, joint);
        printf("%d %.17g", status, (double)phase);
        for (j = 0; j < TRIANGULAR_SCHEDULE_NU; j++) printf(" %.17g", (double)u[j]);
        for (j = 0; j < TRIANGULAR_SCHEDULE_NJ; j++) printf(" %.17g", (double)joint[j]);
        printf("\n");
    }}
    return 0;
}}
"#,
        n = cmds.len(),
        list = list.join(", "),
        zero = real.literal(0.0),
        dt = real.literal(DT),
    )
}

/// Writes the model header, the schedule header and `main.c` into `dir` and runs `compiler`.
fn compile(compiler: &str, extra: &[&str], dir: &Path, model: &str, schedule: &str, main: &str, link: bool) -> Output {
    std::fs::write(dir.join("triangular.h"), model).expect("write model header");
    std::fs::write(dir.join("triangular_schedule.h"), schedule).expect("write schedule header");
    std::fs::write(dir.join("main.c"), main).expect("write program");
    let mut cmd = Command::new(compiler);
    cmd.args(FLAGS).args(extra).arg("-I").arg(dir).arg(dir.join("main.c"));
    if link {
        cmd.arg("-o").arg(dir.join("main")).arg("-lm");
    } else {
        cmd.arg("-c").arg("-o").arg(dir.join("main.o"));
    }
    cmd.output().expect("the compiler runs")
}

fn headers(real: Real, s: &Schedule, hash: u64) -> (String, String) {
    let file = ScheduleFile::new(s.clone(), hash, &[], real, 400, 0.0);
    let sched = header_text(&file, hash).expect("header");
    let model = wing_compiler::emit::c::emit_with(&symbolic(("", "")), &Options::default().with_real(real));
    (model, sched)
}

/// The largest difference of C's numbers from Rust's over the sequence, relative to the
/// largest magnitude of each kind (phase, inputs, joints).
fn compare(real: Real, s: &Schedule, out: &str, cmds: &[f64]) -> [f64; 3] {
    let t = ScheduleTables::new(s);
    let (nu, nj) = (t.n_inputs(), t.n_joints());
    let (mut u, mut a) = (vec![0.0; nu], vec![0.0; nj]);
    let mut phase = 0.0;
    let held = |x: f64| if real == Real::Float { f64::from(x as f32) } else { x };
    let (mut worst, mut scale) = ([0.0f64; 3], [TAU, 0.0f64, 0.0f64]);
    let mut diffs = Vec::new();
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), cmds.len());
    for (line, &v) in lines.iter().zip(cmds) {
        let status = t.eval(held(v), held(DT), &mut phase, &mut u, &mut a).expect("buffers");
        let c: Vec<f64> = line.split(' ').map(|x| x.parse().expect("a number")).collect();
        assert_eq!(c.len(), 2 + nu + nj);
        assert_eq!(c[0] as i32, status.code(), "status at v_cmd = {v}");
        let mut d = [(c[1] - phase).abs(), 0.0, 0.0];
        // the phase is compared modulo 2 pi (a float rounding may wrap it the other way)
        d[0] = d[0].min(TAU - d[0]);
        for j in 0..nu {
            d[1] = d[1].max((c[2 + j] - u[j]).abs());
            scale[1] = scale[1].max(u[j].abs());
        }
        for j in 0..nj {
            d[2] = d[2].max((c[2 + nu + j] - a[j]).abs());
            scale[2] = scale[2].max(a[j].abs());
        }
        diffs.push(d);
    }
    for d in diffs {
        for i in 0..3 {
            worst[i] = worst[i].max(d[i] / scale[i]);
        }
    }
    worst
}

#[test]
fn c_evaluation_equals_rust_in_double_and_float() {
    if !available("gcc", "WINGC_REQUIRE_GCC") {
        eprintln!("SKIPPED: gcc not found (CI installs it); the schedule header was not compiled");
        return;
    }
    let (s, hash) = schedule();
    let cmds = commands();
    for (real, tol) in [(Real::Double, DOUBLE_TOL), (Real::Float, FLOAT_TOL)] {
        let (model, sched) = headers(real, &s, hash);
        let dir = tempfile::tempdir().expect("temp dir");
        let out = compile("gcc", &[], dir.path(), &model, &sched, &program(real, &cmds), true);
        assert!(out.status.success(), "gcc failed ({real}):\n{}", String::from_utf8_lossy(&out.stderr));
        let run = Command::new(dir.path().join("main")).output().expect("the program runs");
        assert!(run.status.success());
        let text = String::from_utf8_lossy(&run.stdout).into_owned();
        let worst = compare(real, &s, &text, &cmds);
        eprintln!(
            "{real}: C - Rust relative: phase {:.2e}, inputs {:.2e}, joints {:.2e}",
            worst[0], worst[1], worst[2]
        );
        assert!(worst.iter().all(|&w| w <= tol), "{real}: {worst:?} above {tol}");
        // phase continuity: every step advances the phase by w(v_cmd) dt, the step included
        let t = ScheduleTables::new(&s);
        let phases: Vec<f64> =
            text.lines().map(|l| l.split(' ').nth(1).expect("phase").parse().expect("number")).collect();
        for (k, pair) in phases.windows(2).enumerate() {
            let (w, _, _, _) = t.phasors_at(cmds[k + 1]);
            let step = (pair[1] - pair[0]).rem_euclid(TAU);
            assert!((step - w * DT).abs() < 1e-4 * w * DT + 1e-6, "{real}: step {k}: {step} != {}", w * DT);
        }
    }
}

#[test]
fn the_header_compiles_for_a_cortex_m4f_in_both_precisions() {
    if !available("arm-none-eabi-gcc", "WINGC_REQUIRE_ARM_GCC") {
        eprintln!("SKIPPED: arm-none-eabi-gcc not found; the ARM compile was not checked");
        return;
    }
    let (s, hash) = schedule();
    for real in [Real::Float, Real::Double] {
        let (model, sched) = headers(real, &s, hash);
        let dir = tempfile::tempdir().expect("temp dir");
        let main = format!(
            "#include \"triangular.h\"\n#include \"triangular_schedule.h\"\n\
             typedef triangular_schedule_real real;\n\
             int tick(real v, real *phase, real *u, real *joint);\n\
             int tick(real v, real *phase, real *u, real *joint) {{\n\
             return triangular_schedule_eval(v, {dt}, phase, u, joint);\n}}\n",
            dt = real.literal(DT)
        );
        let out = compile("arm-none-eabi-gcc", &ARM_FLAGS, dir.path(), &model, &sched, &main, false);
        assert!(out.status.success(), "arm-none-eabi-gcc failed ({real}):\n{}", String::from_utf8_lossy(&out.stderr));
    }
}

#[test]
fn a_schedule_for_another_model_refuses_to_compile() {
    if !available("gcc", "WINGC_REQUIRE_GCC") {
        eprintln!("SKIPPED: gcc not found");
        return;
    }
    let (s, hash) = schedule();
    let (model, sched) = headers(Real::Double, &s, hash);
    let main = "#include \"triangular.h\"\n#include \"triangular_schedule.h\"\nint main(void) { return 0; }\n";
    let dir = tempfile::tempdir().expect("temp dir");
    let ok = compile("gcc", &[], dir.path(), &model, &sched, main, false);
    assert!(ok.status.success(), "the right model header:\n{}", String::from_utf8_lossy(&ok.stderr));
    // the same model with one parameter default changed: same sizes, another hash
    let other = wing_compiler::emit::c::emit(&symbolic(("tunable k = 5.692090731e-3", "tunable k = 6e-3")));
    let bad = compile("gcc", &[], dir.path(), &other, &sched, main, false);
    assert!(!bad.status.success(), "a schedule for another model must not compile");
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("triangular_schedule_is_for_this_model") && err.contains("negative"), "{err}");
    // the same schedule twice is skipped; a second, different one of the model is an error
    // (a plain include guard used to drop it without a word)
    let mut faster = s.clone();
    faster.points[0].omega += 1.0;
    let (_, second) = headers(Real::Double, &faster, hash);
    std::fs::write(dir.path().join("second.h"), second).expect("write");
    let twice = main.replace("int main", "#include \"triangular_schedule.h\"\nint main");
    let ok = compile("gcc", &[], dir.path(), &model, &sched, &twice, false);
    assert!(ok.status.success(), "the same schedule twice:\n{}", String::from_utf8_lossy(&ok.stderr));
    let two = main.replace("int main", "#include \"second.h\"\nint main");
    let bad = compile("gcc", &[], dir.path(), &model, &sched, &two, false);
    assert!(!bad.status.success(), "two different schedules of one model compiled");
    assert!(String::from_utf8_lossy(&bad.stderr).contains("a second, different speed schedule"));
}
