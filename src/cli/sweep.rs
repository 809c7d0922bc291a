//! `wingc sweep SWEEP.toml --out DIR [--jobs N]`: every point of a design sweep on this
//! machine, resuming a finished part (docs/sweeps.md).

use super::CliError;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::Path;
use wing_report::sweep::{run_local, Sweep};

/// Runs the sweep and prints what it did and where the table is.
pub fn run(file: &Path, out: &Path, jobs: usize, quiet: bool) -> Result<(), CliError> {
    // a mistake in the sweep file is bad input like a model error: exit status 1
    let sweep = Sweep::from_file(file).map_err(|e| CliError::Failed(e.to_string()))?;
    let n = sweep.spec.n_points();
    let target = if !quiet && std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(None, target);
    if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} points ({elapsed})") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(format!("sweep {}", file.display()));
    let tick = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let started = std::time::Instant::now();
    let result = run_local(&sweep, out, jobs, &tick, None);
    bar.finish_and_clear();
    let (run, _table) = result?;
    if !quiet {
        println!(
            "{n} points of {} ({} computed, {} already finished, {} failed) in {:.1} s",
            sweep.model_name,
            run.computed,
            run.reused,
            run.failed,
            started.elapsed().as_secs_f64()
        );
        println!("wrote {}", out.join("table.csv").display());
    }
    Ok(())
}
