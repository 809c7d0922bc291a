//! The paper's model files evaluate to the numbers of docs/model.md#frames-body-and-lattice and
//! docs/model.md#fluid-and-body-drag.

use wing_dsl::model::{Actuation, ParamExpr, Side};

fn load(name: &str) -> wing_dsl::Model {
    let path = format!("{}/../models/{name}.wing", env!("CARGO_MANIFEST_DIR"));
    let src = std::fs::read_to_string(&path).expect("model file");
    match wing_dsl::compile_source(&path, &src) {
        Ok(m) => m,
        Err(d) => panic!("{}", d.render(false)),
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
}

#[test]
fn paper_coefficients() {
    for (name, l_b, l_w, wings) in [
        ("high_aspect_single", 0.14, 0.14, 1),
        ("low_aspect_single", 0.26, 0.08, 1),
        ("high_aspect_pair", 0.14, 0.14, 2),
        ("low_aspect_pair", 0.26, 0.08, 2),
        ("triangular", 0.20, 0.20, 2),
    ] {
        let m = load(name);
        assert_eq!(m.name, name);
        assert_eq!(m.wings.len(), wings, "{name}");
        let (rho, d, t_w, w_b, mu, v_o, a_area) = (1000.0, 0.01, 0.01, 0.06, 1e-3, 0.1, 0.012);
        let v_y = 2.0 * l_b;
        // Tunables: v_y first, then k, in declaration order.
        assert_eq!(m.tunables.len(), 2);
        assert_eq!(m.tunables[0].name, "v_y");
        assert!(close(m.tunables[0].default, v_y));
        assert_eq!(m.tunables[0].unit, "m/s");
        assert_eq!((m.tunables[1].name.as_str(), m.tunables[1].unit.as_str()), ("k", "N*m/rad"));
        // Body: density times volume, uniform-box inertia, drag a_b on y only, symbolic in v_y.
        assert_eq!(m.body.size, [w_b, l_b, w_b]);
        let m_b = rho * w_b * l_b * w_b;
        assert!(close(m.body.mass.value, m_b));
        assert!(close(m.body.inertia[0].value, m_b * (l_b * l_b + w_b * w_b) / 12.0));
        assert!(close(m.body.inertia[1].value, m_b * (w_b * w_b + w_b * w_b) / 12.0));
        assert!(close(m.body.inertia[2].value, m_b * (w_b * w_b + l_b * l_b) / 12.0));
        let a_b = 0.03 * rho * v_y * a_area / 2.0;
        assert_eq!(m.body.drag[0].value, 0.0);
        assert!(close(m.body.drag[1].value, a_b), "{name}: a_b = {}", m.body.drag[1].value);
        assert!(!m.body.drag[1].expr.is_constant());
        // The expression keeps v_y symbolic: doubling v_y doubles a_b.
        assert!(close(m.body.drag[1].expr.eval(&[2.0 * v_y, 0.05]), 2.0 * a_b));
        let single = wings == 1;
        assert_eq!(m.body.rotation_free, !single);
        assert_eq!(m.body.free_axes, if single { [false, true, false] } else { [true; 3] });
        let w = &m.wings[0];
        assert_eq!(
            (w.name.as_str(), w.side, w.spacing, w.actuate.clone()),
            ("right", Side::Right, d, Actuation::Spanwise)
        );
        assert!(close(w.point_mass.value, rho * d * d * t_w));
        assert!(close(w.drag_normal.value, 3.0 * rho * v_o * d * d / 2.0));
        assert!(close(w.drag_normal.value, 0.015));
        assert!(close(w.drag_tangential.value, 2.7 * d * (rho * mu * d * v_o).sqrt() / 2.0));
        assert_eq!(w.stiffness_span.expr, ParamExpr::Tunable(1));
        assert_eq!(w.stiffness_chord.expr, ParamExpr::Tunable(1));
        if name == "triangular" {
            assert_eq!(w.planform, vec![[0.0, -0.1], [0.0, 0.1], [l_w, 0.0]]);
            let g = &m.gait;
            assert_eq!(g.search, Some((0.2, 50.0)));
            assert_eq!(g.velocity.as_ref().map(|q| q.expr.clone()), Some(ParamExpr::Tunable(0)));
            assert_eq!(g.cost.as_ref().map(|c| (c.effort, c.curvature, c.power)), Some((1.0, 0.0, 0.0)));
        } else {
            assert_eq!(w.planform, vec![[0.0, -l_b / 2.0], [l_w, -l_b / 2.0], [l_w, l_b / 2.0], [0.0, l_b / 2.0]]);
        }
        if wings == 2 {
            let l = &m.wings[1];
            assert_eq!((l.name.as_str(), l.side, l.mirror_of.as_deref()), ("left", Side::Left, Some("right")));
            assert_eq!(l.planform, w.planform);
            assert_eq!(l.point_mass, w.point_mass);
        }
        // Every parameter is listed with its SI value and unit.
        let p = |n: &str| m.params.iter().find(|p| p.name == n).cloned().expect(n);
        assert_eq!((p("rho").value, p("rho").unit.as_str()), (1000.0, "kg/m^3"));
        assert_eq!((p("mu").value, p("mu").unit.as_str()), (1e-3, "Pa*s"));
        assert!(p("v_y").tunable && !p("d").tunable);
        assert_eq!(p("h_b").value, w_b);
    }
}
