//! Long computations off the interpreter's thread: the GIL is released while they run, and
//! Ctrl-C (Python's SIGINT handler) is honoured while waiting for them.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

/// How often the waiting thread looks at Python's pending signals.
const POLL: Duration = Duration::from_millis(20);

/// Runs `f` on a worker thread and waits for it without the GIL, checking for signals every
/// [`POLL`]. On a signal whose handler raises (Ctrl-C raises `KeyboardInterrupt`), `cancel`
/// is set, so a computation that watches it (a frequency search) stops within one of its
/// steps, and the exception is raised at once; a computation that cannot watch a flag runs
/// to its end in the background and its result is dropped.
pub fn run<T, F>(py: Python<'_>, cancel: Option<Arc<AtomicBool>>, f: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce() -> T + Send + 'static,
{
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name("wingc-worker".into())
        .spawn(move || {
            // the receiver may be gone after an interrupt: nothing is waiting for the result
            let _ = tx.send(std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)));
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start a worker thread: {e}")))?;
    let mut rx = rx;
    loop {
        // the receiver is not Sync: it moves into the GIL-free closure and back
        let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        match got {
            Ok(Ok(value)) => return Ok(value),
            Ok(Err(payload)) => {
                // the panic's own message says where: keep it for the bug report
                let what = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "no message".into());
                return Err(PyRuntimeError::new_err(format!(
                    "wingc: internal error (a panic in the native module: {what}); please report it"
                )));
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err("wingc: the worker thread ended without a result"))
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
        }
        if let Err(e) = py.check_signals() {
            if let Some(flag) = &cancel {
                flag.store(true, Ordering::Relaxed);
            }
            return Err(e);
        }
    }
}
