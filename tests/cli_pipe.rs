//! A closed output pipe (`wingc ... | head -1`) ends wingc quietly, never with a panic.

use std::io::Read;
use std::process::{Command, Stdio};

#[test]
fn a_closed_stdout_pipe_is_not_a_panic() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_wingc"))
        .args(["check", "triangular", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("wingc starts");
    // close the reading end at once, before wingc has written anything
    drop(child.stdout.take());
    let mut stderr = String::new();
    child.stderr.take().expect("stderr").read_to_string(&mut stderr).expect("stderr readable");
    let status = child.wait().expect("wingc ends");
    assert!(!stderr.contains("panicked"), "wingc panicked on a closed pipe: {stderr}");
    assert_ne!(status.code(), Some(101), "exit status of a Rust panic: {stderr}");
}
