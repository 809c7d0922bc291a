//! The C gait table (`wing_compiler::emit::c::gait_table`) compiles with
//! `gcc -std=c99 -Wall -Wextra -pedantic -Werror`, and a program built against it
//! reads back every number exactly.

use std::process::Command;
use wing_compiler::emit::c::{gait_table, GaitTable};

const FLAGS: [&str; 6] = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O2"];

/// Whether gcc runs; with `WINGC_REQUIRE_GCC` set (as `.ci/run` does) a missing gcc fails the test.
fn gcc_available() -> bool {
    let found = Command::new("gcc").arg("--version").output().is_ok_and(|o| o.status.success());
    assert!(found || std::env::var_os("WINGC_REQUIRE_GCC").is_none(), "gcc not found but WINGC_REQUIRE_GCC is set");
    found
}

const PROGRAM: &str = r#"#include <stdio.h>
#include "gait_table.h"
#include "gait_table.h"
int main(void) {
    int j;
    printf("%s %.17g %.17g %d\n", GAIT_MODEL, GAIT_OMEGA, GAIT_V_Y, GAIT_N);
#ifdef GAIT_GAMMA
    printf("%.17g\n", GAIT_GAMMA);
#endif
    for (j = 0; j < GAIT_N; j++) {
        printf("%.17g %.17g\n", gait_amplitude[j], gait_phase[j]);
    }
    return 0;
}
"#;

#[test]
fn the_gait_table_compiles_cleanly_and_reads_back_exactly() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found (CI installs it); the gait table was not compiled");
        return;
    }
    let amplitudes: Vec<f64> = (0..7).map(|j| 0.1 / (j as f64 + 3.0)).collect();
    let phases: Vec<f64> = (0..7).map(|j| (j as f64 * 0.37) % 1.0).collect();
    let table = GaitTable {
        model: "triangular",
        description: "optimal gait, cost effort, inputs both, v_y = 0.4 m/s, parameters k=0.05".into(),
        omega: 2.0 * std::f64::consts::PI * 3.1,
        v_y: 0.4,
        n_model_inputs: 7,
        gamma: Some(1.0 / 3.0),
        amplitudes: amplitudes.clone(),
        phases: phases.clone(),
        wingc_version: env!("CARGO_PKG_VERSION"),
    };
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("gait_table.h"), gait_table(&table)).expect("write header");
    std::fs::write(dir.path().join("main.c"), PROGRAM).expect("write program");
    let exe = dir.path().join("main");
    let out = Command::new("gcc")
        .args(FLAGS)
        .arg("-I")
        .arg(dir.path())
        .arg(dir.path().join("main.c"))
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("gcc runs");
    assert!(out.status.success(), "gcc failed:\n{}", String::from_utf8_lossy(&out.stderr));
    let run = Command::new(&exe).output().expect("the program runs");
    assert!(run.status.success());
    let text = String::from_utf8_lossy(&run.stdout).into_owned();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().expect("first line").split(' ').collect();
    assert_eq!(head[0], "triangular");
    assert_eq!(head[1].parse::<f64>().ok(), Some(table.omega));
    assert_eq!(head[2].parse::<f64>().ok(), Some(table.v_y));
    assert_eq!(head[3], "7");
    assert_eq!(lines.next().and_then(|l| l.parse::<f64>().ok()), Some(1.0 / 3.0));
    for j in 0..7 {
        let pair: Vec<f64> =
            lines.next().expect("a row per actuator").split(' ').map(|v| v.parse().expect("a number")).collect();
        assert_eq!(pair, vec![amplitudes[j], phases[j]], "actuator {j}");
    }
    assert!(lines.next().is_none());
}

#[test]
fn an_inconsistent_table_refuses_to_compile() {
    if !gcc_available() {
        eprintln!("SKIPPED: gcc not found");
        return;
    }
    let table = GaitTable {
        model: "m",
        description: "broken".into(),
        omega: 1.0,
        v_y: 0.1,
        n_model_inputs: 2,
        gamma: None,
        amplitudes: vec![1.0, 2.0],
        phases: vec![0.5],
        wingc_version: env!("CARGO_PKG_VERSION"),
    };
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("gait_table.h"), gait_table(&table)).expect("write header");
    let tu = dir.path().join("tu.c");
    std::fs::write(&tu, "#include \"gait_table.h\"\nint main(void) { return 0; }\n").expect("write tu");
    let out = Command::new("gcc")
        .args(FLAGS)
        .arg("-c")
        .arg(&tu)
        .arg("-o")
        .arg(dir.path().join("tu.o"))
        .output()
        .expect("gcc runs");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("2 amplitudes but 1 phases"));
}
