//! `wingc`: the command line of the flapping-wing rectifier model compiler.
//!
//! Exit status: 0 success; 1 the model has errors or the computation failed
//! (diagnostics on stderr); 2 usage errors (bad flags or arguments); 130 Ctrl-C.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    restore_default_sigpipe();
    clean_up_on_ctrl_c();
    let args = match cli::Cli::try_parse() {
        Ok(a) => a,
        Err(e) => {
            // clap prints help/version on stdout (exit 0) and usage errors on stderr (exit 2)
            let code = e.exit_code();
            let _ = e.print();
            return ExitCode::from(code as u8);
        }
    };
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            err.report();
            ExitCode::from(err.exit_code())
        }
    }
}

/// Rust ignores SIGPIPE, so printing into a closed pipe (`wingc modes x | head -1`)
/// would panic; a command-line tool should instead end quietly, as `cat` does.
#[cfg(unix)]
fn restore_default_sigpipe() {
    // SAFETY: called once at start-up before any thread exists; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

#[cfg(not(unix))]
fn restore_default_sigpipe() {}

/// Ctrl-C ends the run as before (exit status 130), after removing the temporary files and
/// directories of the writes in progress: results are written to a temporary name and
/// renamed, so none is half-written, and with this none of the temporaries stays either.
/// A process started with SIGINT ignored (a background job) keeps ignoring it.
fn clean_up_on_ctrl_c() {
    if !sigint_ignored() {
        // a handler that cannot be installed leaves the default action: only the clean-up is lost
        let _ = ctrlc::set_handler(|| {
            wing_report::output::remove_temporaries();
            std::process::exit(130);
        });
    }
}

#[cfg(unix)]
fn sigint_ignored() -> bool {
    // SAFETY: a query only (no new action is given); `old` is a plain struct the call fills.
    unsafe {
        let mut old: libc::sigaction = std::mem::zeroed();
        libc::sigaction(libc::SIGINT, std::ptr::null(), &mut old) == 0 && old.sa_sigaction == libc::SIG_IGN
    }
}

#[cfg(not(unix))]
fn sigint_ignored() -> bool {
    false
}
