//! Fields over the planform and actuator selections, end to end from `.wing` text:
//! uniform laws written with coordinates give the constants' matrices, per-point values
//! are the laws at the documented points, continuum properties scale with the spacing,
//! selections pick the documented joints, and bad fields name the point.

use wing_model::geometry::JointKind;
use wing_model::BilinearModel;

/// The triangular paper model's source.
fn triangular() -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/triangular.wing");
    std::fs::read_to_string(path).expect("the paper model exists")
}

fn build(src: &str) -> BilinearModel {
    let m = wing_dsl::compile_source("t.wing", src).unwrap_or_else(|d| panic!("{}", d.render(false)));
    wing_compiler::build_bilinear(&m).expect("compiles")
}

/// Every dense matrix and vector of a model, one block each.
fn numbers(b: &BilinearModel) -> Vec<Vec<f64>> {
    let p = &b.parts;
    let mut v: Vec<Vec<f64>> = Vec::new();
    for m in [&p.j0, &p.k, &p.d, &b.lambda, &b.q_y].into_iter().chain(&p.l1).chain(&p.r_hess) {
        v.push(b.dense(m));
    }
    v.push(p.b.to_dense());
    v.push(p.l0.to_dense(&p.mu));
    v.extend([p.r0.clone(), b.g.clone(), p.mu.clone(), vec![p.m_t, p.v_y, b.a_y]]);
    v.extend(p.r_grad.iter().cloned());
    let g = &p.geometry;
    v.push(g.masses.iter().flat_map(|m| [m.mass, m.c_n, m.c_t]).collect());
    v.push(g.joints.iter().map(|j| j.stiffness).collect());
    v
}

/// Block by block, to `tol` relative to the block's largest entry.
fn assert_same(a: &[Vec<f64>], b: &[Vec<f64>], tol: f64) {
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(x.len(), y.len(), "block {k}");
        let scale = x.iter().chain(y).fold(0.0f64, |m, v| m.max(v.abs()));
        for (i, (p, q)) in x.iter().zip(y).enumerate() {
            assert!((p - q).abs() <= tol * scale, "block {k} entry {i}: {p:e} vs {q:e} (scale {scale:e})");
        }
    }
}

#[test]
fn uniform_laws_written_with_coordinates_give_the_constants_matrices() {
    let base = triangular();
    let laws = base
        .replace("mass = rho * d^2 * t_w", "mass = rho * d^2 * t_w * (1 + sp / (1 [m]) - sp / (1 [m]))")
        .replace(
            "stiffness = (span: k, chord: k)",
            "stiffness = (span: k * select(sp < 1 [m], 1, 2), chord: k * max(1, y / (1 [m])), root: k * min(1, 2 + r / (1 [m])))",
        )
        .replace("normal: 3 * rho * v_o * d^2 / 2,", "normal: 3 * rho * v_o * d^2 / 2 * (1 + 0 * r / (1 [m])),");
    assert_ne!(base, laws, "the laws replaced the constants");
    let (a, b) = (build(&base), build(&laws));
    assert_same(&numbers(&a), &numbers(&b), 1e-15);
}

#[test]
fn continuum_properties_equal_the_per_point_coefficients_they_discretize_to() {
    let base = triangular();
    // m = sigma d^2, k_interior = D, k_root = k_r d, c = (c / d^2) d^2
    let continuum = base
        .replace("mass = rho * d^2 * t_w", "areal_mass = rho * t_w")
        .replace("stiffness = (span: k, chord: k)", "bending = (span: k, chord: k, root: k / d)")
        .replace("drag = (normal: 3 * rho * v_o * d^2 / 2,", "areal_drag = (normal: 3 * rho * v_o / 2,")
        .replace(
            "tangential: 2.7 * d * sqrt(rho * mu * d * v_o) / 2)",
            "tangential: 2.7 * sqrt(rho * mu * v_o / d) / 2)",
        );
    assert_same(&numbers(&build(&base)), &numbers(&build(&continuum)), 1e-13);
}

/// A single tapered wing with every property a field, and the laws evaluated by hand.
const TAPERED: &str = r#"
model tapered
tunable k = 2e-3 [N*m/rad]
body { size = (0.04, 0.1, 0.04)  density = 1000  rotation = fixed  translation = (y) }
wing w {
  side = right
  spacing = 0.01
  planform = polygon((0, -0.04), (0.06, -0.01), (0.06, 0.02), (0, 0.06))
  mass = 1e-3 * (1 - 5 * sp / (1 [m])) + 1e-4 * y / (1 [m])
  stiffness = (span: k * (1 + r / (0.1 [m])), chord: select(y < 0 [m], k, 2 * k), root: 7 * k)
  drag = (normal: 0.01 * max(1 - sp / (0.05 [m]), 0.2), tangential: 1e-4 [N*s/m])
  actuate = (root, spanwise(sp >= 0.04 [m]))
}
"#;

#[test]
fn per_point_values_are_the_laws_at_the_masses_and_joints() {
    let b = build(TAPERED);
    let g = &b.parts.geometry;
    let (k, y_mid) = (2e-3, 0.01);
    for m in &g.masses {
        let (sp, y) = (m.span_index as f64 * 0.01, m.position[1]);
        assert!((m.mass - (1e-3 * (1.0 - 5.0 * sp) + 1e-4 * y)).abs() < 1e-17, "mass at {sp}, {y}");
        assert!((m.c_n - 0.01 * (1.0 - sp / 0.05).max(0.2)).abs() < 1e-17);
    }
    let mut actuated = 0;
    for j in &g.joints {
        let m = &g.masses[j.mass];
        let (sp, y) = (m.span_index as f64 * 0.01, m.position[1]);
        let expect = match j.kind {
            JointKind::Root => 7.0 * k,
            JointKind::Span => k * (1.0 + (sp * sp + (y - y_mid) * (y - y_mid)).sqrt() / 0.1),
            JointKind::Chord => {
                if y < 0.0 {
                    k
                } else {
                    2.0 * k
                }
            }
        };
        assert!((j.stiffness - expect).abs() < 1e-15, "{:?} joint at {sp}, {y}", j.kind);
        let selected = j.kind == JointKind::Root || (j.kind == JointKind::Span && sp >= 0.04 - 1e-12);
        assert_eq!(j.actuated, selected, "{:?} joint at sp = {sp}", j.kind);
        actuated += usize::from(selected);
    }
    assert_eq!(b.parts.b.ncols, actuated);
    assert!(actuated > 0 && actuated < g.joints.len());
    // the total mass and mu follow the per-point masses
    let m_t = g.body.mass + g.masses.iter().map(|m| m.mass).sum::<f64>();
    assert!((b.parts.m_t - m_t).abs() < 1e-15);
    for (mu, m) in b.parts.mu.iter().zip(&g.masses) {
        assert!((mu - m.mass / m_t).abs() < 1e-15);
    }
}

#[test]
fn a_tunable_law_stays_symbolic() {
    let m = wing_dsl::compile_source("t.wing", TAPERED).expect("parses");
    let s = wing_compiler::compile(&m).expect("compiles");
    let p = s.points.as_ref().expect("the wing varies, so the coefficients are per point");
    let twice = s.evaluate(&[4e-3]).expect("evaluates");
    let once = s.evaluate(&[2e-3]).expect("evaluates");
    for (a, b) in twice.parts.geometry.joints.iter().zip(&once.parts.geometry.joints) {
        assert!((a.stiffness - 2.0 * b.stiffness).abs() < 1e-15, "stiffness scales with the tunable k");
    }
    assert_eq!(p.joints.len(), s.lattice.joints.len());
    assert_eq!(p.masses.len(), s.lattice.masses.len());
}

#[test]
fn torque_limits_are_per_actuator_fields() {
    let src = TAPERED.replace("  actuate =", "  torque_limit = 1e-3 [N*m] * (1 + sp / (0.01 [m]))\n  actuate =");
    let m = wing_dsl::compile_source("t.wing", &src).expect("parses");
    let s = wing_compiler::compile(&m).expect("compiles");
    let limits = s.torque_limits(&s.default_params());
    let act: Vec<_> = s.lattice.joints.iter().filter(|j| j.actuated).collect();
    assert_eq!(limits.len(), act.len());
    for (l, j) in limits.iter().zip(act) {
        let expect = 1e-3 * (1.0 + j.point[0] / 0.01);
        assert!((l.expect("every actuator has a limit") - expect).abs() < 1e-15);
    }
    let none = wing_compiler::compile(&wing_dsl::compile_source("t.wing", TAPERED).expect("parses")).expect("compiles");
    assert!(none.torque_limits(&none.default_params()).iter().all(Option::is_none));
}

#[test]
fn uniform_models_keep_the_per_wing_table() {
    let m = wing_dsl::compile_source("t.wing", &triangular()).expect("parses");
    assert!(wing_compiler::compile(&m).expect("compiles").points.is_none());
}

#[test]
fn a_mirror_mirrors_the_selection() {
    let src = triangular().replace("actuate = spanwise", "actuate = (root, at(spanwise, 0.05 [m], 0.005 [m]))");
    let b = build(&src);
    let g = &b.parts.geometry;
    let map = g.mirror_map().expect("mirror-symmetric");
    let act: Vec<usize> = g.actuated_joints();
    let roots = g.joints.iter().filter(|j| j.kind == JointKind::Root).count();
    assert_eq!(act.len(), roots + 2, "every root joint and one station per wing");
    for &j in &act {
        let ji = &g.joints[j];
        let image = g.joints.iter().position(|o| o.kind == ji.kind && o.mass == map[ji.mass]).expect("mirror joint");
        assert!(g.joints[image].actuated, "the mirror image of joint {j} is actuated");
    }
}

fn lattice_error(src: &str) -> String {
    let m = wing_dsl::compile_source("t.wing", src).unwrap_or_else(|d| panic!("{}", d.render(false)));
    match wing_compiler::compile(&m) {
        Err(wing_compiler::CompileError::Lattice(d)) => d.iter().map(|x| format!("{x:?}")).collect(),
        other => panic!("expected a lattice error, got {:?}", other.map(|_| ())),
    }
}

#[test]
fn a_negative_or_non_finite_field_names_the_point() {
    let neg = TAPERED.replace("mass = 1e-3 * (1 - 5 * sp / (1 [m]))", "mass = 1e-3 * (1 - 30 * sp / (1 [m]))");
    let e = lattice_error(&neg);
    assert!(e.contains("the point mass of wing `w`") && e.contains("mass (i = 4, row"), "{e}");
    assert!(e.contains("sp = 0.04 m"), "{e}");
    let inf = TAPERED.replace("root: 7 * k", "root: k / sp * (1 [m])");
    let e = lattice_error(&inf);
    assert!(e.contains("the root stiffness of wing `w` is inf") && e.contains("sp = 0 m"), "{e}");
}

#[test]
fn an_empty_selection_is_an_error() {
    let e = lattice_error(&TAPERED.replace("spanwise(sp >= 0.04 [m])", "spanwise(sp > 1 [m])"));
    assert!(e.contains("selects no joint") && e.contains("lie at sp from 0 m to 0.05 m"), "{e}");
    let e = lattice_error(&TAPERED.replace("actuate = (root, spanwise(sp >= 0.04 [m]))", "actuate = none"));
    assert!(e.contains("the model has no actuator"), "{e}");
}
