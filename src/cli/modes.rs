//! `wingc modes MODEL`: undamped natural frequencies, `(K - w^2 J0) x = 0`, as the table of
//! [`wing_report::modes::modes_table`] or JSON; a spinner on a terminal while they are solved.

use super::load::{bilinear_of, load};
use super::CliError;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;
use wing_runtime::gait::system::MAX_DENSE_THETA;
use wing_runtime::modes::{lowest_modes, natural_modes, SPARSE_MODE_COUNT};

/// How often the spinner redraws.
const TICK: Duration = Duration::from_millis(120);

/// A spinner on stderr when it is a terminal, hidden otherwise (pipes and tests stay clean).
fn spinner() -> ProgressBar {
    let target =
        if std::io::stderr().is_terminal() { ProgressDrawTarget::stderr() } else { ProgressDrawTarget::hidden() };
    let bar = ProgressBar::with_draw_target(None, target);
    if let Ok(style) = ProgressStyle::with_template("{spinner} {msg} ({elapsed})") {
        bar.set_style(style);
    }
    bar.enable_steady_tick(TICK);
    bar
}

/// Prints the natural modes as a table (`count` elastic modes) or JSON.
pub fn run(spec: &str, json: bool, count: usize, color: bool) -> Result<(), CliError> {
    let bar = spinner();
    bar.set_message(format!("compiling {spec}"));
    let loaded = load(spec, color);
    let bil = loaded.and_then(|l| bilinear_of(&l));
    let bil = match bil {
        Ok(b) => b,
        Err(e) => {
            bar.finish_and_clear();
            return Err(e);
        }
    };
    bar.set_message(format!("solving (K - w^2 J0) x = 0 on {} coordinates", bil.n_theta()));
    // above the dense limit only the lowest modes are computed: as many as the table lists
    let modes = if bil.n_theta() > MAX_DENSE_THETA {
        lowest_modes(&bil, count.max(SPARSE_MODE_COUNT))
    } else {
        natural_modes(&bil)
    }
    .map_err(|e| CliError::Failed(e.to_string()));
    bar.finish_and_clear();
    let modes = modes?;
    if json {
        println!("{}", wing_report::output::json_string(&modes)?);
        return Ok(());
    }
    let n_translations = bil.parts.geometry.free_axis_list().len();
    print!("{}", wing_report::modes::modes_table(&modes, n_translations, count));
    Ok(())
}
