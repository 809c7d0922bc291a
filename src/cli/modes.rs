//! `wingc modes MODEL`: undamped natural frequencies, `(K - w^2 J0) x = 0`, as the table of
//! [`wing_report::modes::modes_table`] or JSON; a spinner on a terminal while they are solved.

use super::load::{bilinear_of, load};
use super::progress::{shown, Step};
use super::CliError;
use wing_runtime::gait::system::MAX_DENSE_THETA;
use wing_runtime::modes::{lowest_modes, natural_modes, SPARSE_MODE_COUNT};

/// Prints the natural modes as a table (`count` elastic modes) or JSON.
pub fn run(spec: &str, json: bool, count: usize, color: bool) -> Result<(), CliError> {
    let step = Step::start(&format!("compiling {spec}"), shown(json));
    let bil = load(spec, color).and_then(|l| bilinear_of(&l))?;
    step.say(&format!("solving (K - w^2 J0) x = 0 on {} coordinates", bil.n_theta()));
    // above the dense limit only the lowest modes are computed: as many as the table lists
    let modes = if bil.n_theta() > MAX_DENSE_THETA {
        lowest_modes(&bil, count.max(SPARSE_MODE_COUNT))
    } else {
        natural_modes(&bil)
    }
    .map_err(|e| CliError::Failed(e.to_string()));
    drop(step);
    let modes = modes?;
    if json {
        println!("{}", wing_report::output::json_string(&modes)?);
        return Ok(());
    }
    let n_translations = bil.parts.geometry.free_axis_list().len();
    print!("{}", wing_report::modes::modes_table(&modes, n_translations, count));
    Ok(())
}
