//! Models built directly as checked `Model`s (no front end), for compiler tests.
#![allow(dead_code)]

use wing_dsl::model::*;

/// Options of a test model.
#[derive(Clone, Debug)]
pub struct Spec {
    pub planform: Vec<[f64; 2]>,
    pub spacing: f64,
    pub two_wings: bool,
    pub rotation_free: bool,
    pub free_axes: [bool; 3],
    pub body_size: [f64; 3],
    pub c_n: f64,
    pub c_t: f64,
    pub mass: f64,
    pub k_span: f64,
    pub k_chord: f64,
    pub body_drag: [f64; 3],
    pub tunable_k: bool,
}

impl Spec {
    /// The paper's triangular two-wing model (docs/model.md#frames-body-and-lattice) with stiffness k.
    pub fn triangular(k: f64) -> Spec {
        let (rho, d, lb, lw, mu, vo) = (1000.0, 0.01, 0.2, 0.2, 1e-3, 0.1);
        let vy = 2.0 * lb;
        Spec {
            planform: vec![[0.0, -lb / 2.0], [0.0, lb / 2.0], [lw, 0.0]],
            spacing: d,
            two_wings: true,
            rotation_free: true,
            free_axes: [true; 3],
            body_size: [0.06, lb, 0.06],
            c_n: 3.0 * rho * vo * d * d / 2.0,
            c_t: 2.7 * d * (rho * mu * d * vo).sqrt() / 2.0,
            mass: rho * d * d * 0.01,
            k_span: k,
            k_chord: k,
            body_drag: [0.0, 0.03 * rho * vy * 0.012 / 2.0, 0.0],
            tunable_k: false,
        }
    }

    /// A small rectangular wing: `ns` spanwise by `nc` chordwise masses.
    pub fn rectangle(ns: usize, nc: usize) -> Spec {
        let d = 0.01;
        let mut s = Spec::triangular(0.02);
        s.planform = vec![
            [0.0, -(nc as f64) * d / 2.0],
            [ns as f64 * d, -(nc as f64) * d / 2.0],
            [ns as f64 * d, nc as f64 * d / 2.0],
            [0.0, nc as f64 * d / 2.0],
        ];
        s
    }
}

fn q(x: f64) -> Quantity {
    Quantity::constant(x)
}

/// The checked model of a spec.
pub fn model(spec: &Spec) -> Model {
    let (wb, lb, hb) = (spec.body_size[0], spec.body_size[1], spec.body_size[2]);
    let rho = 1000.0;
    let mb = rho * wb * lb * hb;
    let mut tunables = Vec::new();
    let k_span = if spec.tunable_k {
        tunables.push(Tunable { name: "k".into(), default: spec.k_span, unit: "N*m".into() });
        Quantity { value: spec.k_span, expr: ParamExpr::Tunable(0) }
    } else {
        q(spec.k_span)
    };
    let right = Wing {
        name: "right".into(),
        side: Side::Right,
        spacing: spec.spacing,
        planform: spec.planform.clone(),
        point_mass: q(spec.mass),
        stiffness_span: k_span.clone(),
        stiffness_chord: if spec.tunable_k { k_span.clone() } else { q(spec.k_chord) },
        drag_normal: q(spec.c_n),
        drag_tangential: q(spec.c_t),
        actuate: Actuation::Spanwise,
        mirror_of: None,
        planform_span: Span::default(),
    };
    let mut wings = vec![right.clone()];
    if spec.two_wings {
        let mut left = right;
        left.name = "left".into();
        left.side = Side::Left;
        left.mirror_of = Some("right".into());
        wings.push(left);
    }
    Model {
        name: "test".into(),
        params: vec![],
        tunables,
        body: Body {
            size: spec.body_size,
            mass: q(mb),
            inertia: [
                q(mb * (lb * lb + hb * hb) / 12.0),
                q(mb * (wb * wb + hb * hb) / 12.0),
                q(mb * (wb * wb + lb * lb) / 12.0),
            ],
            drag: spec.body_drag.map(q),
            rotation_free: spec.rotation_free,
            free_axes: spec.free_axes,
        },
        wings,
        gait: GaitSpec { velocity: Some(q(0.4)), ..Default::default() },
    }
}
