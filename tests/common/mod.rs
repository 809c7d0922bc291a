//! Helpers shared by the command-line tests: run the `wingc` binary, read its output.
#![allow(dead_code)] // each test file uses its own subset

use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

/// Runs the `wingc` binary built for these tests with `args`.
pub fn wingc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wingc")).args(args).output().expect("wingc runs")
}

/// The exit status (-1 when killed by a signal).
pub fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Standard output as JSON, after checking the run succeeded.
pub fn json(o: &Output) -> Value {
    assert_eq!(code(o), 0, "{}", stderr(o));
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("stdout is not JSON ({e})"))
}

/// A JSON number.
pub fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// A JSON file.
pub fn read_json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).expect("file")).expect("JSON")
}

/// `wingc gait schedule` of the triangular model over a small grid (4 speeds at one
/// frequency), up to its `--out` flag: the schedule the schedule and FMU tests share.
pub const SMALL_SCHEDULE: [&str; 10] =
    ["gait", "schedule", "triangular", "--speeds", "0.1..0.4", "--n", "4", "--omega", "4", "--out"];
