//! `wingc watch MODEL [-- COMMAND ...]`: re-check (or rerun a wingc subcommand) each
//! time the model file is saved, and keep watching whatever the result (docs/editor.md).

use super::CliError;
use notify_debouncer_mini::notify::RecursiveMode;
use notify_debouncer_mini::{new_debouncer, DebounceEventResult};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

/// Saves closer together than this are one change (editors write a file in several steps).
const DEBOUNCE: Duration = Duration::from_millis(200);

/// Watches `model` and reacts to each save; returns only when watching itself fails.
pub fn run(model: &Path, command: &[String], color: bool) -> Result<(), CliError> {
    let cannot = |e: std::io::Error| CliError::Failed(format!("cannot watch `{}`: {e}", model.display()));
    let file = model.canonicalize().map_err(cannot)?;
    // The path as given, its folder resolved but not the file: when it is a symbolic link,
    // an editor that saves by renaming a new file over it replaces the link, which only a
    // watch on the link's own folder sees.
    let given_dir = match model.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(p) => p.canonicalize().map_err(cannot)?,
        None => PathBuf::from(".").canonicalize().map_err(cannot)?,
    };
    let given = model.file_name().map_or_else(|| file.clone(), |n| given_dir.join(n));
    // Editors often save by writing a new file and renaming it over the old one, which
    // ends a watch on the file itself; the folders' watches see every save.
    let mut dirs = vec![given_dir];
    if let Some(d) = file.parent().filter(|d| !dirs.iter().any(|x| x == d)) {
        dirs.push(d.to_path_buf());
    }
    let (tx, rx) = mpsc::channel::<DebounceEventResult>();
    let mut debouncer = new_debouncer(DEBOUNCE, tx).map_err(|e| CliError::Failed(format!("cannot watch: {e}")))?;
    for dir in &dirs {
        debouncer
            .watcher()
            .watch(dir, RecursiveMode::NonRecursive)
            .map_err(|e| CliError::Failed(format!("cannot watch `{}`: {e}", dir.display())))?;
    }
    let name = model.display().to_string();
    // Reading the file is an event too (ours and the command's); only new contents count.
    // It is read through the path given, which follows the link if it still is one.
    let mut last = std::fs::read(model).ok();
    react(&name, command, color, "start");
    for result in rx {
        match result {
            Ok(events) if events.iter().any(|e| e.path == file || e.path == given) => {
                let now = std::fs::read(model).ok();
                if now != last {
                    last = now;
                    react(&name, command, color, "change");
                }
            }
            Ok(_) => {}
            Err(e) => eprintln!("watch: {e}"),
        }
    }
    Err(CliError::Failed("the file watcher stopped".into()))
}

/// One round: a header line, then the check's summary or diagnostics, or the command's output.
fn react(name: &str, command: &[String], color: bool, why: &str) {
    println!("== {why}: {name}");
    if command.is_empty() {
        if let Err(e) = super::check::run(name, false, color) {
            e.report();
        }
    } else {
        rerun(command);
    }
    println!("== watching {name} (Ctrl-C to stop)");
    let _ = std::io::stdout().flush();
}

/// Runs `wingc COMMAND...` as a child, its output passed through, and says how it ended.
fn rerun(command: &[String]) {
    let exe = match std::env::current_exe() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: cannot find the wingc executable to rerun: {e}");
            return;
        }
    };
    let _ = std::io::stdout().flush();
    match std::process::Command::new(exe).args(command).status() {
        Ok(s) if s.success() => println!("== `wingc {}` succeeded", command.join(" ")),
        Ok(s) => println!("== `wingc {}` failed ({s})", command.join(" ")),
        Err(e) => eprintln!("error: cannot run `wingc {}`: {e}", command.join(" ")),
    }
}
