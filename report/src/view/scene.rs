//! The 3D scene of a view: the body as a box, each wing's lattice triangulated, and the
//! motion (a gait or a natural mode) sampled over one period as morph targets with keyed
//! weights and, when the body may rotate, keyed body orientations (docs/view.md).
//!
//! Everything here is in glTF's axes (`+Y` up, `+Z` forward, `-X` right): the body-frame
//! point `(x, y, z)` (x right, y forward, z up) is `(-x, z, y)`, a proper rotation.

use crate::error::ReportError;
use num_complex::Complex64 as c64;
use std::collections::HashMap;
use std::f64::consts::PI;
use wing_runtime::gait::GaitResult;
use wing_runtime::geometry::Geometry;
use wing_runtime::modes::Mode;

/// Keyed instants per period unless asked otherwise (the last key repeats the first).
pub const DEFAULT_KEYS: usize = 64;

/// Keyed intervals per period of the highest harmonic of a gait, at least.
pub const KEYS_PER_HARMONIC_PERIOD: usize = 16;
/// The highest harmonic order a view samples: its keys grow with the order (1,024 a
/// period at this one), so a hand-edited order of a million is refused, not allocated.
pub const MAX_VIEW_HARMONIC: usize = 64;

/// With the automatic exaggeration, the largest displacement over the period is this
/// fraction of the longest wing span.
pub const AUTO_PEAK_FRACTION: f64 = 0.15;

/// What moves the wings.
#[derive(Clone, Copy, Debug)]
pub enum Motion<'a> {
    /// Nothing: the model at rest, without an animation.
    Rest,
    /// A gait's shape `theta(t) = sum_h Re[th_h e^{j h w t}]`: the fundamental `th_1` is the
    /// gait's own shape, `higher` has the shape of every other harmonic of its input
    /// ([`super::harmonic_shapes`] computes them; empty for a single-harmonic gait).
    Gait {
        /// The gait.
        gait: &'a GaitResult,
        /// The shape of each harmonic of order 2 or more of the gait's input.
        higher: &'a [HarmonicShape],
    },
    /// A natural mode `x sin(w t)`; `number` is its 1-based place among the elastic modes.
    Mode {
        /// The mode.
        mode: &'a Mode,
        /// Its number in `wingc modes`' table.
        number: usize,
    },
}

/// The linear response `th_h = A(h w)^-1 B z_h` to one harmonic of a gait's input.
#[derive(Clone, Debug, PartialEq)]
pub struct HarmonicShape {
    /// The harmonic order `h`.
    pub order: usize,
    /// `th_h` over theta (masses, then yaw, roll, pitch when the body may rotate).
    pub theta: Vec<c64>,
}

/// How a scene is sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewOptions {
    /// Factor on every displacement and angle; `None`: the automatic factor, which makes the
    /// largest displacement [`AUTO_PEAK_FRACTION`] of the longest span (a factor below 1
    /// when the motion is larger than that, as a mode shape of unit size is).
    pub exaggeration: Option<f64>,
    /// Keyed intervals per period (a multiple of 4, so `T/4` is a key); a gait whose
    /// highest harmonic `H` needs more gets the smallest multiple of it with at least
    /// [`KEYS_PER_HARMONIC_PERIOD`]` * H`.
    pub keys: usize,
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions { exaggeration: None, keys: DEFAULT_KEYS }
    }
}

/// A triangle mesh with optional morph targets (displacements per vertex).
#[derive(Clone, Debug, PartialEq)]
pub struct ViewMesh {
    /// Name (the wing's name, or `body`).
    pub name: String,
    /// Rest positions, glTF axes, metres.
    pub positions: Vec<[f32; 3]>,
    /// Triangles, three vertex indices each.
    pub triangles: Vec<[u32; 3]>,
    /// Morph targets: a displacement per vertex each (already exaggerated).
    pub targets: Vec<Vec<[f32; 3]>>,
}

/// The body and wings with their motion over one period.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewScene {
    /// What is shown, e.g. `optimal gait of triangular at w = 4 rad/s`.
    pub title: String,
    /// The body box.
    pub body: ViewMesh,
    /// One mesh per wing, declaration order; every wing has the same targets.
    pub wings: Vec<ViewMesh>,
    /// The period `T`, seconds (0 at rest).
    pub period: f64,
    /// Key times `0, T/K, ..., T` (none at rest).
    pub times: Vec<f32>,
    /// Morph weights per key, one per target.
    pub weights: Vec<Vec<f32>>,
    /// Body orientation per key as a unit quaternion `[x, y, z, w]` (glTF axes), when the
    /// model's rotation is free.
    pub rotations: Option<Vec<[f32; 4]>>,
    /// The factor applied to every displacement and angle.
    pub exaggeration: f64,
    /// The largest true displacement of a point over the period, metres.
    pub peak_displacement: f64,
}

/// The body-frame point `p` in glTF axes.
pub fn to_gltf(p: [f64; 3]) -> [f64; 3] {
    [-p[0], p[2], p[1]]
}

fn f32x3(p: [f64; 3]) -> [f32; 3] {
    [p[0] as f32, p[1] as f32, p[2] as f32]
}

/// The motion as `sum_k w_k(t) v_k` over theta: the vectors `v_k`, the period and the
/// weights at `t`. A gait has two vectors per harmonic, `Re(th_h)` and `-Im(th_h)`, with
/// the orders in `orders`; a mode has one.
struct Basis {
    vectors: Vec<Vec<f64>>,
    period: f64,
    title: String,
    omega: f64,
    /// The harmonic order of each pair of vectors (gaits); empty for a mode.
    orders: Vec<usize>,
}

/// `Re(th)` and `-Im(th)`: `Re[th e^{ja}] = Re(th) cos a - Im(th) sin a`.
fn re_minus_im(th: &[c64]) -> [Vec<f64>; 2] {
    [th.iter().map(|t| t.re).collect(), th.iter().map(|t| -t.im).collect()]
}

impl Basis {
    /// `n_masses` of the model's `n_theta` coordinates are masses; the rest are its free
    /// body angles.
    fn of(motion: &Motion, n_masses: usize, n_theta: usize, model: &str) -> Result<Basis, ReportError> {
        match motion {
            Motion::Rest => Ok(Basis {
                vectors: Vec::new(),
                period: 0.0,
                title: format!("{model} at rest"),
                omega: 0.0,
                orders: Vec::new(),
            }),
            Motion::Gait { gait: g, higher } => {
                let mut th = vec![c64::new(0.0, 0.0); n_theta];
                // a hand-edited or foreign gait.json may hold any counts: the model's, exactly
                if g.theta.masses.len() != n_masses || g.theta.angles.len() != n_theta - n_masses {
                    return Err(ReportError::Failed(format!(
                        "the gait has {} masses and {} body angles, the model `{model}` has {n_masses} and {}",
                        g.theta.masses.len(),
                        g.theta.angles.len(),
                        n_theta - n_masses
                    )));
                }
                // and may name any index: each mass once
                let n = n_masses;
                let mut seen = vec![false; n];
                for m in &g.theta.masses {
                    if m.index >= n || std::mem::replace(&mut seen[m.index], true) {
                        return Err(ReportError::Failed(format!(
                            "the gait's mass index {} is out of range or repeated (the gait has {n} masses)",
                            m.index
                        )));
                    }
                    th[m.index] = c64::new(m.value.re, m.value.im);
                }
                let mut seen_angles = [false; 3];
                for a in &g.theta.angles {
                    // theta orders the angles yaw, roll, pitch after the masses
                    let position = wing_runtime::geometry::Angle::ALL.iter().position(|x| *x == a.name);
                    let Some(k) = position.filter(|&k| !std::mem::replace(&mut seen_angles[k], true)) else {
                        return Err(ReportError::Failed(format!("the gait names its body angle `{:?}` twice", a.name)));
                    };
                    th[n + k] = c64::new(a.value.re, a.value.im);
                }
                let [re, minus_im] = re_minus_im(&th);
                let mut vectors = vec![re, minus_im];
                let mut orders = vec![1];
                // every harmonic of the input above the first needs its shape, and only those
                let wanted: Vec<usize> = g.input_harmonics().iter().map(|h| h.0).filter(|&h| h != 1).collect();
                for h in &wanted {
                    let Some(s) = higher.iter().find(|s| s.order == *h) else {
                        return Err(ReportError::Failed(format!(
                            "the gait's input has harmonic {h} but the view was given no shape for it"
                        )));
                    };
                    if s.theta.len() != n_theta {
                        return Err(ReportError::Failed(format!(
                            "the shape of harmonic {h} has {} coordinates, the model `{model}` has {n_theta}",
                            s.theta.len()
                        )));
                    }
                    vectors.extend(re_minus_im(&s.theta));
                    orders.push(*h);
                }
                if let Some(s) = higher.iter().find(|s| !wanted.contains(&s.order)) {
                    return Err(ReportError::Failed(format!(
                        "a shape of harmonic {} was given, but the gait's input has no such harmonic",
                        s.order
                    )));
                }
                let what = crate::gait_out::kind_label(g);
                Ok(Basis {
                    vectors,
                    period: 2.0 * PI / g.omega,
                    title: format!("{what} gait of {} at w = {} rad/s", g.model, g.omega),
                    omega: g.omega,
                    orders,
                })
            }
            Motion::Mode { mode, number } => {
                if mode.shape.len() != n_theta {
                    return Err(ReportError::Failed(format!(
                        "the mode has {} coordinates, the model `{model}` has {n_theta}",
                        mode.shape.len()
                    )));
                }
                Ok(Basis {
                    vectors: vec![mode.shape.clone()],
                    period: 2.0 * PI / mode.omega,
                    title: format!("elastic mode {number} of {model} (w = {:.6} rad/s)", mode.omega),
                    omega: mode.omega,
                    orders: Vec::new(),
                })
            }
        }
    }

    /// The weight of each vector at `t`.
    fn weights(&self, t: f64) -> Vec<f64> {
        let a = self.omega * t;
        if self.vectors.is_empty() {
            Vec::new()
        } else if !self.orders.is_empty() {
            self.orders.iter().flat_map(|&h| [(h as f64 * a).cos(), (h as f64 * a).sin()]).collect()
        } else {
            vec![a.sin()]
        }
    }

    /// `theta(t)`.
    fn at(&self, t: f64) -> Vec<f64> {
        let w = self.weights(t);
        let n = self.vectors.first().map_or(0, Vec::len);
        (0..n).map(|i| self.vectors.iter().zip(&w).map(|(v, w)| v[i] * w).sum()).collect()
    }
}

/// The orientation `R = Rz(yaw) Ry(roll) Rx(pitch)` of body-frame angles as a glTF
/// quaternion `[x, y, z, w]`: rotations about the body axes z, y, x are rotations about
/// glTF's `+Y`, `+Z` and `-X`.
pub fn body_quaternion(yaw: f64, roll: f64, pitch: f64) -> [f64; 4] {
    let q = |axis: [f64; 3], a: f64| {
        let s = (0.5 * a).sin();
        [axis[0] * s, axis[1] * s, axis[2] * s, (0.5 * a).cos()]
    };
    let mul = |a: [f64; 4], b: [f64; 4]| {
        [
            a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
            a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
            a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
            a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2],
        ]
    };
    mul(mul(q([0.0, 1.0, 0.0], yaw), q([0.0, 0.0, 1.0], roll)), q([-1.0, 0.0, 0.0], pitch))
}

/// The body: a box of its length, width and height centred on the origin, 8 corners and
/// 12 outward-facing triangles.
fn body_mesh(g: &Geometry) -> ViewMesh {
    let [wb, lb, hb] = g.body.size;
    let mut positions = Vec::with_capacity(8);
    for c in 0..8 {
        let x = if c & 1 == 0 { -0.5 * wb } else { 0.5 * wb };
        let y = if c & 2 == 0 { -0.5 * lb } else { 0.5 * lb };
        let z = if c & 4 == 0 { -0.5 * hb } else { 0.5 * hb };
        positions.push(f32x3(to_gltf([x, y, z])));
    }
    // faces as corner quads (bit 0: x, bit 1: y, bit 2: z), clockwise seen from outside in
    // the body frame, so each is split into two triangles taken in the reverse order, which
    // are counter-clockwise seen from outside (glTF's front faces; the axis map is a proper
    // rotation and keeps them so)
    let quads = [[0, 2, 6, 4], [1, 5, 7, 3], [0, 4, 5, 1], [2, 3, 7, 6], [0, 1, 3, 2], [4, 6, 7, 5]];
    let triangles = quads.iter().flat_map(|q| [[q[0], q[2], q[1]], [q[0], q[3], q[2]]]).collect();
    ViewMesh { name: "body".into(), positions, triangles, targets: Vec::new() }
}

/// A wing's vertex positions (body frame), the theta index of each vertex, its triangles.
type WingLattice = (Vec<[f64; 3]>, Vec<Option<usize>>, Vec<[u32; 3]>);

/// The vertices of one wing (its root points, one per row, then its masses) with the theta
/// index of each (`None` for a root point, which never moves) and the triangles of every
/// lattice square with three or four vertices.
fn wing_lattice(g: &Geometry, wing: usize) -> WingLattice {
    let w = &g.wings[wing];
    let range = w.first_mass..w.first_mass + w.n_masses;
    let mut positions = Vec::new();
    let mut theta = Vec::new();
    let mut at: HashMap<(usize, usize), u32> = HashMap::new();
    for i in range.clone() {
        let m = &g.masses[i];
        if m.span_index == 1 {
            at.insert((0, m.row), positions.len() as u32);
            positions.push(m.root_point);
            theta.push(None);
        }
    }
    for i in range {
        let m = &g.masses[i];
        at.insert((m.span_index, m.row), positions.len() as u32);
        positions.push(m.position);
        theta.push(Some(i));
    }
    let max_i = at.keys().map(|k| k.0).max().unwrap_or(0);
    let max_k = at.keys().map(|k| k.1).max().unwrap_or(0);
    let mut triangles = Vec::new();
    for i in 0..max_i {
        for k in 0..max_k {
            let corners: Vec<u32> =
                [(i, k), (i + 1, k), (i + 1, k + 1), (i, k + 1)].iter().filter_map(|c| at.get(c).copied()).collect();
            match corners.len() {
                4 => {
                    triangles.push([corners[0], corners[1], corners[2]]);
                    triangles.push([corners[0], corners[2], corners[3]]);
                }
                3 => triangles.push([corners[0], corners[1], corners[2]]),
                _ => {}
            }
        }
    }
    (positions, theta, triangles)
}

/// The longest span of any wing, metres (the reference length of the exaggeration).
fn longest_span(g: &Geometry) -> f64 {
    g.wings.iter().flat_map(|w| w.planform.iter().map(|p| p[0])).fold(0.0, f64::max)
}

/// The largest displacement of any mass over the period for the shape `theta(t)` given
/// at the keys, counting the rotation of the body as `angle * distance from the origin`.
fn peak_displacement(g: &Geometry, shapes: &[Vec<f64>]) -> f64 {
    let n = g.n_masses();
    let reach = g.masses.iter().map(|m| m.position.iter().map(|c| c * c).sum::<f64>().sqrt()).fold(0.0, f64::max);
    let mut peak = 0.0f64;
    for th in shapes {
        let z = th[..n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let angle = if g.rotation_free { th[n..n + 3].iter().map(|a| a * a).sum::<f64>().sqrt() } else { 0.0 };
        peak = peak.max(z + angle * reach);
    }
    peak
}

impl ViewScene {
    /// Samples `motion` on the geometry `g` (the model the motion was computed for).
    pub fn build(g: &Geometry, model: &str, motion: &Motion, opts: &ViewOptions) -> Result<ViewScene, ReportError> {
        if opts.keys == 0 || opts.keys.checked_rem(4) != Some(0) {
            return Err(ReportError::Invalid(format!(
                "keys per period must be a positive multiple of 4, got {}",
                opts.keys
            )));
        }
        let basis = Basis::of(motion, g.n_masses(), g.n_theta(), model)?;
        let at_rest = basis.vectors.is_empty();
        let has_period = basis.period.is_finite() && basis.period > 0.0;
        if !at_rest && !has_period {
            return Err(ReportError::Failed(format!(
                "{} has no period (its frequency must be positive and finite)",
                basis.title
            )));
        }
        let highest = basis.orders.iter().copied().max().unwrap_or(1);
        if highest > MAX_VIEW_HARMONIC {
            return Err(ReportError::Invalid(format!(
                "{} has a harmonic of order {highest}; a view samples at most order {MAX_VIEW_HARMONIC}",
                basis.title
            )));
        }
        let keys = opts.keys * (KEYS_PER_HARMONIC_PERIOD * highest).div_ceil(opts.keys).max(1);
        let n_keys = if at_rest { 0 } else { keys + 1 };
        let times: Vec<f64> = (0..n_keys).map(|j| basis.period * j as f64 / keys as f64).collect();
        // glTF's key times are single precision and must increase: a period of 1e-49 s
        // rounds every key to 0, one of 1e300 s to infinity
        let increasing = times.windows(2).all(|p| (p[0] as f32) < (p[1] as f32) && (p[1] as f32).is_finite());
        if !increasing {
            return Err(ReportError::Invalid(format!(
                "{} has a period of {:e} s, which glTF's single-precision key times cannot hold as {} increasing \
                 keys (a view needs a period from about 1e-30 s to 1e30 s)",
                basis.title, basis.period, n_keys
            )));
        }
        let shapes: Vec<Vec<f64>> = times.iter().map(|&t| basis.at(t)).collect();
        let peak = peak_displacement(g, &shapes);
        let exaggeration = match opts.exaggeration {
            Some(s) if s.is_finite() && s > 0.0 => s,
            Some(s) => return Err(ReportError::Invalid(format!("--exaggerate must be positive, got {s}"))),
            None if peak > 0.0 => AUTO_PEAK_FRACTION * longest_span(g) / peak,
            None => 1.0,
        };
        let mut wings = Vec::with_capacity(g.wings.len());
        for (wi, w) in g.wings.iter().enumerate() {
            let (pos, theta, triangles) = wing_lattice(g, wi);
            if triangles.is_empty() {
                // glTF has no empty primitives: a wing must span two rows to be drawn
                return Err(ReportError::Invalid(format!(
                    "wing `{}` has a single chordwise row of masses, so it has no surface to draw \
                     (a view draws each wing as the surface through its masses and root points)",
                    w.name
                )));
            }
            let targets: Vec<Vec<[f32; 3]>> = basis
                .vectors
                .iter()
                .map(|v| theta.iter().map(|t| [0.0, t.map_or(0.0, |i| (exaggeration * v[i]) as f32), 0.0]).collect())
                .collect();
            if targets.iter().flatten().any(|p| !p[1].is_finite()) {
                return Err(ReportError::Invalid(format!(
                    "--exaggerate {exaggeration} makes displacements too large to store (beyond single \
                     precision); the peak displacement is {peak:e} m"
                )));
            }
            wings.push(ViewMesh {
                name: w.name.clone(),
                positions: pos.into_iter().map(|p| f32x3(to_gltf(p))).collect(),
                triangles,
                targets,
            });
        }
        let n = g.n_masses();
        let rotations = (g.rotation_free && !at_rest).then(|| {
            shapes
                .iter()
                .map(|th| {
                    let [yaw, roll, pitch] = [th[n], th[n + 1], th[n + 2]].map(|a| a * exaggeration);
                    body_quaternion(yaw, roll, pitch).map(|c| c as f32)
                })
                .collect()
        });
        let weights =
            times.iter().map(|&t| basis.weights(t).into_iter().map(|w| w as f32).collect::<Vec<f32>>()).collect();
        Ok(ViewScene {
            title: basis.title,
            body: body_mesh(g),
            wings,
            period: basis.period,
            times: times.into_iter().map(|t| t as f32).collect(),
            weights,
            rotations,
            exaggeration,
            peak_displacement: peak,
        })
    }

    /// The shape of wing `wing` at key `key`: rest positions plus the weighted targets, in
    /// the wing's own (unrotated) frame.
    pub fn wing_at_key(&self, wing: usize, key: usize) -> Vec<[f32; 3]> {
        let m = &self.wings[wing];
        let w = &self.weights[key];
        m.positions
            .iter()
            .enumerate()
            .map(|(v, p)| {
                let mut q = *p;
                for (t, wt) in m.targets.iter().zip(w) {
                    for (qc, tc) in q.iter_mut().zip(t[v]) {
                        *qc += wt * tc;
                    }
                }
                q
            })
            .collect()
    }

    /// How the deflections are scaled, in words (shown in the viewer and the file).
    pub fn exaggeration_note(&self) -> String {
        format!(
            "displacements and body angles x{} (true peak displacement {:.3e} m)",
            crate::output::format_f64(round_sig(self.exaggeration, 4)),
            self.peak_displacement
        )
    }
}

/// `v` rounded to `digits` significant digits.
fn round_sig(v: f64, digits: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let p = 10f64.powi(digits - 1 - v.abs().log10().floor() as i32);
    (v * p).round() / p
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rotates `v` by the quaternion `q`.
    fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
        let [x, y, z, w] = q;
        let t = [2.0 * (y * v[2] - z * v[1]), 2.0 * (z * v[0] - x * v[2]), 2.0 * (x * v[1] - y * v[0])];
        [
            v[0] + w * t[0] + (y * t[2] - z * t[1]),
            v[1] + w * t[1] + (z * t[0] - x * t[2]),
            v[2] + w * t[2] + (x * t[1] - y * t[0]),
        ]
    }

    fn matmul(a: [[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|r| a[r][0] * v[0] + a[r][1] * v[1] + a[r][2] * v[2])
    }

    #[test]
    fn the_body_box_faces_outward() {
        // the signed volume of a closed mesh is positive exactly when its triangles are
        // counter-clockwise seen from outside (glTF's front faces), and equals the box's
        let g = wing_models::bilinear("triangular").expect("built-in").parts.geometry;
        let mesh = body_mesh(&g);
        let p = |i: u32| mesh.positions[i as usize].map(f64::from);
        let volume: f64 = mesh
            .triangles
            .iter()
            .map(|t| {
                let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
                let cross = [b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]];
                (a[0] * cross[0] + a[1] * cross[1] + a[2] * cross[2]) / 6.0
            })
            .sum();
        let [w, l, h] = g.body.size;
        assert!((volume / (w * l * h) - 1.0).abs() < 1e-5, "signed volume {volume}, box {}", w * l * h);
    }

    #[test]
    fn quaternion_is_the_body_rotation_in_gltf_axes() {
        // oracle: R = Rz(a) Ry(b) Rx(c) as matrices in the body frame, then mapped to glTF axes
        let (a, b, c): (f64, f64, f64) = (0.3, -0.7, 1.1);
        let rz = [[a.cos(), -a.sin(), 0.0], [a.sin(), a.cos(), 0.0], [0.0, 0.0, 1.0]];
        let ry = [[b.cos(), 0.0, b.sin()], [0.0, 1.0, 0.0], [-b.sin(), 0.0, b.cos()]];
        let rx = [[1.0, 0.0, 0.0], [0.0, c.cos(), -c.sin()], [0.0, c.sin(), c.cos()]];
        let q = body_quaternion(a, b, c);
        for v in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.3, -0.2, 0.9]] {
            let want = to_gltf(matmul(rz, matmul(ry, matmul(rx, v))));
            let got = rotate(q, to_gltf(v));
            assert!(want.iter().zip(&got).all(|(a, b)| (a - b).abs() < 1e-12), "{v:?}: {want:?} vs {got:?}");
        }
    }

    #[test]
    fn axis_map_is_a_proper_rotation() {
        let (ex, ey, ez) = (to_gltf([1.0, 0.0, 0.0]), to_gltf([0.0, 1.0, 0.0]), to_gltf([0.0, 0.0, 1.0]));
        let cross = [ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2], ex[0] * ey[1] - ex[1] * ey[0]];
        assert_eq!(cross, ez);
        // up is +Y, forward (body +y) is +Z, right (body +x) is -X
        assert_eq!((ez, ey, ex), ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]));
    }

    #[test]
    fn rounding_keeps_significant_digits() {
        assert_eq!(round_sig(123.456, 4), 123.5);
        assert_eq!(round_sig(0.00123456, 2), 0.0012);
    }
}
