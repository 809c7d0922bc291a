//! Benchmarks of the gait solvers (docs/model.md#the-optimal-gait-theorem-1): one Theorem-1
//! evaluation against the dense factorizations it needs (a complex LU of `A(w)` with `l`
//! right-hand sides and one `l x l` Hermitian eigendecomposition), measured side by side,
//! and the full search over [0.2, 50].
//!
//! Models: by default a model on the paper's triangular two-wing lattice
//! (docs/model.md#frames-body-and-lattice; d = 0.01 m, 2 x 200 masses, free body:
//! n_theta = 403, l = 400) with the sparsity pattern of the real one (local stencils, dense
//! orientation rows, the centre-of-mass coupling in the cores) and random valid
//! coefficients ([`wing_testkit::local_model`]), so that the benchmark needs no compiler.
//! `WING_BENCH_MODEL=a.json,b.json` benchmarks serialized `BilinearModel`s instead (e.g. the
//! compiled paper models). `WING_BENCH_REFINED=1` adds the lattice refined to d = 0.005
//! (4x the masses, n_theta = 1603), whose dense baseline takes seconds per sample.
//!
//! Run: `cargo bench -p wing-runtime --bench gait`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use faer::linalg::solvers::Solve;
use faer::Side;
use std::hint::black_box;
use wing_runtime::bilinear::BilinearModel;
use wing_runtime::gait::linalg::hermitian_part;
use wing_runtime::gait::search::gammas_at;
use wing_runtime::gait::{search_curve, solve_at, Branch, Cost, GaitSystem, Method, SearchOptions};
use wing_testkit::{lattice_geometry, local_model, LatticeSpec};

/// The paper's lattice spacing, m.
const SPACING: f64 = 0.01;
/// The refined spacing of `WING_BENCH_REFINED=1` (4x the masses), m.
const REFINED_SPACING: f64 = 0.005;
/// Frequency of the single-point benchmarks, rad/s.
const OMEGA: f64 = 4.0;
/// Frequency range of the search benchmark, rad/s.
const SEARCH_RANGE: (f64, f64) = (0.2, 50.0);
/// Above this many coordinates the dense baseline takes seconds: shorten its measurement.
const LARGE_MODEL: usize = 1000;

/// The random model on the paper's triangular lattice at spacing `d`.
fn lattice_model(d: f64) -> BilinearModel {
    local_model(lattice_geometry(&LatticeSpec::paper_triangle(d))).expect("the paper lattice is free and mirrored")
}

fn models() -> Vec<(String, BilinearModel)> {
    if let Ok(list) = std::env::var("WING_BENCH_MODEL") {
        return list
            .split(',')
            .map(|path| {
                let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("reading {path}: {e}"));
                let m: BilinearModel = serde_json::from_str(&text).unwrap_or_else(|e| panic!("parsing {path}: {e}"));
                (format!("{}-{}", m.parts.name, m.n_theta()), m)
            })
            .collect();
    }
    let mut out = vec![(format!("lattice-d{SPACING}"), lattice_model(SPACING))];
    if std::env::var("WING_BENCH_REFINED").is_ok() {
        out.push((format!("lattice-d{REFINED_SPACING}"), lattice_model(REFINED_SPACING)));
    }
    out
}

fn bench_evaluation(c: &mut Criterion) {
    let w = OMEGA;
    for (name, model) in models() {
        let sys = GaitSystem::new(&model).expect("gait system");
        let dense_sys = sys.clone().dense_only().expect("paper model");
        let n = sys.n_theta;
        let l = sys.n_inputs;
        let big = n > LARGE_MODEL;
        let mut group = c.benchmark_group(format!("theorem1/{name}"));
        group.sample_size(10);
        if big {
            group.measurement_time(std::time::Duration::from_secs(1));
        }
        // the dense reference: complex LU of A(w) with l right-hand sides, and one l x l
        // Hermitian eigendecomposition (of Y(w), formed outside the timing)
        let b = sys.b_complex().expect("paper model");
        let a = sys.dynamic_matrix(w).expect("paper model");
        let p = a.partial_piv_lu().solve(&b);
        let y = hermitian_part(&(p.adjoint() * (sys.thrust_matrix(w).expect("paper model") * &p)));
        group.bench_function(BenchmarkId::new("baseline_lu_solve", n), |bench| {
            bench.iter(|| {
                let lu = black_box(&a).partial_piv_lu();
                black_box(lu.solve(&b))
            })
        });
        group.bench_function(BenchmarkId::new("baseline_hermitian_eigen", l), |bench| {
            bench.iter(|| black_box(black_box(&y).self_adjoint_eigen(Side::Lower).expect("eigen")))
        });
        let effort = Cost::effort();
        group.bench_function(BenchmarkId::new("dense_lu_dense_eigen", n), |bench| {
            bench.iter(|| black_box(solve_at(&dense_sys, w, &effort, Branch::Full, Method::Dense).expect("solves")))
        });
        group.bench_function(BenchmarkId::new("dense_lu_lanczos", n), |bench| {
            bench.iter(|| black_box(solve_at(&dense_sys, w, &effort, Branch::Full, Method::Lanczos).expect("solves")))
        });
        group.bench_function(BenchmarkId::new("sparse_lanczos", n), |bench| {
            bench.iter(|| black_box(solve_at(&sys, w, &effort, Branch::Full, Method::Lanczos).expect("solves")))
        });
        if sys.symmetry.is_some() {
            // what one grid point of the search costs: one factorization, both branches
            group.bench_function(BenchmarkId::new("sparse_lanczos_both_branches", n), |bench| {
                let br = [Branch::Symmetric, Branch::Antisymmetric];
                bench.iter(|| black_box(gammas_at(&sys, w, &effort, &br, Method::Auto).expect("solves")))
            });
        }
        group.finish();
    }
}

fn bench_search(c: &mut Criterion) {
    for (name, model) in models() {
        let sys = GaitSystem::new(&model).expect("gait system");
        let mut group = c.benchmark_group(format!("search/{name}"));
        group.sample_size(10);
        let opts = SearchOptions::new(&sys, SEARCH_RANGE.0, SEARCH_RANGE.1);
        group.bench_function(BenchmarkId::new("effort_0.2_50", sys.n_theta), |bench| {
            bench.iter(|| black_box(search_curve(&sys, &opts, None).expect("search")))
        });
        group.finish();
    }
}

criterion_group!(benches, bench_evaluation, bench_search);
criterion_main!(benches);
