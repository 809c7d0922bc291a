//! Cost per simulated period of the reduced (10), bilinear (7) and nonlinear (6)
//! models on the compiled triangular model, at d = 0.01, 0.005, 0.0025 m (n x 4 per
//! halving): the growth should be linear in the masses.
//!
//! Run with `cargo bench --bench simulate_scaling`. The drive is a small travelling
//! wave (linear regime), the same shape at every refinement. The marginal cost
//! `(T(4 periods) - T(2 periods)) / 2` excludes the one-time setup (the sparse
//! factorizations, which cost more than linear in n on a 2D lattice); the setup is
//! reported beside it.

use num_complex::Complex64;
use std::time::Instant;
use wing_runtime::simulate::{simulate, Drive, ModelKind, SimOptions};

const SOURCE: &str = include_str!("../models/triangular.wing");

fn refined(refine: u32) -> wing_runtime::BilinearModel {
    let d = 0.01 / refine as f64;
    let text: String =
        SOURCE
            .lines()
            .map(|l| {
                if l.trim_start().starts_with("param d ") {
                    format!("param d = {d:e} [m]\n")
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
    let model = wing_dsl::compile_source("triangular.wing", &text).expect("parses");
    wing_compiler::build_bilinear(&model).expect("compiles")
}

fn main() {
    println!("seconds per simulated period (200 implicit midpoint steps), triangular model, w = 8 rad/s");
    println!("marginal cost per period, and the one-time setup, per model");
    println!(
        "{:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "masses", "reduced", "(setup)", "bilinear", "(setup)", "nonlinear", "(setup)"
    );
    for refine in [1, 2, 4] {
        let bil = refined(refine);
        let g = &bil.parts.geometry;
        let z: Vec<Complex64> = g
            .actuated_joints()
            .iter()
            .map(|&j| Complex64::from_polar(2e-5, -20.0 * g.masses[g.joints[j].mass].position[1]))
            .collect();
        let drive = Drive {
            omega: 8.0,
            z,
            amplitude_scale: 1.0 / refine as f64,
            ramp_periods: 1.0,
            higher_harmonics: Vec::new(),
        };
        let mut row = String::new();
        for kind in [ModelKind::Reduced, ModelKind::Bilinear, ModelKind::Nonlinear] {
            let time = |periods: usize| {
                let opts = SimOptions { periods, ..SimOptions::default() };
                let t = Instant::now();
                simulate(kind, &bil, &drive, &opts).expect("simulates");
                t.elapsed().as_secs_f64()
            };
            let (t2, t4) = (time(2), time(4));
            let per_period = (t4 - t2) / 2.0;
            row.push_str(&format!(" {:>10.4} {:>10.4}", per_period, t2 - 2.0 * per_period));
        }
        println!("{:>8}{row}", bil.n_masses());
    }
}
