//! Benchmarks of the time simulation: cost of one simulated period (200 implicit
//! midpoint steps) and its growth when the lattice spacing is halved (n x 4).
//!
//! - The nonlinear model (6) on the paper's triangular two-wing lattice
//!   (docs/model.md#frames-body-and-lattice; span and root chord 0.2 m, free body) at
//!   d = 0.01 (400 masses) and d = 0.005 (1600); `WING_BENCH_REFINED=1` adds d = 0.0025
//!   (6400). Built by [`wing_testkit::lattice_geometry`], so the benchmark needs no compiler.
//! - The reduced (10) and bilinear (7) models, and the nonlinear model of the same geometry,
//!   for serialized `BilinearModel`s given as `WING_BENCH_MODEL=a.json,b.json` (e.g. the
//!   compiled triangular model at d = 0.01, 0.005, 0.0025).
//!
//! The input is a small travelling wave (linear regime), the same shape at every refinement.
//! Run: `cargo bench -p wing-runtime --bench simulate`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use num_complex::Complex64;
use std::hint::black_box;
use wing_runtime::bilinear::BilinearModel;
use wing_runtime::geometry::Geometry;
use wing_runtime::simulate::{simulate, simulate_nonlinear, Drive, ModelKind, SimOptions};
use wing_testkit::{lattice_geometry, LatticeSpec};

/// Torque amplitude of the drive, N m: small enough for the linear regime.
const TORQUE: f64 = 2e-5;
/// Chordwise wave number of the drive, rad/m (about two-thirds of a wave on the 0.2 m chord).
const WAVE_NUMBER: f64 = 20.0;
/// Drive frequency, rad/s.
const OMEGA: f64 = 4.0;
/// Implicit midpoint steps per period.
const STEPS_PER_PERIOD: usize = 200;
/// Record every this many steps.
const RECORD_EVERY: usize = 20;

fn wave(g: &Geometry) -> Vec<Complex64> {
    g.actuated_joints()
        .iter()
        .map(|&j| Complex64::from_polar(TORQUE, -WAVE_NUMBER * g.masses[g.joints[j].mass].position[1]))
        .collect()
}

fn one_period() -> SimOptions {
    SimOptions {
        periods: 1,
        steps_per_period: STEPS_PER_PERIOD,
        average_periods: 1,
        record_every: RECORD_EVERY,
        ..Default::default()
    }
}

fn bench_lattices(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulate_period_nonlinear_lattice");
    group.sample_size(10);
    let mut spacings = vec![0.01, 0.005];
    if std::env::var("WING_BENCH_REFINED").is_ok() {
        spacings.push(0.0025);
    }
    for d in spacings {
        let g = lattice_geometry(&LatticeSpec::paper_triangle(d));
        let drive = Drive::new(OMEGA, wave(&g), 1.0);
        group.bench_with_input(BenchmarkId::from_parameter(g.n_masses()), &g, |b, g| {
            b.iter(|| black_box(simulate_nonlinear(g, &drive, &one_period()).expect("simulates")))
        });
    }
    group.finish();
}

fn bench_models(c: &mut Criterion) {
    let Ok(list) = std::env::var("WING_BENCH_MODEL") else { return };
    let mut group = c.benchmark_group("simulate_period_models");
    group.sample_size(10);
    for path in list.split(',').filter(|p| !p.is_empty()) {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let model: BilinearModel = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
        let drive = Drive::new(OMEGA, wave(&model.parts.geometry), 1.0);
        for kind in [ModelKind::Reduced, ModelKind::Bilinear, ModelKind::Nonlinear] {
            let id = BenchmarkId::new(kind.to_string(), model.n_masses());
            group.bench_with_input(id, &model, |b, m| {
                b.iter(|| black_box(simulate(kind, m, &drive, &one_period()).expect("simulates")))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_lattices, bench_models);
criterion_main!(benches);
