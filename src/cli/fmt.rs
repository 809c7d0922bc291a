//! `wingc fmt [--check] FILES...`: the canonical layout, in place or as a check (docs/editor.md).

use super::CliError;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use wing_dsl::format::{format_source, FormatError};

/// Lines of context shown around a difference by `--check`.
const CONTEXT_LINES: usize = 2;

/// Formats each file in place (atomically, only when it changes), or with `check`
/// reports each file whose layout differs; exit status 1 if any file differs or fails.
pub fn run(files: &[PathBuf], check: bool, color: bool) -> Result<(), CliError> {
    let mut failures = 0usize;
    let mut differ = Vec::new();
    for path in files {
        match one(path, check, color) {
            Ok(true) => differ.push(path.display().to_string()),
            Ok(false) => {}
            Err(msg) => {
                eprint!("{msg}");
                failures += 1;
            }
        }
    }
    if failures > 0 {
        return Err(CliError::Failed(format!("{failures} file(s) could not be formatted")));
    }
    if check && !differ.is_empty() {
        return Err(CliError::Failed(format!(
            "{} file(s) are not formatted: {} (run `wingc fmt` on them)",
            differ.len(),
            differ.join(", ")
        )));
    }
    Ok(())
}

/// Formats one file; `Ok(true)` when its layout differed.
fn one(path: &Path, check: bool, color: bool) -> Result<bool, String> {
    let name = path.display().to_string();
    let src = wing_dsl::read_model_file(path).map_err(|e| match e {
        e @ wing_dsl::source_file::ReadError::NotUtf8 { .. } => {
            wing_dsl::Diagnostics::read_error(&name, e).render(color)
        }
        e => format!("error: cannot read `{name}`: {e}\n"),
    })?;
    let out = format_source(&name, &src).map_err(|e| match e {
        FormatError::Syntax(d) => d.render(color),
        FormatError::Unsafe(m) => format!("error: {m}\n"),
    })?;
    if out == src {
        return Ok(false);
    }
    if check {
        print!("{}", diff(&name, &src, &out));
    } else {
        wing_report::output::write_atomic(path, out.as_bytes()).map_err(|e| format!("error: {e}\n"))?;
    }
    Ok(true)
}

/// A unified-diff-like view of the changed region: the common head and tail are skipped.
fn diff(name: &str, old: &str, new: &str) -> String {
    let a: Vec<&str> = old.lines().collect();
    let b: Vec<&str> = new.lines().collect();
    let head = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let tail = a[head..].iter().rev().zip(b[head..].iter().rev()).take_while(|(x, y)| x == y).count();
    let from = head.saturating_sub(CONTEXT_LINES);
    let mut out = String::new();
    let _ = writeln!(out, "Diff in {name} at line {}:", head + 1);
    for line in &a[from..head] {
        let _ = writeln!(out, " {line}");
    }
    for line in &a[head..a.len() - tail] {
        let _ = writeln!(out, "-{line}");
    }
    for line in &b[head..b.len() - tail] {
        let _ = writeln!(out, "+{line}");
    }
    let after = a.len() - tail;
    for line in &a[after..(after + CONTEXT_LINES).min(a.len())] {
        let _ = writeln!(out, " {line}");
    }
    if a.len() == b.len() && tail == a.len() - head {
        // Same lines, other line endings or a missing final newline.
        let _ = writeln!(out, "(line endings or the final newline differ)");
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn diff_shows_only_the_changed_lines() {
        let d = super::diff("f.wing", "a\nb\nc\nd\ne\nf\n", "a\nb\nc\nX\ne\nf\n");
        assert_eq!(d, "Diff in f.wing at line 4:\n b\n c\n-d\n+X\n e\n f\n");
    }
}
