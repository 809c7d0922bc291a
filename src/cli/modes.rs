//! `wingc modes MODEL`: undamped natural frequencies.

use super::load::load;
use super::CliError;
use wing_runtime::modes::{natural_modes, ModeClass};

/// Prints the natural modes as a table or JSON.
pub fn run(spec: &str, json: bool, count: usize, color: bool) -> Result<(), CliError> {
    let loaded = load(spec, color)?;
    let bil = loaded.bilinear()?;
    let modes = natural_modes(&bil).map_err(|e| CliError::Failed(e.to_string()))?;
    if json {
        println!("{}", wing_report::output::json_string(&modes)?);
        return Ok(());
    }
    println!("natural modes of {} ({} coordinates), (K - w^2 J0) x = 0", modes.model, modes.n_theta);
    let rigid = modes.modes.iter().filter(|m| m.rigid).count();
    if rigid > 0 {
        println!("rigid modes: {rigid} (the free rotations, which no joint restrains)");
    }
    println!("{:>4}  {:>12}  {:>10}  {:<14}  {:>10}", "#", "w [rad/s]", "f [Hz]", "class", "sym. frac.");
    for m in modes.elastic().take(count) {
        let class = match m.class {
            Some(ModeClass::Symmetric) => "symmetric",
            Some(ModeClass::Antisymmetric) => "antisymmetric",
            None => "-",
        };
        let frac = m.symmetric_fraction.map(|f| format!("{f:.4}")).unwrap_or_else(|| "-".into());
        println!("{:>4}  {:>12.6}  {:>10.6}  {:<14}  {:>10}", m.index, m.omega, m.hertz, class, frac);
    }
    Ok(())
}
