//! The symbolic bilinear model against finite differences of the independent
//! numeric nonlinear model (`wing_runtime::nonlinear`), docs/model.md#the-bilinear-model.

// index loops read like the formulas here
#![allow(clippy::needless_range_loop)]

use wing_model::BilinearModel;
use wing_runtime::nonlinear::NonlinearModel;
use wing_testkit::checked::{model, ModelSpec};

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Asserts `a == b` to `tol` relative to the larger magnitude of the two (and `floor`).
fn assert_close(name: &str, a: &[f64], b: &[f64], tol: f64, floor: f64) {
    assert_eq!(a.len(), b.len(), "{name}: sizes differ");
    let scale = max_abs(a).max(max_abs(b)).max(floor);
    let err = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(err <= tol * scale, "{name}: max error {err:e} vs scale {scale:e}");
}

struct Check {
    bil: BilinearModel,
    nl: NonlinearModel,
}

fn setup(m: &wing_dsl::Model) -> Check {
    let bil = wing_compiler::build_bilinear(m).expect("compiles");
    let nl = NonlinearModel::new(&bil.parts.geometry);
    Check { bil, nl }
}

fn theta_block(full: &[f64], nq: usize, nt: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(nt * nt);
    for r in 0..nt {
        out.extend_from_slice(&full[r * nq..r * nq + nt]);
    }
    out
}

/// Step for central differences: theta entries vary on the scale of the spacing.
const H: f64 = 1e-6;

fn check_all(spec: &ModelSpec) {
    check_model(&model(spec), spec.spacing);
    check_block_diagonal_inertia(&model(spec));
}

/// The bilinear and reduced models take the mass matrix at rest to be `diag(J0, m_t I)`:
/// the compiler's own theta-r block must vanish and its r-r block be `m_t I`.
fn check_block_diagonal_inertia(m: &wing_dsl::Model) {
    let sym = wing_compiler::compile(m).expect("compiles");
    let params = sym.default_params();
    let bil = sym.evaluate(&params).expect("evaluates");
    let j_scale = max_abs(&bil.dense(&bil.parts.j0));
    let m_t = bil.parts.m_t;
    // the block is stored as a core over (theta, zeta), zeta = mu^T theta: expand it
    let (core, mu, nt) = (&sym.kinetic_cross, &bil.parts.mu, bil.n_theta());
    let values = sym.evaluate_exprs(&core.values, &params);
    let mut cross = vec![0.0; nt * core.ncols];
    for c in 0..core.ncols {
        for e in core.col_ptr[c]..core.col_ptr[c + 1] {
            match core.row_idx[e] {
                r if r < nt => cross[r * core.ncols + c] += values[e],
                _ => (0..nt).for_each(|a| cross[a * core.ncols + c] += mu[a] * values[e]),
            }
        }
    }
    // its entries are m_i - mu_i m_t: zero to rounding of the masses
    assert!(cross.iter().all(|v| v.abs() <= 1e-12 * j_scale.max(m_t)), "theta-r block of M(0): {cross:?}");
    let rr = sym.evaluate_exprs(&sym.kinetic_rr, &params);
    let n_r = (rr.len() as f64).sqrt() as usize;
    assert_eq!(n_r * n_r, rr.len());
    for a in 0..n_r {
        for b in 0..n_r {
            let want = if a == b { m_t } else { 0.0 };
            assert!((rr[a * n_r + b] - want).abs() <= 1e-12 * m_t, "r-r block of M(0) at ({a}, {b}): {rr:?}");
        }
    }
}

/// Every derived matrix of `m` (lattice spacing `spacing`) against the oracle.
fn check_model(m: &wing_dsl::Model, spacing: f64) {
    let Check { bil, nl } = setup(m);
    let p = &bil.parts;
    let nt = bil.n_theta();
    let nr = nl.n_r();
    let nq = nt + nr;
    let zero = vec![0.0; nt];
    // J0 and D
    let m0 = nl.inertia(&zero);
    assert_close("J0", &bil.dense(&p.j0), &theta_block(&m0, nq, nt), 1e-10, 0.0);
    let r0 = nl.damping(&zero);
    assert_close("D", &bil.dense(&p.d), &theta_block(&r0, nq, nt), 1e-10, 0.0);
    // K and B exactly
    assert_close("K", &bil.dense(&p.k), &nl.stiffness(), 1e-12, 0.0);
    assert_close("B", &p.b.to_dense(), &nl.input_matrix(), 1e-12, 0.0);
    // L(0) and R_rr(0)
    // entries that vanish by symmetry are compared against the scale of D
    let d_floor = max_abs(&bil.dense(&p.d));
    assert_close("L0", &p.l0.to_dense(&p.mu), &nl.damping_theta_r(&zero), 1e-10, d_floor);
    assert_close("R_rr(0)", &p.r0, &nl.damping_rr(&zero), 1e-10, d_floor);
    // L1 (Lambda for the y axis) and the gradient of R_rr: central differences
    let mut l1_fd = vec![vec![0.0; nt * nt]; nr];
    let mut grad_fd = vec![vec![0.0; nt]; nr * nr];
    let mut th = zero.clone();
    let rr0 = nl.damping_rr(&zero);
    let mut rr_plus = Vec::new();
    let mut rr_minus = Vec::new();
    for b in 0..nt {
        th[b] = H;
        let lp = nl.damping_theta_r(&th);
        rr_plus.push(nl.damping_rr(&th));
        th[b] = -H;
        let lm = nl.damping_theta_r(&th);
        rr_minus.push(nl.damping_rr(&th));
        th[b] = 0.0;
        for c in 0..nr {
            for a in 0..nt {
                l1_fd[c][a * nt + b] = (lp[a * nr + c] - lm[a * nr + c]) / (2.0 * H);
            }
        }
        for pq in 0..nr * nr {
            grad_fd[pq][b] = (rr_plus[b][pq] - rr_minus[b][pq]) / (2.0 * H);
        }
    }
    for c in 0..nr {
        let scale = max_abs(&bil.dense(&p.d)) / spacing;
        assert_close(&format!("L1[{c}]"), &bil.dense(&p.l1[c]), &l1_fd[c], 1e-6, scale);
    }
    let d_scale = max_abs(&bil.dense(&p.d));
    for pq in 0..nr * nr {
        assert_close(&format!("grad R_rr[{pq}]"), &p.r_grad[pq], &grad_fd[pq], 1e-6, d_scale / spacing);
    }
    // Hessian of R_rr: fourth-order differences (step 1e-5; Richardson on the mixed ones)
    let hh = 4e-5;
    let rr_at = |pairs: &[(usize, f64)]| {
        let mut t = zero.clone();
        for &(k, v) in pairs {
            t[k] += v;
        }
        nl.damping_rr(&t)
    };
    let sample: Vec<(usize, usize)> =
        (0..nt).flat_map(|a| (a + 1..nt).map(move |b| (a, b))).step_by(7).take(60).collect();
    let diag_fd: Vec<Vec<f64>> = (0..nt)
        .map(|a| {
            let (p1, m1) = (rr_at(&[(a, hh)]), rr_at(&[(a, -hh)]));
            let (p2, m2) = (rr_at(&[(a, 2.0 * hh)]), rr_at(&[(a, -2.0 * hh)]));
            (0..nr * nr)
                .map(|k| (-p2[k] + 16.0 * p1[k] - 30.0 * rr0[k] + 16.0 * m1[k] - m2[k]) / (12.0 * hh * hh))
                .collect()
        })
        .collect();
    let mixed = |a: usize, b: usize, h: f64| -> Vec<f64> {
        let pp = rr_at(&[(a, h), (b, h)]);
        let pm = rr_at(&[(a, h), (b, -h)]);
        let mp = rr_at(&[(a, -h), (b, h)]);
        let mm = rr_at(&[(a, -h), (b, -h)]);
        (0..nr * nr).map(|k| (pp[k] - pm[k] - mp[k] + mm[k]) / (4.0 * h * h)).collect()
    };
    let mixed_fd: Vec<Vec<f64>> = sample
        .iter()
        .map(|&(a, b)| {
            let (d1, d2) = (mixed(a, b, hh), mixed(a, b, 2.0 * hh));
            d1.iter().zip(&d2).map(|(x, y)| (4.0 * x - y) / 3.0).collect()
        })
        .collect();
    for pq in 0..nr * nr {
        let sym = bil.dense(&p.r_hess[pq]);
        let scale = d_scale / (spacing * spacing);
        let diag_sym: Vec<f64> = (0..nt).map(|a| sym[a * nt + a]).collect();
        let diag_num: Vec<f64> = (0..nt).map(|a| diag_fd[a][pq]).collect();
        assert_close(&format!("diag hess R_rr[{pq}]"), &diag_sym, &diag_num, 1e-6, scale);
        let s_vals: Vec<f64> = sample.iter().map(|&(a, b)| sym[a * nt + b]).collect();
        let f_vals: Vec<f64> = mixed_fd.iter().map(|v| v[pq]).collect();
        assert_close(&format!("offdiag hess R_rr[{pq}]"), &s_vals, &f_vals, 1e-6, scale);
    }
    // structure: symmetric matrices, kinetic block diagonal, m_t on r_t
    for (name, m) in [("J0", &p.j0), ("D", &p.d), ("K", &p.k), ("Q_y", &bil.q_y)] {
        let dm = bil.dense(m);
        let t: Vec<f64> = (0..nt * nt).map(|k| dm[(k % nt) * nt + k / nt]).collect();
        assert_close(&format!("{name} symmetric"), &dm, &t, 1e-13, 0.0);
    }
}

#[test]
fn triangular_two_wings_free_body_matches_oracle() {
    check_all(&ModelSpec::triangular(0.05));
}

#[test]
fn paper_model_files_match_oracle() {
    for name in ["high_aspect_single", "low_aspect_single", "high_aspect_pair", "low_aspect_pair", "triangular"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models").join(format!("{name}.wing"));
        let m = wing_dsl::compile_file(&path).expect("the paper model parses");
        check_model(&m, m.wings[0].spacing);
    }
}

#[test]
fn single_wing_y_only_matches_oracle() {
    let mut s = ModelSpec::rectangle(5, 6);
    s.two_wings = false;
    s.rotation_free = false;
    s.free_axes = [false, true, false];
    check_all(&s);
}

#[test]
fn small_rectangle_pair_all_free_matches_oracle() {
    check_all(&ModelSpec::rectangle(3, 4));
}

#[test]
fn mixed_axes_rotation_fixed_matches_oracle() {
    let mut s = ModelSpec::rectangle(4, 3);
    s.rotation_free = false;
    s.free_axes = [true, true, false];
    s.body_drag = [0.3, 0.2, 0.1];
    check_all(&s);
}

#[test]
fn rotation_free_some_axes_fixed_matches_oracle() {
    let mut s = ModelSpec::rectangle(3, 3);
    s.free_axes = [false, true, true];
    s.body_drag = [0.3, 0.2, 0.1];
    s.two_wings = false;
    check_all(&s);
}

mod random_models {
    use super::*;
    use proptest::prelude::*;

    fn spec_strategy() -> impl Strategy<Value = ModelSpec> {
        (
            (2usize..5, 2usize..5, 0usize..3),
            (any::<bool>(), any::<bool>(), any::<[bool; 3]>()),
            (0.05f64..1.0, 0.01f64..0.5, 0.5f64..2.0, 0.0f64..0.2),
            (0.0f64..0.5, 0.0f64..0.5, 0.0f64..0.5),
        )
            .prop_filter("the forward axis must be free", |(_, (_, _, axes), _, _)| axes[1])
            .prop_map(|((ns, nc, shape), (two, rot, axes), (c_n, c_t, mass_scale, k), drag)| {
                let d = 0.01;
                let (span, chord) = (ns as f64 * d, nc as f64 * d);
                let mut s = ModelSpec::rectangle(ns, nc);
                s.planform = match shape {
                    0 => s.planform,
                    // a triangle with its apex at the tip
                    1 => vec![[0.0, -chord / 2.0], [0.0, chord / 2.0], [span + 0.3 * d, 0.1 * d]],
                    // a tapered, swept trapezoid (tapering inward keeps every row connected to the root)
                    _ => vec![[0.0, -chord / 2.0], [span, -chord / 2.0 + 0.6 * d], [span, 0.2 * d], [0.0, chord / 2.0]],
                };
                s.two_wings = two;
                s.rotation_free = rot;
                s.free_axes = axes;
                s.c_n = c_n;
                s.c_t = c_t;
                s.mass *= mass_scale;
                s.k_span = k;
                s.k_chord = 0.5 * k;
                s.body_drag = [drag.0, drag.1, drag.2];
                s
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 24, failure_persistence: None, ..ProptestConfig::default() })]
        #[test]
        fn random_models_match_oracle(spec in spec_strategy()) {
            check_all(&spec);
        }
    }

    use wing_dsl::model::{CmpOp, Coord, ParamExpr, Quantity, Select};

    /// `q * (1 + a * c / L)` with `L = 0.1 m`: a linear law in one coordinate.
    fn linear(q: &Quantity, a: f64, c: Coord) -> Quantity {
        let law = ParamExpr::Add(
            Box::new(ParamExpr::Num(1.0)),
            Box::new(ParamExpr::Mul(Box::new(ParamExpr::Num(a / 0.1)), Box::new(ParamExpr::Coord(c)))),
        );
        Quantity { value: f64::NAN, expr: ParamExpr::Mul(Box::new(q.expr.clone()), Box::new(law)) }
    }

    /// Random laws over the planform for every property of every wing (the mirror gets the same laws).
    fn with_fields(spec: &ModelSpec, f: [f64; 6]) -> wing_dsl::Model {
        let mut m = model(spec);
        for w in &mut m.wings {
            w.point_mass = linear(&w.point_mass, f[0], Coord::Span);
            w.drag_normal = linear(&w.drag_normal, f[1], Coord::Radius);
            let step = Select {
                op: CmpOp::Lt,
                lhs: ParamExpr::Coord(Coord::Span),
                rhs: ParamExpr::Num(0.02),
                then: w.drag_tangential.expr.clone(),
                other: ParamExpr::Mul(Box::new(ParamExpr::Num(1.0 + f[2])), Box::new(w.drag_tangential.expr.clone())),
            };
            w.drag_tangential = Quantity { value: f64::NAN, expr: ParamExpr::Select(Box::new(step)) };
            w.stiffness_root = linear(&w.stiffness_span, f[5], Coord::Chord);
            w.stiffness_span = linear(&w.stiffness_span, f[3], Coord::Span);
            w.stiffness_chord = linear(&w.stiffness_chord, f[4], Coord::Chord);
        }
        m
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 12, failure_persistence: None, ..ProptestConfig::default() })]
        #[test]
        fn random_fields_over_the_planform_match_oracle(
            spec in spec_strategy(),
            f in proptest::array::uniform6(-0.8f64..0.8),
        ) {
            let m = with_fields(&spec, f);
            let b = wing_compiler::compile(&m).expect("compiles");
            prop_assume!(b.points.is_some() || spec.c_t == 0.0);
            check_model(&m, spec.spacing);
        }
    }
}
