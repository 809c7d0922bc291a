//! The C gait table (`wing_compiler::emit::c::gait_table`) compiles with
//! `gcc -std=c99 -Wall -Wextra -pedantic -Werror -Wdouble-promotion -Wconversion` in double
//! and float after the model header it was made for, a program built against it reads back
//! every number (exactly in double, to float rounding in float), and it refuses to compile
//! after another model's header, or without one.

use std::path::Path;
use std::process::{Command, Output};
use wing_compiler::emit::c::{gait_table, GaitTable};
use wing_compiler::emit::{Options, Real};

const FLAGS: [&str; 8] =
    ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-Wdouble-promotion", "-Wconversion", "-O2"];

/// Whether gcc runs; with `WINGC_REQUIRE_GCC` set (as `.ci/run` does) a missing gcc fails the test.
fn gcc_available() -> bool {
    let found = Command::new("gcc").arg("--version").output().is_ok_and(|o| o.status.success());
    assert!(found || std::env::var_os("WINGC_REQUIRE_GCC").is_none(), "gcc not found but WINGC_REQUIRE_GCC is set");
    found
}

const PROGRAM: &str = r#"#include <stdio.h>
#include "triangular.h"
#include "gait_table.h"
#include "gait_table.h"
int main(void) {
    int j;
    printf("%s %.17g %.17g %d\n", TRIANGULAR_GAIT_MODEL, (double)TRIANGULAR_GAIT_OMEGA, (double)TRIANGULAR_GAIT_V_Y, TRIANGULAR_GAIT_N);
#ifdef TRIANGULAR_GAIT_GAMMA
    printf("%.17g\n", (double)TRIANGULAR_GAIT_GAMMA);
#endif
    for (j = 0; j < TRIANGULAR_GAIT_N; j++) {
        printf("%.17g %.17g\n", (double)triangular_gait_amplitude[j], (double)triangular_gait_phase[j]);
    }
    return 0;
}
"#;

/// The triangular model compiled from its source with `edit` applied to the source text.
fn triangular(edit: (&str, &str)) -> wing_compiler::ir::SymbolicBilinear {
    let source = wing_models::source("triangular").expect("source");
    assert!(source.contains(edit.0), "the triangular source changed");
    let model = wing_dsl::compile_source("triangular.wing", &source.replace(edit.0, edit.1)).expect("compiles");
    wing_compiler::compile(&model).expect("compiles")
}

fn table(real: Real, model_hash: Option<u64>) -> GaitTable<'static> {
    let amplitudes: Vec<f64> = (0..7).map(|j| 0.1 / (j as f64 + 3.0)).collect();
    let phases: Vec<f64> = (0..7).map(|j| (j as f64 * 0.37) % 1.0).collect();
    GaitTable {
        model: "triangular",
        description: "optimal gait, cost effort, inputs both, v_y = 0.4 m/s, parameters k=0.05".into(),
        omega: 2.0 * std::f64::consts::PI * 3.1,
        v_y: 0.4,
        n_model_inputs: wing_models::triangular::N_INPUTS,
        gamma: Some(1.0 / 3.0),
        amplitudes,
        phases,
        wingc_version: env!("CARGO_PKG_VERSION"),
        model_hash,
        real,
    }
}

/// Writes the table and `model_header` (as triangular.h) into `dir` and runs gcc on `program`.
fn compile(dir: &Path, table: &GaitTable, model_header: &str, program: &str, link: bool) -> Output {
    std::fs::write(dir.join("gait_table.h"), gait_table(table)).expect("write table");
    std::fs::write(dir.join("triangular.h"), model_header).expect("write model header");
    std::fs::write(dir.join("main.c"), program).expect("write program");
    let mut cmd = Command::new("gcc");
    cmd.args(FLAGS).arg("-I").arg(dir).arg(dir.join("main.c")).arg("-o").arg(dir.join("main"));
    if !link {
        cmd.arg("-c");
    }
    cmd.output().expect("gcc runs")
}

#[test]
fn the_gait_table_compiles_cleanly_and_reads_back_in_both_precisions() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found (CI installs it); the gait table was not compiled");
        return;
    }
    let symbolic = triangular(("", ""));
    let hash = symbolic.model_hash();
    for real in [Real::Double, Real::Float] {
        let t = table(real, Some(hash));
        let header = wing_compiler::emit::c::emit_with(&symbolic, &Options::default().with_real(real));
        let dir = tempfile::tempdir().expect("temp dir");
        let out = compile(dir.path(), &t, &header, PROGRAM, true);
        assert!(out.status.success(), "gcc failed ({real}):\n{}", String::from_utf8_lossy(&out.stderr));
        let run = Command::new(dir.path().join("main")).output().expect("the program runs");
        assert!(run.status.success());
        // what the table holds: the numbers themselves in double, rounded to float in float
        let held = |x: f64| match real {
            Real::Double => x,
            Real::Float => f64::from(x as f32),
        };
        let text = String::from_utf8_lossy(&run.stdout).into_owned();
        let mut lines = text.lines();
        let head: Vec<&str> = lines.next().expect("first line").split(' ').collect();
        assert_eq!(head[0], "triangular");
        assert_eq!(head[1].parse::<f64>().ok(), Some(held(t.omega)));
        assert_eq!(head[2].parse::<f64>().ok(), Some(held(t.v_y)));
        assert_eq!(head[3], "7");
        assert_eq!(lines.next().and_then(|l| l.parse::<f64>().ok()), Some(held(1.0 / 3.0)));
        for j in 0..7 {
            let pair: Vec<f64> =
                lines.next().expect("a row per actuator").split(' ').map(|v| v.parse().expect("a number")).collect();
            assert_eq!(pair, vec![held(t.amplitudes[j]), held(t.phases[j])], "actuator {j} ({real})");
        }
        assert!(lines.next().is_none());
    }
}

#[test]
fn a_table_for_another_model_refuses_to_compile() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found");
        return;
    }
    let right = triangular(("", ""));
    // the same model with one parameter default changed: same names, same sizes, other hash
    let other = triangular(("tunable k = 5.692090731e-3", "tunable k = 6e-3"));
    assert_ne!(right.model_hash(), other.model_hash());
    let t = table(Real::Double, Some(right.model_hash()));
    let dir = tempfile::tempdir().expect("temp dir");
    let ok = compile(dir.path(), &t, &wing_compiler::emit::c::emit(&right), PROGRAM, false);
    assert!(ok.status.success(), "the right model header:\n{}", String::from_utf8_lossy(&ok.stderr));
    let bad = compile(dir.path(), &t, &wing_compiler::emit::c::emit(&other), PROGRAM, false);
    assert!(!bad.status.success(), "a table for another model must not compile");
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("triangular_gait_is_for_this_model") && err.contains("negative"), "{err}");
    // without any model header first: a clear #error
    let alone = PROGRAM.replace("#include \"triangular.h\"\n", "");
    let missing = compile(dir.path(), &t, "", &alone, false);
    assert!(!missing.status.success());
    let err = String::from_utf8_lossy(&missing.stderr);
    assert!(err.contains("include the model header triangular.h before this table"), "{err}");
}

#[test]
fn an_inconsistent_table_refuses_to_compile() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found");
        return;
    }
    let mut t = table(Real::Double, None);
    t.model = "m";
    t.description = "broken".into();
    t.n_model_inputs = 2;
    t.amplitudes = vec![1.0, 2.0];
    t.phases = vec![0.5];
    let dir = tempfile::tempdir().expect("temp dir");
    let program = "#include \"gait_table.h\"\nint main(void) { return 0; }\n";
    let out = compile(dir.path(), &t, "", program, false);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("2 amplitudes but 1 phases"));
}

#[test]
fn one_table_twice_compiles_and_two_different_tables_do_not() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found");
        return;
    }
    let model = triangular(("", ""));
    let header = wing_compiler::emit::c::emit(&model);
    let t = table(Real::Double, Some(model.model_hash()));
    let dir = tempfile::tempdir().expect("temp dir");
    let mut other = t.clone();
    other.omega *= 2.0;
    std::fs::write(dir.path().join("cruise.h"), gait_table(&other)).expect("write the second table");
    let twice =
        PROGRAM.replace("#include \"gait_table.h\"\n", "#include \"gait_table.h\"\n#include \"gait_table.h\"\n");
    assert_ne!(twice, PROGRAM, "the program includes the table");
    let ok = compile(dir.path(), &t, &header, &twice, false);
    assert!(ok.status.success(), "the same table twice:\n{}", String::from_utf8_lossy(&ok.stderr));
    let two = PROGRAM.replace("#include \"gait_table.h\"\n", "#include \"gait_table.h\"\n#include \"cruise.h\"\n");
    let bad = compile(dir.path(), &t, &header, &two, false);
    assert!(!bad.status.success(), "two different tables in one file must not compile");
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("a second, different gait table"), "{err}");
}

/// Tables of two models share a translation unit: every name carries its model's prefix.
#[test]
fn tables_of_two_models_share_a_file() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found");
        return;
    }
    let tri = triangular(("", ""));
    let fin = {
        let model = wing_dsl::compile_source("fin.wing", wing_models::source("high_aspect_single").expect("source"))
            .expect("compiles");
        wing_compiler::compile(&model).expect("compiles")
    };
    let dir = tempfile::tempdir().expect("temp dir");
    let fin_header = wing_compiler::emit::c::emit(&fin);
    std::fs::write(dir.path().join("high_aspect_single.h"), fin_header).expect("write");
    let mut fin_table = table(Real::Double, Some(fin.model_hash()));
    fin_table.model = "high_aspect_single";
    fin_table.n_model_inputs = wing_models::high_aspect_single::N_INPUTS;
    std::fs::write(dir.path().join("fin_gait.h"), gait_table(&fin_table)).expect("write");
    let program = PROGRAM
        .replacen(
            "#include \"gait_table.h\"\n",
            "#include \"gait_table.h\"\n#include \"high_aspect_single.h\"\n#include \"fin_gait.h\"\n",
            1,
        )
        .replace("    return 0;", "    printf(\"%d\\n\", HIGH_ASPECT_SINGLE_GAIT_N);\n    return 0;");
    let t = table(Real::Double, Some(tri.model_hash()));
    let out = compile(dir.path(), &t, &wing_compiler::emit::c::emit(&tri), &program, true);
    assert!(out.status.success(), "two models' tables:\n{}", String::from_utf8_lossy(&out.stderr));
    let run = Command::new(dir.path().join("main")).output().expect("the program runs");
    assert!(run.status.success());
    let text = String::from_utf8_lossy(&run.stdout);
    assert_eq!(text.lines().last(), Some("7"), "{text}");
}
