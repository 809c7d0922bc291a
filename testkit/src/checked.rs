//! The test lattices as checked `.wing` models (no front end), for the compiler's tests.

use crate::paper;
use wing_dsl::model::*;

/// Stiffness of the small rectangular test wings, N m.
const RECTANGLE_STIFFNESS: f64 = 0.02;

/// Options of a checked test model.
#[derive(Clone, Debug)]
pub struct ModelSpec {
    /// Planform polygon of the right wing in its frame `(sp, y)`.
    pub planform: Vec<[f64; 2]>,
    /// Lattice spacing `d`, m.
    pub spacing: f64,
    /// A mirrored left wing beside the right one.
    pub two_wings: bool,
    /// Whether the orientation is free.
    pub rotation_free: bool,
    /// Free translation axes.
    pub free_axes: [bool; 3],
    /// Body width, length, height `(w_b, l_b, h_b)`, m.
    pub body_size: [f64; 3],
    /// Normal drag coefficient `c_n`.
    pub c_n: f64,
    /// Tangential drag coefficient `c_t`.
    pub c_t: f64,
    /// Point mass of every lattice point, kg.
    pub mass: f64,
    /// Stiffness of the root and spanwise joints.
    pub k_span: f64,
    /// Stiffness of the chordwise joints.
    pub k_chord: f64,
    /// Body drag `(a_bx, a_by, a_bz)`.
    pub body_drag: [f64; 3],
    /// Make the stiffness a tunable `k` (both joint families) instead of a constant.
    pub tunable_k: bool,
}

impl ModelSpec {
    /// The paper's triangular two-wing model (docs/model.md#frames-body-and-lattice) with stiffness k.
    pub fn triangular(k: f64) -> ModelSpec {
        let d = paper::SPACING;
        let (lb, lw) = (paper::TRIANGLE_SIZE, paper::TRIANGLE_SIZE);
        ModelSpec {
            planform: vec![[0.0, -lb / 2.0], [0.0, lb / 2.0], [lw, 0.0]],
            spacing: d,
            two_wings: true,
            rotation_free: true,
            free_axes: [true; 3],
            body_size: [paper::BODY_WIDTH, lb, paper::BODY_WIDTH],
            c_n: paper::normal_drag(d),
            c_t: paper::tangential_drag(d),
            mass: paper::RHO * d * d * paper::WING_THICKNESS,
            k_span: k,
            k_chord: k,
            body_drag: [0.0, paper::body_drag(paper::target_speed(lb)), 0.0],
            tunable_k: false,
        }
    }

    /// A small rectangular wing: `ns` spanwise by `nc` chordwise masses.
    pub fn rectangle(ns: usize, nc: usize) -> ModelSpec {
        let d = paper::SPACING;
        let mut s = ModelSpec::triangular(RECTANGLE_STIFFNESS);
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
pub fn model(spec: &ModelSpec) -> Model {
    let (wb, lb, hb) = (spec.body_size[0], spec.body_size[1], spec.body_size[2]);
    let mb = paper::RHO * wb * lb * hb;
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
        stiffness_root: k_span.clone(),
        drag_normal: q(spec.c_n),
        drag_tangential: q(spec.c_t),
        actuate: Actuation::Spanwise,
        torque_limit: None,
        spans: Default::default(),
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
        gait: GaitSpec { velocity: Some(q(paper::target_speed(paper::TRIANGLE_SIZE))), ..Default::default() },
    }
}
