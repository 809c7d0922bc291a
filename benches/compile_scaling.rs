//! Text-to-bilinear-model time and peak memory for the triangular model refined
//! from d = 0.01 m down to about 10^5 masses: the compiler must stay linear in the masses.
//!
//! Run with `cargo bench --bench compile_scaling`. Each size runs in a fresh child
//! process so that its peak resident memory (VmHWM) is its own.

use std::process::Command;
use std::time::Instant;

const SOURCE: &str = include_str!("../models/triangular.wing");
const REFINEMENTS: [u32; 6] = [1, 2, 4, 8, 12, 16];

fn refined_source(refine: u32) -> String {
    let d = 0.01 / refine as f64;
    let mut out = String::new();
    for line in SOURCE.lines() {
        if line.trim_start().starts_with("param d ") {
            out.push_str(&format!("param d = {d:e} [m]\n"));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn child(refine: u32) {
    let text = refined_source(refine);
    let start = Instant::now();
    let model = wing_dsl::compile_source("triangular.wing", &text).expect("the refined model parses");
    let parsed = start.elapsed();
    let sym = wing_compiler::compile(&model).expect("the refined model compiles");
    let derived = start.elapsed();
    let bil = sym.evaluate(&sym.default_params()).expect("evaluates");
    let total = start.elapsed();
    println!(
        "{:>8} {:>10.4} {:>10.4} {:>10.4} {:>10} {:>10.1} {:>9.1}",
        bil.n_masses(),
        parsed.as_secs_f64(),
        derived.as_secs_f64(),
        total.as_secs_f64(),
        bil.stored_entries(),
        bil.stored_entries() as f64 / bil.n_masses() as f64,
        peak_rss_kib().map_or(f64::NAN, |k| k as f64 / 1024.0)
    );
}

fn main() {
    if let Ok(r) = std::env::var("WING_BENCH_REFINE") {
        child(r.parse().expect("a refinement factor"));
        return;
    }
    println!("text -> bilinear model, triangular model refined (one child process per size)");
    println!(
        "{:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>9}",
        "masses", "parse [s]", "derive [s]", "total [s]", "entries", "per mass", "peak MiB"
    );
    let exe = std::env::current_exe().expect("own path");
    for r in REFINEMENTS {
        let status = Command::new(&exe).env("WING_BENCH_REFINE", r.to_string()).status().expect("child runs");
        assert!(status.success(), "refinement {r} failed");
    }
}
