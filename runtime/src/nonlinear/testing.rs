//! Hand-built geometries for tests: rectangular lattices by the rules of MODEL.md section 1.
//!
//! Independent of the compiler, so that tests of the compiler, the nonlinear model
//! and the simulator can use small models without a `.wing` file. [`LatticeSpec`]
//! describes a body and one or two wings (the second the mirror image of the first),
//! rectangular (`n_span x n_chord` masses) or triangular like the paper's third model
//! (root chord `n_chord d`, span `n_span d`, apex at mid-chord);
//! [`lattice_geometry`] places the masses,
//! neighbours, joints (root, spanwise interior, chordwise) and actuators exactly as
//! MODEL.md sections 1 and 3 prescribe. `jitter` perturbs masses and drag
//! coefficients deterministically (so that tests do not rely on uniformity).

use crate::geometry::{BodyInfo, Geometry, JointInfo, JointKind, MassInfo, WingInfo};
use std::collections::HashMap;

/// Planform of the test wings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Planform {
    /// `sp in [0, n_span d]`, `y in [-l_b/2, l_b/2]`.
    Rectangle,
    /// The triangle `(0, -l_b/2), (0, l_b/2), (n_span d, 0)`.
    Triangle,
}

/// A body with one or two rectangular wings (MODEL.md section 1), for tests.
#[derive(Clone, Debug)]
pub struct LatticeSpec {
    /// Planform shape.
    pub planform: Planform,
    /// Masses along the span (`i = 1..=n_span`).
    pub n_span: usize,
    /// Masses along the chord (rows `k = 0..n_chord`); the root chord, and the body length, is `n_chord d`.
    pub n_chord: usize,
    /// Two wings (right, then its mirror left) instead of one right wing.
    pub two_wings: bool,
    /// Lattice spacing `d`.
    pub d: f64,
    /// Body width `w_b` and height `h_b` (the length is `n_chord d`).
    pub w_b: f64,
    /// Body height `h_b`.
    pub h_b: f64,
    /// Density: body mass `rho l_b w_b h_b`, mass `rho d^2 t_w`.
    pub rho: f64,
    /// Wing thickness `t_w`.
    pub t_w: f64,
    /// Joint stiffness (spanwise and chordwise).
    pub k: f64,
    /// Normal drag coefficient `c_n`.
    pub c_n: f64,
    /// Tangential drag coefficient `c_t`.
    pub c_t: f64,
    /// Body drag `(a_bx, a_by, a_bz)`.
    pub body_drag: [f64; 3],
    /// Whether the orientation is free.
    pub rotation_free: bool,
    /// Free translation axes.
    pub free_axes: [bool; 3],
    /// Relative deterministic perturbation of each mass and drag coefficient (0 = uniform).
    pub jitter: f64,
}

impl LatticeSpec {
    /// A small model with paper-like numbers: `n_span x n_chord` masses per wing, d = 0.01 m,
    /// `w_b = h_b = 0.06`, rho = 1000, `t_w = 0.01`, the paper's drag coefficients
    /// (MODEL.md section 4 with `v_y = 2 l_b`), `k = 0.05`, everything free.
    pub fn small(n_span: usize, n_chord: usize, two_wings: bool) -> Self {
        let d: f64 = 0.01;
        let rho = 1000.0;
        let l_b = n_chord as f64 * d;
        let v_y = 2.0 * l_b;
        let v_o: f64 = 0.1;
        let mu_f: f64 = 1e-3;
        LatticeSpec {
            planform: Planform::Rectangle,
            n_span,
            n_chord,
            two_wings,
            d,
            w_b: 0.06,
            h_b: 0.06,
            rho,
            t_w: 0.01,
            k: 0.05,
            c_n: 3.0 * rho * v_o * d * d / 2.0,
            c_t: 2.7 * d * (rho * mu_f * d * v_o).sqrt() / 2.0,
            body_drag: [0.0, 0.03 * rho * v_y * 0.012 / 2.0, 0.0],
            rotation_free: true,
            free_axes: [true, true, true],
            jitter: 0.0,
        }
    }
}

fn jitter_factor(jitter: f64, idx: usize, salt: f64) -> f64 {
    1.0 + jitter * ((idx as f64 + 1.0) * 1.618 + salt).sin()
}

/// Builds the [`Geometry`] of a [`LatticeSpec`] by MODEL.md sections 1 and 3.
///
/// Mass order: wings in order (right, then left), rows by y ascending, then span index.
/// Joint order per wing: for each row its root joint then the interior spanwise joints at
/// `i = 1..N-1`, then the chordwise joints in mass order. Spanwise joints are actuated.
pub fn lattice_geometry(spec: &LatticeSpec) -> Geometry {
    let d = spec.d;
    let l_b = spec.n_chord as f64 * d;
    let l_w = spec.n_span as f64 * d;
    let y0 = -l_b / 2.0;
    let tol = 1e-9 * d;
    let inside = |sp: f64, y: f64| match spec.planform {
        Planform::Rectangle => sp <= l_w + tol && y.abs() <= l_b / 2.0 + tol,
        Planform::Triangle => y.abs() <= 0.5 * l_b * (1.0 - sp / l_w) + tol,
    };
    let planform = match spec.planform {
        Planform::Rectangle => vec![[0.0, -l_b / 2.0], [0.0, l_b / 2.0], [l_w, l_b / 2.0], [l_w, -l_b / 2.0]],
        Planform::Triangle => vec![[0.0, -l_b / 2.0], [0.0, l_b / 2.0], [l_w, 0.0]],
    };
    let sides: Vec<f64> = if spec.two_wings { vec![1.0, -1.0] } else { vec![1.0] };
    let mut wings = Vec::new();
    let mut masses: Vec<MassInfo> = Vec::new();
    let mut joints = Vec::new();
    for (w, &s) in sides.iter().enumerate() {
        let first = masses.len();
        // lattice points inside the planform, rows by y ascending, then span index
        let mut index: HashMap<(usize, usize), usize> = HashMap::new();
        let mut points = Vec::new();
        for k in 0..spec.n_chord {
            let y = y0 + (k as f64 + 0.5) * d;
            let mut i = 1;
            while inside(i as f64 * d, y) {
                index.insert((k, i), first + points.len());
                points.push((k, i, y));
                i += 1;
            }
        }
        wings.push(WingInfo {
            name: if w == 0 { "right".into() } else { "left".into() },
            side: s,
            spacing: d,
            first_mass: first,
            n_masses: points.len(),
            planform: planform.clone(),
            mirror_of: if w == 1 { Some("right".into()) } else { None },
        });
        let at = |k: Option<usize>, i: usize| k.and_then(|k| index.get(&(k, i)).copied());
        for &(k, i, y) in &points {
            let idx = index[&(k, i)];
            masses.push(MassInfo {
                wing: w,
                row: k,
                span_index: i,
                position: [s * (spec.w_b / 2.0 + i as f64 * d), y, 0.0],
                root_point: [s * spec.w_b / 2.0, y, 0.0],
                mass: spec.rho * d * d * spec.t_w * jitter_factor(spec.jitter, idx, 0.3),
                c_n: spec.c_n * jitter_factor(spec.jitter, idx, 1.1),
                c_t: spec.c_t * jitter_factor(spec.jitter, idx, 2.9),
                span_in: if i > 1 { at(Some(k), i - 1) } else { None },
                span_out: at(Some(k), i + 1),
                chord_prev: at(k.checked_sub(1), i),
                chord_next: at(Some(k + 1), i),
            });
        }
        let row_len = |k: usize| (1..).take_while(|&i| index.contains_key(&(k, i))).count();
        for k in 0..spec.n_chord {
            let n_row = row_len(k);
            if n_row == 0 {
                continue;
            }
            let m1 = index[&(k, 1)];
            joints.push(JointInfo {
                kind: JointKind::Root,
                wing: w,
                mass: m1,
                stencil: vec![(m1, 1.0 / d)],
                stiffness: spec.k,
                actuated: true,
            });
            for i in 1..n_row {
                let mut stencil = Vec::new();
                if i > 1 {
                    stencil.push((index[&(k, i - 1)], 1.0 / d));
                }
                stencil.push((index[&(k, i)], -2.0 / d));
                stencil.push((index[&(k, i + 1)], 1.0 / d));
                joints.push(JointInfo {
                    kind: JointKind::Span,
                    wing: w,
                    mass: index[&(k, i)],
                    stencil,
                    stiffness: spec.k,
                    actuated: true,
                });
            }
        }
        for (m, mi) in masses.iter().enumerate().skip(first) {
            if let (Some(a), Some(b)) = (mi.chord_prev, mi.chord_next) {
                joints.push(JointInfo {
                    kind: JointKind::Chord,
                    wing: w,
                    mass: m,
                    stencil: vec![(a, 1.0 / d), (m, -2.0 / d), (b, 1.0 / d)],
                    stiffness: spec.k,
                    actuated: false,
                });
            }
        }
    }
    let m_b = spec.rho * l_b * spec.w_b * spec.h_b;
    let (w_b, h_b) = (spec.w_b, spec.h_b);
    let body = BodyInfo {
        size: [w_b, l_b, h_b],
        mass: m_b,
        inertia: [
            m_b * (l_b * l_b + h_b * h_b) / 12.0,
            m_b * (w_b * w_b + h_b * h_b) / 12.0,
            m_b * (w_b * w_b + l_b * l_b) / 12.0,
        ],
        drag: spec.body_drag,
    };
    Geometry { wings, masses, joints, body, rotation_free: spec.rotation_free, free_axes: spec.free_axes }
}
