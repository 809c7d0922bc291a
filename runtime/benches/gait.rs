//! Benchmarks of the gait solvers (issue 5): one Theorem-1 evaluation against the dense
//! factorizations it needs (a complex LU of `A(w)` with `l` right-hand sides and one `l x l`
//! Hermitian eigendecomposition), measured side by side, and the full search over [0.2, 50].
//!
//! Models: by default a model on the triangular two-wing lattice of MODEL.md section 1
//! (d = 0.01 m, 2 x 200 masses, free body: n_theta = 403, l = 400) with the sparsity pattern of
//! the real one (local stencils, dense orientation rows, the centre-of-mass coupling in the
//! cores) and random valid coefficients, so that the benchmark needs only this crate.
//! `WING_BENCH_MODEL=a.json,b.json` benchmarks serialized `BilinearModel`s instead (e.g. the
//! compiled paper models). `WING_BENCH_REFINED=1` adds the lattice refined to d = 0.005
//! (4x the masses, n_theta = 1603), whose dense baseline takes seconds per sample.
//!
//! Run: `cargo bench -p wing-runtime --bench gait`.

// the lattice builders index several parallel tables by mass number
#![allow(clippy::needless_range_loop)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use faer::linalg::solvers::Solve;
use faer::Side;
use std::hint::black_box;
use wing_runtime::bilinear::{BilinearModel, BilinearParts};
use wing_runtime::gait::linalg::hermitian_part;
use wing_runtime::gait::search::gammas_at;
use wing_runtime::gait::{search_curve, solve_at, Branch, Cost, GaitSystem, Method, SearchOptions};
use wing_runtime::geometry::{BodyInfo, Geometry, JointInfo, JointKind, MassInfo, WingInfo};
use wing_runtime::sparse::{ComMatrix, ComRows, Csc};

/// Deterministic numbers in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The triangular two-wing lattice of MODEL.md section 1 at spacing `d` (span and root chord 0.2 m).
fn triangular_geometry(d: f64) -> Geometry {
    let (l_w, l_b, w_b) = (0.2, 0.2, 0.06);
    let tol = 1e-9 * d;
    let inside = |sp: f64, y: f64| sp <= l_w + tol && y.abs() <= 0.5 * l_b * (1.0 - sp / l_w) + tol;
    let n_rows = (l_b / d).round() as usize;
    let mut wings = Vec::new();
    let mut masses: Vec<MassInfo> = Vec::new();
    let mut joints = Vec::new();
    for (w, side) in [(0usize, 1.0f64), (1, -1.0)] {
        let first = masses.len();
        let mut index = std::collections::HashMap::new();
        for k in 0..n_rows {
            let y = -0.5 * l_b + (k as f64 + 0.5) * d;
            let mut i = 1;
            while inside(i as f64 * d, y) {
                index.insert((k, i), masses.len());
                masses.push(MassInfo {
                    wing: w,
                    row: k,
                    span_index: i,
                    position: [side * (w_b / 2.0 + i as f64 * d), y, 0.0],
                    root_point: [side * w_b / 2.0, y, 0.0],
                    mass: 1000.0 * d * d * 0.01,
                    c_n: 1.5 * 1000.0 * 0.1 * d * d,
                    c_t: 1.35 * d * (1000.0 * 1e-3 * d * 0.1f64).sqrt(),
                    span_in: None,
                    span_out: None,
                    chord_prev: None,
                    chord_next: None,
                });
                i += 1;
            }
        }
        for m in first..masses.len() {
            let (k, i) = (masses[m].row, masses[m].span_index);
            masses[m].span_in = index.get(&(k, i.wrapping_sub(1))).copied();
            masses[m].span_out = index.get(&(k, i + 1)).copied();
            masses[m].chord_prev = index.get(&(k.wrapping_sub(1), i)).copied();
            masses[m].chord_next = index.get(&(k + 1, i)).copied();
        }
        let k_j = 0.0057;
        for k in 0..n_rows {
            let Some(&m1) = index.get(&(k, 1)) else { continue };
            joints.push(JointInfo {
                kind: JointKind::Root,
                wing: w,
                mass: m1,
                stencil: vec![(m1, 1.0 / d)],
                stiffness: k_j,
                actuated: true,
            });
            let mut i = 1;
            while let Some(&mi) = index.get(&(k, i)) {
                if let Some(&mo) = index.get(&(k, i + 1)) {
                    let mut st = Vec::new();
                    if let Some(&mp) = index.get(&(k, i - 1)) {
                        st.push((mp, 1.0 / d));
                    }
                    st.push((mi, -2.0 / d));
                    st.push((mo, 1.0 / d));
                    joints.push(JointInfo {
                        kind: JointKind::Span,
                        wing: w,
                        mass: mi,
                        stencil: st,
                        stiffness: k_j,
                        actuated: true,
                    });
                }
                i += 1;
            }
        }
        for m in first..masses.len() {
            if let (Some(a), Some(b)) = (masses[m].chord_prev, masses[m].chord_next) {
                joints.push(JointInfo {
                    kind: JointKind::Chord,
                    wing: w,
                    mass: m,
                    stencil: vec![(a, 1.0 / d), (m, -2.0 / d), (b, 1.0 / d)],
                    stiffness: k_j,
                    actuated: false,
                });
            }
        }
        wings.push(WingInfo {
            name: if w == 0 { "right".into() } else { "left".into() },
            side,
            spacing: d,
            first_mass: first,
            n_masses: masses.len() - first,
            planform: vec![[0.0, -0.5 * l_b], [0.0, 0.5 * l_b], [l_w, 0.0]],
            mirror_of: if w == 1 { Some("right".into()) } else { None },
        });
    }
    let m_b = 1000.0 * w_b * l_b * w_b;
    Geometry {
        wings,
        masses,
        joints,
        body: BodyInfo {
            size: [w_b, l_b, w_b],
            mass: m_b,
            inertia: [
                m_b * (l_b * l_b + w_b * w_b) / 12.0,
                m_b * (2.0 * w_b * w_b) / 12.0,
                m_b * (w_b * w_b + l_b * l_b) / 12.0,
            ],
            drag: [0.0, 0.03 * 1000.0 * 0.4 * 0.012 / 2.0, 0.0],
        },
        rotation_free: true,
        free_axes: [true, true, true],
    }
}

/// A model on `geometry` with the real model's pattern: per-mass local couplings (the
/// stencil neighbourhood), dense orientation rows/columns, centre-of-mass terms in the cores;
/// mirror-symmetric coefficients. J0 is SPD, K = T^T diag(k) T, D PSD, Q_y symmetric.
fn lattice_model(geometry: Geometry) -> BilinearModel {
    let g = geometry;
    let n = g.n_masses();
    let nt = n + 3;
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mirror = g.mirror_map().expect("mirror pair");
    // neighbourhood: the masses within two lattice steps
    let d = g.wings[0].spacing;
    let near = |a: usize, b: usize| {
        let (pa, pb) = (g.masses[a].position, g.masses[b].position);
        g.masses[a].wing == g.masses[b].wing && (pa[0] - pb[0]).abs() <= 2.01 * d && (pa[1] - pb[1]).abs() <= 2.01 * d
    };
    // right-wing pairs a <= b within the neighbourhood (the left wing follows by mirroring)
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    for a in 0..n {
        for b in a..n {
            if g.masses[a].wing == 0 && near(a, b) {
                pairs.push((a, b));
            }
        }
    }
    // the sign of an angle under the mirror: yaw, roll -> -1, pitch -> +1
    let ang_sign = [-1.0, -1.0, 1.0];
    let mut j0 = Vec::new();
    let mut dd = Vec::new();
    let mut lam = Vec::new();
    let mut q = Vec::new();
    let sym_push = |t: &mut Vec<(usize, usize, f64)>, a: usize, b: usize, v: f64, symmetric: bool| {
        // (a, b) on the right wing and its mirror image
        let (ma, mb) = (mirror[a], mirror[b]);
        t.push((a, b, v));
        t.push((ma, mb, v));
        if symmetric && a != b {
            t.push((b, a, v));
            t.push((mb, ma, v));
        }
    };
    for &(a, b) in &pairs {
        let m = g.masses[a].mass;
        let c = g.masses[a].c_n;
        if a == b {
            sym_push(&mut j0, a, a, m * (1.0 + 0.1 * rng.next()), true);
            sym_push(&mut dd, a, a, c * (1.0 + 0.2 * rng.next()), true);
        } else {
            sym_push(&mut dd, a, b, -0.02 * c * rng.next(), true);
        }
        sym_push(&mut lam, a, b, c * (rng.next() - 0.5), false);
        sym_push(&mut lam, b, a, c * (rng.next() - 0.5), false);
        sym_push(&mut q, a, b, 0.05 * c * (rng.next() - 0.5), true);
    }
    // orientation rows and columns: every mass couples to yaw, roll, pitch
    for a in 0..n {
        if g.masses[a].wing != 0 {
            continue;
        }
        let p = g.masses[a].position;
        let m = g.masses[a].mass;
        let c = g.masses[a].c_n;
        for (k, s) in ang_sign.iter().enumerate() {
            let lever = [p[1], p[0], p[0]][k];
            let row = n + k;
            for (t, v) in [(&mut j0, m * lever * 0.3), (&mut dd, c * lever * 0.3), (&mut q, 0.01 * c * lever)] {
                t.push((a, row, v));
                t.push((row, a, v));
                t.push((mirror[a], row, s * v));
                t.push((row, mirror[a], s * v));
            }
            let v1 = c * lever * (rng.next() - 0.5);
            let v2 = c * lever * (rng.next() - 0.5);
            lam.push((a, row, v1));
            lam.push((row, a, v2));
            lam.push((mirror[a], row, s * v1));
            lam.push((row, mirror[a], s * v2));
        }
    }
    let sum_m: f64 = g.masses.iter().map(|m| m.mass).sum();
    let r2: f64 = g.masses.iter().map(|m| m.mass * (m.position[0].powi(2) + m.position[1].powi(2))).sum();
    let c_r2: f64 = g.masses.iter().map(|m| m.c_n * (m.position[0].powi(2) + m.position[1].powi(2))).sum();
    for k in 0..3 {
        j0.push((n + k, n + k, g.body.inertia[k] + 2.0 * r2));
        dd.push((n + k, n + k, 2.0 * c_r2 + 0.01 * r2 / sum_m));
    }
    // centre-of-mass coupling in the cores: c mu mu^T for J0 and D (keeps them PSD), mu a^T for Lambda
    let m_t = g.total_mass();
    j0.push((nt, nt, 0.1 * m_t));
    dd.push((nt, nt, 0.1 * g.masses[0].c_n * n as f64));
    for a in 0..n {
        let v = 0.1 * g.masses[a].c_n * (g.masses[a].position[1] / 0.1);
        lam.push((a, nt, v));
        lam.push((nt, a, -v));
    }
    let mut kt = Vec::new();
    for j in &g.joints {
        for &(a, ca) in &j.stencil {
            for &(b, cb) in &j.stencil {
                kt.push((a, b, j.stiffness * ca * cb));
            }
        }
    }
    let actuated = g.actuated_joints();
    let mut bt = Vec::new();
    for (c, &j) in actuated.iter().enumerate() {
        for &(m, v) in &g.joints[j].stencil {
            bt.push((m, c, v));
        }
    }
    let mut mu = vec![0.0; nt];
    for i in 0..n {
        mu[i] = g.masses[i].mass / m_t;
    }
    let core = |t: &[(usize, usize, f64)]| ComMatrix { core: Csc::from_triplets(nt + 1, nt + 1, t) };
    let q2: Vec<_> = q.iter().map(|&(a, b, v)| (a, b, 2.0 * v)).collect();
    let nr = 3;
    let parts = BilinearParts {
        name: "triangular-lattice".into(),
        mu,
        m_t,
        v_y: 0.4,
        j0: core(&j0),
        k: core(&kt),
        d: core(&dd),
        b: Csc::from_triplets(nt, actuated.len(), &bt),
        l0: ComRows { core: Csc::zeros(nt + 1, nr) },
        l1: vec![core(&[]), core(&lam), core(&[])],
        r0: {
            let mut r = vec![0.0; nr * nr];
            r[4] = 0.24;
            r
        },
        r_grad: vec![vec![0.0; nt]; nr * nr],
        r_hess: (0..nr * nr).map(|i| if i == 4 { core(&q2) } else { core(&[]) }).collect(),
        geometry: g,
    };
    BilinearModel::new(parts).expect("y is free")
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
    let mut out = vec![("lattice-d0.01".to_string(), lattice_model(triangular_geometry(0.01)))];
    if std::env::var("WING_BENCH_REFINED").is_ok() {
        out.push(("lattice-d0.005".to_string(), lattice_model(triangular_geometry(0.005))));
    }
    out
}

fn bench_evaluation(c: &mut Criterion) {
    let w = 4.0;
    for (name, model) in models() {
        let sys = GaitSystem::new(&model).expect("gait system");
        let dense_sys = sys.clone().dense_only();
        let n = sys.n_theta;
        let l = sys.n_inputs;
        let big = n > 1000;
        let mut group = c.benchmark_group(format!("theorem1/{name}"));
        group.sample_size(10);
        if big {
            group.measurement_time(std::time::Duration::from_secs(1));
        }
        // the dense reference: complex LU of A(w) with l right-hand sides, and one l x l
        // Hermitian eigendecomposition (of Y(w), formed outside the timing)
        let b = sys.b_complex();
        let a = sys.dynamic_matrix(w);
        let p = a.partial_piv_lu().solve(&b);
        let y = hermitian_part(&(p.adjoint() * (sys.thrust_matrix(w) * &p)));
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
        let opts = SearchOptions::new(&sys, 0.2, 50.0);
        group.bench_function(BenchmarkId::new("effort_0.2_50", sys.n_theta), |bench| {
            bench.iter(|| black_box(search_curve(&sys, &opts, None).expect("search")))
        });
        group.finish();
    }
}

criterion_group!(benches, bench_evaluation, bench_search);
criterion_main!(benches);
