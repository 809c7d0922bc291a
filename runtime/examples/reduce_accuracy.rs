//! Prints the accuracy table of reduced-order models of a paper model:
//! `gamma_R / gamma - 1` at w = 4, 8 and the global optimum for R = 8 .. 64, modal and enriched.
//!
//! `cargo run --release -p wing-runtime --example reduce_accuracy [MODEL [BASIS,...]]`

use wing_runtime::gait::GaitSystem;
use wing_runtime::reduce::{accuracy_at, BasisKind, ReducedModel};

/// Frequencies of the table, rad/s: two slow gaits and the triangular model's global optimum.
const OMEGAS: [f64; 3] = [4.0, 8.0, 39.88];
/// A log grid over 3..48 rad/s that misses the table's frequencies (a basis for a search range).
const LOG_GRID: [f64; 5] = [3.0, 6.0, 12.0, 24.0, 48.0];
/// Gait-shape vectors in an enriched basis of 24 or more vectors.
const GAIT_EXTRA: usize = 14;

/// Gait-shape vectors for a basis of `r`: in proportion below `R = 24`, then [`GAIT_EXTRA`].
fn gait_extra(r: usize) -> usize {
    (GAIT_EXTRA * r / 24).min(GAIT_EXTRA)
}
/// Basis sizes of the table.
const SIZES: [usize; 6] = [8, 16, 24, 32, 48, 64];

/// The basis kind of a table row for a given `R`.
type KindOf = Box<dyn Fn(usize) -> BasisKind>;

fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "triangular".into());
    // optional: a comma-separated list of the basis rows to print (default: all)
    let only: Option<Vec<String>> = std::env::args().nth(2).map(|s| s.split(',').map(String::from).collect());
    let Some(model) = wing_models::bilinear(&name) else {
        eprintln!("unknown model {name}");
        std::process::exit(1);
    };
    let sys = match GaitSystem::new(&model) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let kinds: Vec<(&str, KindOf)> = vec![
        ("modal", Box::new(|_| BasisKind::Modal)),
        ("static", Box::new(|r: usize| BasisKind::Static { extra: r / 4 })),
        ("krylov", Box::new(|r: usize| BasisKind::Krylov { extra: r / 2, omegas: LOG_GRID.to_vec() })),
        ("gait", Box::new(|r: usize| BasisKind::Gait { extra: gait_extra(r), omegas: OMEGAS.to_vec() })),
        ("gait-log", Box::new(|r: usize| BasisKind::Gait { extra: gait_extra(r), omegas: LOG_GRID.to_vec() })),
    ];
    println!("model {name}, n_theta = {}", sys.n_theta);
    println!(
        "{:>8} {:>4} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "basis", "R", "w=4", "w=8", "w=39.88", "v4", "v8", "v39.88"
    );
    for (label, kind) in &kinds {
        if only.as_ref().is_some_and(|o| !o.iter().any(|x| x == label)) {
            continue;
        }
        for &r in &SIZES {
            let red = match ReducedModel::new(&model, &sys, r, &kind(r)) {
                Ok(m) => m,
                Err(e) => {
                    println!("{label:>8} {r:>4} {e}");
                    continue;
                }
            };
            match accuracy_at(&sys, &red, &OMEGAS) {
                Ok(pts) => {
                    let f = |x: Option<f64>| x.map(|e| format!("{:+.3}%", 100.0 * e)).unwrap_or_else(|| "-".into());
                    let cells: Vec<String> = pts.iter().map(|p| f(p.rel_error)).collect();
                    let speeds: Vec<String> = pts.iter().map(|p| f(p.speed_error)).collect();
                    println!(
                        "{label:>8} {r:>4} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
                        cells[0], cells[1], cells[2], speeds[0], speeds[1], speeds[2]
                    );
                }
                Err(e) => println!("{label:>8} {r:>4} {e}"),
            }
        }
    }
}
