//! Cost per simulated period of the reduced (10), bilinear (7) and nonlinear (6)
//! models on the compiled triangular model, at d = 0.01, 0.005, 0.0025, 0.00125 m (400 to
//! 25,600 masses, n x 4 per halving), and of their one-time setup (building and factoring
//! the step matrices), with the exponents of `a n^p` fitted by least squares on log-log
//! axes: the growth should be at most n log n (p about 1.13 over this range).
//!
//! Run with `cargo bench --bench simulate_scaling [-- reduced|bilinear|nonlinear ...]` (the
//! models named, or all three; the others print NaN). The drive is a small travelling
//! wave (linear regime), the same shape at every refinement. Each run of `PERIODS` periods
//! is timed by the simulator's own progress reports: the setup is the time to its "set up"
//! report, and every period after the first (the first holds the ramp and the first Newton
//! matrix) is one sample of the cost per period. Those periods do the same work (the bench
//! prints it: Newton iterations a step, steps per Newton matrix), so each figure is the
//! smallest sample, against the other jobs of a shared machine, over at least two runs and
//! more while they take under a second (at most `MAX_RUNS`).

use num_complex::Complex64;
use std::time::Instant;
use wing_runtime::simulate::{simulate_observed, Drive, ModelKind, SimOptions, SimProgress};

/// Periods per timed run (the first is not counted in the cost per period).
const PERIODS: usize = 4;
/// Runs per model and size at most (two at least; more while they take under a second).
const MAX_RUNS: usize = 10;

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
    let all = [ModelKind::Reduced, ModelKind::Bilinear, ModelKind::Nonlinear];
    let named: Vec<ModelKind> = all.into_iter().filter(|k| std::env::args().any(|a| a == k.to_string())).collect();
    let selected = if named.is_empty() { all.to_vec() } else { named };
    println!("seconds per simulated period (200 implicit midpoint steps), triangular model, w = 8 rad/s");
    println!("per model: the mean cost of a period after the first, and the one-time setup (build and factor)");
    println!(
        "{:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "masses", "reduced", "(setup)", "bilinear", "(setup)", "nonlinear", "(setup)"
    );
    let mut rows: Vec<(f64, [f64; 6])> = Vec::new();
    // the work behind the times, which no other job on the machine changes
    let mut works: Vec<String> = Vec::new();
    for refine in [1, 2, 4, 8] {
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
        let mut work = String::new();
        let mut figures = [0.0; 6];
        for (k, kind) in all.into_iter().enumerate() {
            if !selected.contains(&kind) {
                figures[2 * k] = f64::NAN;
                figures[2 * k + 1] = f64::NAN;
                row.push_str(&format!(" {:>10} {:>10}", "-", "-"));
                continue;
            }
            // (setup, each period's seconds after the first, Newton iterations and refreshes) of one run
            let time = || {
                let opts = SimOptions { periods: PERIODS, ..SimOptions::default() };
                let start = Instant::now();
                let mut set_up = f64::NAN;
                let mut ends: Vec<f64> = Vec::with_capacity(PERIODS);
                let mut observe = |p: SimProgress| match p {
                    SimProgress::SetUp => set_up = start.elapsed().as_secs_f64(),
                    SimProgress::Period { .. } => ends.push(start.elapsed().as_secs_f64()),
                };
                let result = simulate_observed(kind, &bil, &drive, &opts, &mut observe).expect("simulates");
                let periods: Vec<f64> = ends.windows(2).map(|w| w[1] - w[0]).collect();
                (set_up, periods, result.newton_iterations, result.newton_refreshes)
            };
            // at least two runs, more while they take under a second in all (the small
            // lattices, where one interruption is a large part of a period)
            let (mut setup, mut per_period, spent) = (f64::INFINITY, f64::INFINITY, Instant::now());
            let (mut iterations, mut refreshes, mut runs) = (0, 0, 0);
            while runs < 2 || (runs < MAX_RUNS && spent.elapsed().as_secs_f64() < 1.0) {
                let (s, periods, it, re) = time();
                setup = setup.min(s);
                per_period = periods.into_iter().fold(per_period, f64::min);
                (iterations, refreshes) = (it, re);
                runs += 1;
            }
            figures[2 * k] = per_period;
            figures[2 * k + 1] = setup;
            row.push_str(&format!(" {:>10.4} {:>10.4}", per_period, setup));
            let steps = (PERIODS * opts_steps()) as f64;
            work.push_str(&format!(" {:>10.2} {:>10.1}", iterations as f64 / steps, steps / refreshes.max(1) as f64));
        }
        println!("{:>8}{row}", bil.n_masses());
        works.push(format!("{:>8}{work}", bil.n_masses()));
        rows.push((bil.n_masses() as f64, figures));
    }
    let n: Vec<f64> = rows.iter().map(|r| r.0).collect();
    let exponent = |k: usize| fitted_exponent(&n, &rows.iter().map(|r| r.1[k]).collect::<Vec<_>>());
    let nlogn: Vec<f64> = n.iter().map(|n| n * n.ln()).collect();
    println!(
        "{:>8} {:>10.2} {:>10.2} {:>10.2} {:>10.2} {:>10.2} {:>10.2}",
        "exponent",
        exponent(0),
        exponent(1),
        exponent(2),
        exponent(3),
        exponent(4),
        exponent(5)
    );
    println!("(n log n over the same range: exponent {:.2})", fitted_exponent(&n, &nlogn));
    println!("the work behind the times: Newton iterations a step, and steps per Newton matrix (refresh)");
    println!(
        "{:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "masses", "reduced", "(refresh)", "bilinear", "(refresh)", "nonlinear", "(refresh)"
    );
    for w in works {
        println!("{w}");
    }
}

/// Steps a period under the default options the bench runs.
fn opts_steps() -> usize {
    SimOptions::default().steps_per_period
}

/// The exponent p of the least-squares fit `t = a n^p` on log-log axes (NaN when a time is
/// not positive).
fn fitted_exponent(n: &[f64], t: &[f64]) -> f64 {
    if t.iter().any(|&t| t.is_nan() || t <= 0.0) {
        return f64::NAN;
    }
    let x: Vec<f64> = n.iter().map(|n| n.ln()).collect();
    let y: Vec<f64> = t.iter().map(|t| t.ln()).collect();
    let m = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / m, y.iter().sum::<f64>() / m);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}
