//! Where the time of Theorem 1 goes on refined models (docs/scale.md#figures): for the
//! triangular model at several lattice spacings, the compile, the gait system, one sparse
//! factorization of `A(4)`, one Lanczos run per branch (with its operator applications), and
//! optionally the whole frequency search (surrogate, continuation grid and plain grid, or
//! the surrogate alone). A benchmark, not a test.
//!
//! `cargo run --release --example gait_scale [D,D,...] [--search | --surrogate]` (default
//! 0.01,0.005,0.0025)

mod common;

use std::time::Instant;
use wing_runtime::gait::theorem1::solve_factored;
use wing_runtime::gait::{
    optimal_search, Branch, Cost, Factored, GaitSystem, Method, SearchOptions, SearchStrategy, SurrogateOptions,
};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let search = args.iter().any(|a| a == "--search");
    let surrogate_only = args.iter().any(|a| a == "--surrogate");
    let spacings = common::spacings(&[0.01, 0.005, 0.0025]);
    println!("| d (m) | masses | compile | gait system | factor A(4) | Lanczos sym | Lanczos anti | search 0.2..50 |");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|");
    for d in spacings {
        let t = Instant::now();
        let model = match common::triangular_at(d) {
            Ok(model) => model,
            Err(why) => {
                eprintln!("d = {d}: {why}");
                continue;
            }
        };
        let t_compile = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let sys = GaitSystem::new(&model).expect("gait system");
        let t_sys = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let mut fac = Factored::new(&sys, 4.0).expect("factors");
        let t_factor = t.elapsed().as_secs_f64();
        let mut lanczos = Vec::new();
        for b in [Branch::Symmetric, Branch::Antisymmetric] {
            let t = Instant::now();
            let p = solve_factored(&sys, &mut fac, &Cost::effort(), b, Method::Auto).expect("Theorem 1");
            lanczos.push(format!("{:.3} s ({} applications)", t.elapsed().as_secs_f64(), p.matvecs));
        }
        let t_search = if search || surrogate_only {
            let surrogate = SearchStrategy::Surrogate(SurrogateOptions::default());
            let mut kinds = vec![("surrogate", true, surrogate)];
            if !surrogate_only {
                kinds.push(("continuation", true, SearchStrategy::Grid));
                kinds.push(("plain", false, SearchStrategy::Grid));
            }
            let mut parts = Vec::new();
            for (name, continuation, strategy) in kinds {
                let t = Instant::now();
                let opts = SearchOptions { continuation, strategy, ..SearchOptions::new(&sys, 0.2, 50.0) };
                let r = optimal_search(&sys, &opts, None).expect("search");
                let evaluations = r.curve.as_ref().map_or(0, |c| c.evaluations);
                parts.push(format!(
                    "{name}: {:.2} s, {evaluations} evaluations (w* = {:.8}, gamma* = {:.10e})",
                    t.elapsed().as_secs_f64(),
                    r.omega,
                    r.gamma.unwrap_or(f64::NAN)
                ));
            }
            parts.join("; ")
        } else {
            "-".into()
        };
        println!(
            "| {d} | {} | {t_compile:.2} s | {t_sys:.2} s | {t_factor:.3} s | {} | {} | {t_search} |",
            model.n_masses(),
            lanczos[0],
            lanczos[1]
        );
    }
}
