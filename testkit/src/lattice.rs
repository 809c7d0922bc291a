//! Hand-built geometries: rectangular or triangular lattices by the rules of
//! docs/model.md#frames-body-and-lattice and docs/model.md#energies-joints-and-actuators.
//!
//! Independent of the compiler, so that tests of the compiler, the nonlinear model, the
//! gait solvers and the simulator can use small models without a `.wing` file.
//! [`LatticeSpec`] describes a body and one or two wings (the second the mirror image of
//! the first), rectangular (`n_span x n_chord` masses) or triangular like the paper's third
//! model (root chord `n_chord d`, span `n_span d`, apex at mid-chord); [`lattice_geometry`]
//! places the masses, neighbours, joints (root, spanwise interior, chordwise) and actuators
//! exactly as the model prescribes. `jitter` perturbs masses and drag coefficients by a
//! seeded [`Rng`] (so that tests do not rely on uniformity).

use crate::paper;
use crate::Rng;
use std::collections::HashMap;
use wing_model::geometry::{BodyInfo, Geometry, JointInfo, JointKind, MassInfo, WingInfo};

/// Seed of the jitter stream: one fixed stream, so a spec always gives the same geometry.
const JITTER_SEED: u64 = 0x1a77_1ce5;
/// Tolerance of the planform test, relative to the spacing (lattice points on the edge are inside).
const EDGE_TOLERANCE: f64 = 1e-9;

/// Planform of the test wings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Planform {
    /// `sp in [0, n_span d]`, `y in [-l_b/2, l_b/2]`.
    Rectangle,
    /// The triangle `(0, -l_b/2), (0, l_b/2), (n_span d, 0)`.
    Triangle,
}

/// A body with one or two wings (docs/model.md#frames-body-and-lattice), for tests.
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
    /// Body width `w_b` (the length is `n_chord d`).
    pub w_b: f64,
    /// Body height `h_b`.
    pub h_b: f64,
    /// Density: body mass `rho l_b w_b h_b`, mass `rho d^2 t_w`.
    pub rho: f64,
    /// Wing thickness `t_w`.
    pub t_w: f64,
    /// Stiffness of the root and spanwise joints.
    pub k: f64,
    /// Stiffness of the chordwise joints.
    pub k_chord: f64,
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

/// Stiffness of the small test models, N m.
const SMALL_STIFFNESS: f64 = 0.05;

impl LatticeSpec {
    /// A small model with paper-like numbers: `n_span x n_chord` masses per wing at the
    /// paper's spacing `d = 0.01 m` (see [`LatticeSpec::with_spacing`]), `k = 0.05`.
    pub fn small(n_span: usize, n_chord: usize, two_wings: bool) -> Self {
        Self::with_spacing(n_span, n_chord, two_wings, paper::SPACING)
    }

    /// A rectangular model with paper-like numbers at spacing `d`: `w_b = h_b = 0.06`,
    /// rho = 1000, `t_w = 0.01`, the paper's drag coefficients at `d`
    /// (docs/model.md#fluid-and-body-drag with `v_y = 2 l_b`), `k = 0.05`, everything free.
    pub fn with_spacing(n_span: usize, n_chord: usize, two_wings: bool, d: f64) -> Self {
        let l_b = n_chord as f64 * d;
        LatticeSpec {
            planform: Planform::Rectangle,
            n_span,
            n_chord,
            two_wings,
            d,
            w_b: paper::BODY_WIDTH,
            h_b: paper::BODY_WIDTH,
            rho: paper::RHO,
            t_w: paper::WING_THICKNESS,
            k: SMALL_STIFFNESS,
            k_chord: SMALL_STIFFNESS,
            c_n: paper::normal_drag(d),
            c_t: paper::tangential_drag(d),
            body_drag: [0.0, paper::body_drag(paper::target_speed(l_b)), 0.0],
            rotation_free: true,
            free_axes: [true, true, true],
            jitter: 0.0,
        }
    }

    /// The paper's triangular two-wing model (span and root chord 0.2 m, calibrated
    /// stiffness, free body) at spacing `d` (0.01 m in the paper: 2 x 200 masses).
    pub fn paper_triangle(d: f64) -> Self {
        let n = (paper::TRIANGLE_SIZE / d).round() as usize;
        let mut spec = Self::with_spacing(n, n, true, d);
        spec.planform = Planform::Triangle;
        spec.k = paper::TRIANGLE_STIFFNESS;
        spec.k_chord = paper::TRIANGLE_STIFFNESS;
        spec
    }

    /// The body length `l_b = n_chord d` (also the root chord).
    pub fn body_length(&self) -> f64 {
        self.n_chord as f64 * self.d
    }

    /// The span `l_w = n_span d`.
    pub fn span(&self) -> f64 {
        self.n_span as f64 * self.d
    }

    /// The nominal mass of one lattice point, `rho d^2 t_w` (before jitter).
    pub fn point_mass(&self) -> f64 {
        self.rho * self.d * self.d * self.t_w
    }

    /// The vertices of the planform in the wing frame `(sp, y)`.
    pub fn planform_vertices(&self) -> Vec<[f64; 2]> {
        let (l_w, l_b) = (self.span(), self.body_length());
        match self.planform {
            Planform::Rectangle => vec![[0.0, -l_b / 2.0], [0.0, l_b / 2.0], [l_w, l_b / 2.0], [l_w, -l_b / 2.0]],
            Planform::Triangle => vec![[0.0, -l_b / 2.0], [0.0, l_b / 2.0], [l_w, 0.0]],
        }
    }

    /// Whether the wing-frame point `(sp, y)` lies in the planform (edges included).
    fn inside(&self, sp: f64, y: f64) -> bool {
        let (l_w, l_b) = (self.span(), self.body_length());
        let tol = EDGE_TOLERANCE * self.d;
        match self.planform {
            Planform::Rectangle => sp <= l_w + tol && y.abs() <= l_b / 2.0 + tol,
            Planform::Triangle => y.abs() <= 0.5 * l_b * (1.0 - sp / l_w) + tol,
        }
    }
}

/// The lattice points of one wing: `(row k, span index i) -> mass index`, rows by y
/// ascending, then span index.
struct WingLattice {
    index: HashMap<(usize, usize), usize>,
    points: Vec<(usize, usize, f64)>,
}

impl WingLattice {
    fn new(spec: &LatticeSpec, first: usize) -> Self {
        let y0 = -spec.body_length() / 2.0;
        let mut index = HashMap::new();
        let mut points = Vec::new();
        for k in 0..spec.n_chord {
            let y = y0 + (k as f64 + 0.5) * spec.d;
            let mut i = 1;
            while spec.inside(i as f64 * spec.d, y) {
                index.insert((k, i), first + points.len());
                points.push((k, i, y));
                i += 1;
            }
        }
        WingLattice { index, points }
    }

    fn at(&self, k: Option<usize>, i: usize) -> Option<usize> {
        k.and_then(|k| self.index.get(&(k, i)).copied())
    }

    fn row_len(&self, k: usize) -> usize {
        (1..).take_while(|&i| self.index.contains_key(&(k, i))).count()
    }
}

/// The masses of wing `w` on side `s` (+1 right, -1 left), drawing jitter from `rng`.
fn wing_masses(spec: &LatticeSpec, w: usize, s: f64, lat: &WingLattice, rng: &mut Rng) -> Vec<MassInfo> {
    let d = spec.d;
    let mut jitter = || 1.0 + spec.jitter * rng.symmetric();
    lat.points
        .iter()
        .map(|&(k, i, y)| MassInfo {
            wing: w,
            row: k,
            span_index: i,
            position: [s * (spec.w_b / 2.0 + i as f64 * d), y, 0.0],
            root_point: [s * spec.w_b / 2.0, y, 0.0],
            mass: spec.point_mass() * jitter(),
            c_n: spec.c_n * jitter(),
            c_t: spec.c_t * jitter(),
            span_in: if i > 1 { lat.at(Some(k), i - 1) } else { None },
            span_out: lat.at(Some(k), i + 1),
            chord_prev: lat.at(k.checked_sub(1), i),
            chord_next: lat.at(Some(k + 1), i),
        })
        .collect()
}

/// The joints of wing `w`: for each row its root joint then the interior spanwise joints
/// (all actuated), then the chordwise joints in mass order.
fn wing_joints(spec: &LatticeSpec, w: usize, lat: &WingLattice, masses: &[MassInfo], first: usize) -> Vec<JointInfo> {
    let d = spec.d;
    let mut joints = Vec::new();
    for k in 0..spec.n_chord {
        let n_row = lat.row_len(k);
        if n_row == 0 {
            continue;
        }
        let m1 = lat.index[&(k, 1)];
        let stencil = vec![(m1, 1.0 / d)];
        joints.push(JointInfo { kind: JointKind::Root, wing: w, mass: m1, stencil, stiffness: spec.k, actuated: true });
        for i in 1..n_row {
            let mut stencil = Vec::new();
            if i > 1 {
                stencil.push((lat.index[&(k, i - 1)], 1.0 / d));
            }
            stencil.push((lat.index[&(k, i)], -2.0 / d));
            stencil.push((lat.index[&(k, i + 1)], 1.0 / d));
            let mass = lat.index[&(k, i)];
            joints.push(JointInfo { kind: JointKind::Span, wing: w, mass, stencil, stiffness: spec.k, actuated: true });
        }
    }
    for (m, mi) in masses.iter().enumerate().skip(first) {
        if let (Some(a), Some(b)) = (mi.chord_prev, mi.chord_next) {
            joints.push(JointInfo {
                kind: JointKind::Chord,
                wing: w,
                mass: m,
                stencil: vec![(a, 1.0 / d), (m, -2.0 / d), (b, 1.0 / d)],
                stiffness: spec.k_chord,
                actuated: false,
            });
        }
    }
    joints
}

/// The rigid box body of `spec`: mass `rho l_b w_b h_b` and the box's principal inertias.
fn body(spec: &LatticeSpec) -> BodyInfo {
    let (w_b, l_b, h_b) = (spec.w_b, spec.body_length(), spec.h_b);
    let m_b = spec.rho * l_b * w_b * h_b;
    BodyInfo {
        size: [w_b, l_b, h_b],
        mass: m_b,
        inertia: [
            m_b * (l_b * l_b + h_b * h_b) / 12.0,
            m_b * (w_b * w_b + h_b * h_b) / 12.0,
            m_b * (w_b * w_b + l_b * l_b) / 12.0,
        ],
        drag: spec.body_drag,
    }
}

/// Builds the [`Geometry`] of a [`LatticeSpec`] by docs/model.md#frames-body-and-lattice
/// and docs/model.md#energies-joints-and-actuators.
///
/// Mass order: wings in order (right, then left), rows by y ascending, then span index.
/// Joint order per wing: for each row its root joint then the interior spanwise joints at
/// `i = 1..N-1`, then the chordwise joints in mass order. Spanwise joints are actuated.
pub fn lattice_geometry(spec: &LatticeSpec) -> Geometry {
    let sides: &[f64] = if spec.two_wings { &[1.0, -1.0] } else { &[1.0] };
    let mut rng = Rng::new(JITTER_SEED);
    let mut wings = Vec::new();
    let mut masses: Vec<MassInfo> = Vec::new();
    let mut joints = Vec::new();
    for (w, &s) in sides.iter().enumerate() {
        let first = masses.len();
        let lat = WingLattice::new(spec, first);
        wings.push(WingInfo {
            name: if w == 0 { "right".into() } else { "left".into() },
            side: s,
            spacing: spec.d,
            first_mass: first,
            n_masses: lat.points.len(),
            planform: spec.planform_vertices(),
            mirror_of: if w == 1 { Some("right".into()) } else { None },
        });
        masses.extend(wing_masses(spec, w, s, &lat, &mut rng));
        joints.extend(wing_joints(spec, w, &lat, &masses, first));
    }
    Geometry { wings, masses, joints, body: body(spec), rotation_free: spec.rotation_free, free_axes: spec.free_axes }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_triangle_has_the_paper_counts() {
        let g = lattice_geometry(&LatticeSpec::paper_triangle(paper::SPACING));
        assert_eq!(g.n_masses(), 400);
        assert_eq!(g.actuated_joints().len(), 400);
        assert!(g.mirror_map().is_some());
    }

    #[test]
    fn jitter_perturbs_within_its_bound() {
        let mut spec = LatticeSpec::small(3, 4, false);
        spec.jitter = 0.2;
        let g = lattice_geometry(&spec);
        let m0 = spec.point_mass();
        assert!(g.masses.iter().all(|m| (m.mass / m0 - 1.0).abs() <= 0.2));
        assert!(g.masses.iter().any(|m| (m.mass / m0 - 1.0).abs() > 1e-3));
    }
}
