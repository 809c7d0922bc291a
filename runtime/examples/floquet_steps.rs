//! Prints the Floquet multipliers of small motions of a paper model (the period map
//! linearized about the straight, undeformed motion at `v_y`, no input) for both
//! time-stepping rules and a few step counts: how many directions stay slow, which is what a
//! Krylov solve on the period map has to resolve (docs/refinement.md).
//!
//! `cargo run --release -p wing-runtime --example floquet_steps [MODEL [W [STEPS,...]]]`

use wing_runtime::simulate::{ModelKind, PeriodMap, Scheme};

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "triangular".into());
    let omega: f64 = args.next().and_then(|w| w.parse().ok()).unwrap_or(4.0);
    let steps: Vec<usize> =
        args.next().map(|s| s.split(',').filter_map(|x| x.parse().ok()).collect()).unwrap_or_else(|| vec![200, 400]);
    let Some(model) = wing_models::bilinear(&name) else {
        eprintln!("no built-in model `{name}`");
        std::process::exit(2);
    };
    let period = 2.0 * std::f64::consts::PI / omega;
    println!("{name}, w = {omega} rad/s, linearized about v = v_y = {} m/s", model.parts.v_y);
    println!("| scheme | steps per period | multipliers above 0.5 | above 0.1 | largest below 1 |");
    println!("|---|---:|---:|---:|---:|");
    for scheme in [Scheme::Midpoint, Scheme::Sdirk2] {
        for &n in &steps {
            let map = match PeriodMap::with_scheme(ModelKind::Nonlinear, &model, (period, n), 1e-12, scheme) {
                Ok(m) => m,
                Err(e) => {
                    eprintln!("{scheme} at {n} steps: {e}");
                    continue;
                }
            };
            let mono = map.linearized_monodromy(model.parts.v_y);
            // the body angles' neutral multipliers (1) are left out
            let Some(eig) = wing_runtime::periodic::eigenvalues(&mono) else {
                eprintln!("{scheme} at {n} steps: the eigenvalue iteration did not converge");
                continue;
            };
            let moduli: Vec<f64> = eig.iter().map(|z| z.norm()).filter(|m| (m - 1.0).abs() > 1e-9).collect();
            let above = |t: f64| moduli.iter().filter(|&&m| m > t).count();
            let largest = moduli.iter().copied().filter(|&m| m < 1.0).fold(0.0, f64::max);
            println!("| {scheme} | {n} | {} | {} | {largest:.4} |", above(0.5), above(0.1));
        }
    }
}
