//! `wingc watch`: a temp copy of a model is edited (bad, then good) while watched;
//! the output shows the error, then the model checking again, and it keeps running.

mod common;

use std::io::{BufRead, BufReader, Read};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Longest wait for the watcher to react; a watcher slower than this is stuck.
const REACTION_BOUND: Duration = Duration::from_secs(30);

/// Kills the watcher when the test ends, however it ends.
struct Watcher(Child);

impl Drop for Watcher {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Forwards each line of a stream to a channel.
fn forward(stream: impl Read + Send + 'static, tx: mpsc::Sender<String>) {
    std::thread::spawn(move || {
        for line in BufReader::new(stream).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
}

/// Reads lines until each of `needles` has appeared in a line read by this call; all
/// lines read are kept in `seen`, for messages. The watcher's stdout and stderr are
/// two pipes, so lines of one round may arrive in either order across the two.
fn wait_for(rx: &mpsc::Receiver<String>, needles: &[&str], seen: &mut Vec<String>) {
    let deadline = Instant::now() + REACTION_BOUND;
    let mut missing: Vec<&str> = needles.to_vec();
    while let Some(left) = deadline.checked_duration_since(Instant::now()) {
        match rx.recv_timeout(left) {
            Ok(line) => {
                missing.retain(|needle| !line.contains(needle));
                seen.push(line);
                if missing.is_empty() {
                    return;
                }
            }
            Err(_) => break,
        }
    }
    panic!("no line with {missing:?} within {REACTION_BOUND:?}; output:\n{}", seen.join("\n"));
}

/// Starts `wingc watch path`; its stdout and stderr lines arrive on the channel.
fn watch(path: &std::path::Path) -> (Watcher, mpsc::Receiver<String>) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_wingc"))
        .args(["--no-color", "watch", path.to_str().expect("path")])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("wingc watch starts");
    let (tx, rx) = mpsc::channel();
    forward(child.stdout.take().expect("stdout"), tx.clone());
    forward(child.stderr.take().expect("stderr"), tx);
    (Watcher(child), rx)
}

#[test]
fn a_bad_edit_shows_the_error_and_a_good_one_checks_again() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let file = tmp.path().join("watched.wing");
    let good = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/triangular.wing")).expect("model");
    std::fs::write(&file, &good).expect("write");
    let (_watcher, rx) = watch(&file);
    let mut seen = Vec::new();
    wait_for(&rx, &["model triangular", "== watching"], &mut seen);
    std::fs::write(&file, good.replace("[kg/m^3]", "[kg/m^2]")).expect("bad edit");
    wait_for(&rx, &["unit mismatch", "== watching"], &mut seen);
    std::fs::write(&file, &good).expect("good edit");
    wait_for(&rx, &["model triangular", "== watching"], &mut seen);
    assert!(seen.iter().any(|l| l.contains("watched.wing:")), "the error names the file and place");
}

#[cfg(unix)]
#[test]
fn a_save_that_renames_a_new_file_over_a_symbolic_link_is_seen() {
    // the link and its target in different folders: an editor saving by rename replaces
    // the link itself, an event only the link's folder reports
    let tmp = tempfile::tempdir().expect("tempdir");
    let (real, links) = (tmp.path().join("real"), tmp.path().join("links"));
    std::fs::create_dir_all(&real).expect("dir");
    std::fs::create_dir_all(&links).expect("dir");
    let good = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/triangular.wing")).expect("model");
    std::fs::write(real.join("m.wing"), &good).expect("write");
    let link = links.join("m.wing");
    std::os::unix::fs::symlink(real.join("m.wing"), &link).expect("symlink");
    let (_watcher, rx) = watch(&link);
    let mut seen = Vec::new();
    wait_for(&rx, &["model triangular", "== watching"], &mut seen);
    let new = links.join(".m.wing.swp");
    std::fs::write(&new, good.replace("[kg/m^3]", "[kg/m^2]")).expect("bad edit");
    std::fs::rename(&new, &link).expect("rename over the link");
    wait_for(&rx, &["unit mismatch", "== watching"], &mut seen);
}
