//! Spinners on stderr for the solves that can take more than a second: drawn only when
//! stderr is a terminal and the command is not asked for quiet or JSON output, so pipes
//! and tests stay clean.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

/// Spinner refresh interval.
const TICK: Duration = Duration::from_millis(120);

/// Whether spinners are drawn: stderr is a terminal and the output is not quiet.
pub fn shown(quiet: bool) -> bool {
    !quiet && std::io::stderr().is_terminal()
}

/// A spinner on stderr for one long step, cleared when dropped; drawn only when `show`.
pub struct Step(ProgressBar);

impl Step {
    /// Starts the step `what`.
    pub fn start(what: &str, show: bool) -> Step {
        let target = if show { ProgressDrawTarget::stderr() } else { ProgressDrawTarget::hidden() };
        let bar = ProgressBar::with_draw_target(None, target);
        if let Ok(style) = ProgressStyle::with_template("{spinner} {msg} ({elapsed})") {
            bar.set_style(style);
        }
        bar.set_message(what.to_string());
        bar.enable_steady_tick(TICK);
        Step(bar)
    }

    /// Says what the step does now.
    pub fn say(&self, what: &str) {
        self.0.set_message(what.to_string());
    }
}

impl Drop for Step {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}
