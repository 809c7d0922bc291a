//! Random but valid bilinear models (docs/model.md#the-bilinear-model) on test lattices,
//! for the gait solvers, the modes and the benchmarks: `J0` SPD, `K = T^T diag(k) T`,
//! `D` PSD, `Q_y` symmetric, mirror-symmetric coefficients when the lattice has two wings.
//!
//! - [`synthetic`]: dense random couplings on a small lattice ([`Synth`]);
//! - [`local_model`]: the sparsity pattern of a compiled model (local stencils, dense
//!   orientation rows, centre-of-mass coupling in the cores), for large lattices.

use crate::lattice::{lattice_geometry, LatticeSpec};
use crate::Rng;
use faer::Mat;
use wing_model::geometry::{BodyInfo, Geometry};
use wing_model::sparse::{ComMatrix, ComRows, Csc};
use wing_model::{BilinearModel, BilinearParts, ModelError};

/// Why [`local_model`] refused a geometry.
#[derive(Clone, Debug, PartialEq)]
pub enum LocalModelError {
    /// The body must be free: orientation and all three translation axes.
    BodyNotFree,
    /// The lattice must be two mirror-image wings.
    NotMirrorSymmetric,
    /// The assembled model was rejected.
    Model(ModelError),
}

impl std::fmt::Display for LocalModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LocalModelError::BodyNotFree => write!(f, "local_model needs a free body (rotation and three axes)"),
            LocalModelError::NotMirrorSymmetric => write!(f, "local_model needs a mirror-symmetric lattice"),
            LocalModelError::Model(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for LocalModelError {}

/// Options of a [`synthetic`] model.
#[derive(Clone, Copy, Debug)]
pub struct Synth {
    /// Two mirror-image wings (right, then left) instead of one right wing.
    pub two_wings: bool,
    /// Chordwise rows per wing.
    pub rows: usize,
    /// Masses per row.
    pub span: usize,
    /// Whether the orientation is free.
    pub rotation_free: bool,
    /// Seed of the coefficients.
    pub seed: u64,
    /// Rank of D (full when >= n_theta).
    pub d_rank: usize,
    /// Scale of Q_y relative to S.
    pub q_scale: f64,
    /// Make Q_y positive definite (drag grows with any shape): low frequencies become infeasible.
    pub q_definite: bool,
}

impl Default for Synth {
    fn default() -> Self {
        Synth {
            two_wings: true,
            rows: 3,
            span: 3,
            rotation_free: true,
            seed: 1,
            d_rank: usize::MAX,
            q_scale: 0.05,
            q_definite: false,
        }
    }
}

/// Spacing of the [`synthetic`] lattice, m (coarse: only the structure matters).
const SYNTH_SPACING: f64 = 0.1;
/// Point mass of the [`synthetic`] lattice, kg.
const SYNTH_MASS: f64 = 0.05;
/// Target speed of the [`synthetic`] models, m/s.
const SYNTH_SPEED: f64 = 0.3;

impl Synth {
    /// The lattice of these options: rectangular wings of `rows x span` masses, heave-free
    /// body on the forward axis only, spanwise joints stiffer than chordwise ones.
    pub fn geometry(&self) -> Geometry {
        let mut spec = LatticeSpec::with_spacing(self.span, self.rows, self.two_wings, SYNTH_SPACING);
        spec.w_b = 0.2;
        spec.t_w = SYNTH_MASS / (spec.rho * SYNTH_SPACING * SYNTH_SPACING);
        spec.k = 0.4;
        spec.k_chord = 0.25;
        spec.c_n = 0.3;
        spec.c_t = 0.01;
        spec.body_drag = [0.0, 0.1, 0.0];
        spec.rotation_free = self.rotation_free;
        spec.free_axes = [false, true, false];
        let mut g = lattice_geometry(&spec);
        // a light body with round inertias keeps the random models well conditioned
        g.body = BodyInfo { size: [0.2, 0.4, 0.1], mass: 1.0, inertia: [0.01; 3], drag: spec.body_drag };
        g
    }
}

fn dense_to_vec(m: &Mat<f64>) -> Vec<f64> {
    let mut v = vec![0.0; m.nrows() * m.ncols()];
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            v[i * m.ncols() + j] = m[(i, j)];
        }
    }
    v
}

/// The mirror representation on theta: `z_i -> z_mirror(i)`, yaw, roll -> -yaw, -roll, pitch -> pitch.
fn mirror_matrix(g: &Geometry) -> Option<Mat<f64>> {
    let map = g.mirror_map()?;
    let n = g.n_masses();
    let mut r = Mat::zeros(g.n_theta(), g.n_theta());
    for (i, &j) in map.iter().enumerate() {
        r[(i, j)] = 1.0;
    }
    if g.rotation_free {
        r[(n, n)] = -1.0;
        r[(n + 1, n + 1)] = -1.0;
        r[(n + 2, n + 2)] = 1.0;
    }
    Some(r)
}

/// `K = T^T diag(k) T` from the joint stencils, as triplets.
fn stiffness_triplets(g: &Geometry) -> Vec<(usize, usize, f64)> {
    let mut t = Vec::new();
    for j in &g.joints {
        for &(a, ca) in &j.stencil {
            for &(b, cb) in &j.stencil {
                t.push((a, b, j.stiffness * ca * cb));
            }
        }
    }
    t
}

/// `B`: one column per actuated joint, its stencil.
fn input_matrix(g: &Geometry) -> Csc {
    let actuated = g.actuated_joints();
    let mut bt = Vec::new();
    for (c, &j) in actuated.iter().enumerate() {
        for &(m, v) in &g.joints[j].stencil {
            bt.push((m, c, v));
        }
    }
    Csc::from_triplets(g.n_theta(), actuated.len(), &bt)
}

/// `mu_i = m_i / m_t` over theta (zero on the angles) and `m_t`.
fn mass_fractions(g: &Geometry) -> (Vec<f64>, f64) {
    let m_t = g.total_mass();
    let mut mu = vec![0.0; g.n_theta()];
    for (mi, m) in mu.iter_mut().zip(&g.masses) {
        *mi = m.mass / m_t;
    }
    (mu, m_t)
}

/// The dense random matrices of a [`synthetic`] model before the structured form.
struct DenseParts {
    j0: Mat<f64>,
    k: Mat<f64>,
    d: Mat<f64>,
    lam: Mat<f64>,
    q: Mat<f64>,
}

fn dense_parts(opts: &Synth, g: &Geometry) -> DenseParts {
    let n = g.n_masses();
    let nt = g.n_theta();
    let mut rng = Rng::new(opts.seed);
    let mut rand = |r: usize, c: usize, s: f64| Mat::from_fn(r, c, |_, _| s * rng.symmetric());
    let gj = rand(nt, nt, 0.02);
    let mut j0 = &gj * gj.transpose();
    for i in 0..nt {
        j0[(i, i)] += if i < n { g.masses[i].mass } else { 0.01 };
    }
    let mut k = Mat::<f64>::zeros(nt, nt);
    for (a, b, v) in stiffness_triplets(g) {
        k[(a, b)] += v;
    }
    let rank = opts.d_rank.min(nt);
    let hd = rand(nt, rank, 0.5);
    let mut d = &hd * hd.transpose();
    if rank >= nt {
        for i in 0..nt {
            d[(i, i)] += 0.05;
        }
    }
    let lam = rand(nt, nt, 1.0);
    let qr = rand(nt, nt, opts.q_scale);
    let q = if opts.q_definite {
        let mut q = &qr * qr.transpose();
        for i in 0..nt {
            q[(i, i)] += opts.q_scale;
        }
        q
    } else {
        Mat::from_fn(nt, nt, |i, j| 0.5 * (qr[(i, j)] + qr[(j, i)]))
    };
    let mut parts = DenseParts { j0, k, d, lam, q };
    if let Some(r) = mirror_matrix(g) {
        let sym = |m: &Mat<f64>| {
            let t = &r * m * &r;
            Mat::from_fn(nt, nt, |i, j| 0.5 * (m[(i, j)] + t[(i, j)]))
        };
        parts = DenseParts {
            j0: sym(&parts.j0),
            k: sym(&parts.k),
            d: sym(&parts.d),
            lam: sym(&parts.lam),
            q: sym(&parts.q),
        };
    }
    parts
}

/// A random valid bilinear model on the lattice of `opts` ([`Synth::geometry`]),
/// mirror-symmetrized when it has two wings. The forward axis is always free, so the
/// model is always valid.
pub fn synthetic(opts: Synth) -> BilinearModel {
    let g = opts.geometry();
    let n = g.n_masses();
    let nt = g.n_theta();
    let p = dense_parts(&opts, &g);
    let (mu, m_t) = mass_fractions(&g);
    // centre-of-mass coupling in the cores (row/column zeta): c mu mu^T and mu a^T, a^T mu
    // terms with mirror-invariant a, so that the structured path is exercised as in real models
    let a_vec: Vec<f64> = (0..nt)
        .map(|i| if i < n { 0.3 * (g.masses[i].row as f64 + 1.0) - 0.1 * g.masses[i].span_index as f64 } else { 0.0 })
        .collect();
    let with_com = |m: &Mat<f64>, c: f64, a: f64, b: f64| {
        let base = ComMatrix::from_dense(nt, &dense_to_vec(m));
        let mut t: Vec<(usize, usize, f64)> = base.core.iter().collect();
        t.push((nt, nt, c));
        for (i, &ai) in a_vec.iter().enumerate() {
            if ai != 0.0 {
                t.push((i, nt, a * ai));
                t.push((nt, i, b * ai));
            }
        }
        ComMatrix { core: Csc::from_triplets(nt + 1, nt + 1, &t) }
    };
    let q2 = Mat::from_fn(nt, nt, |i, j| 2.0 * p.q[(i, j)]);
    let parts = BilinearParts {
        name: "synthetic".into(),
        mu,
        m_t,
        v_y: SYNTH_SPEED,
        j0: with_com(&p.j0, 0.5, 0.0, 0.0),
        k: ComMatrix::from_dense(nt, &dense_to_vec(&p.k)),
        d: with_com(&p.d, 0.2, 0.0, 0.0),
        b: input_matrix(&g),
        l0: ComRows { core: Csc::zeros(nt + 1, 1) },
        l1: vec![with_com(&p.lam, 0.1, 0.7, -0.4)],
        r0: vec![0.5],
        r_grad: vec![vec![0.0; nt]],
        r_hess: vec![with_com(&q2, 0.0, 0.05, 0.05)],
        geometry: g,
    };
    BilinearModel::new(parts).expect("the synthetic lattice has the forward axis free")
}

/// Seed of [`local_model`]'s coefficients.
const LOCAL_SEED: u64 = 0x9E37_79B9_7F4A_7C15;
/// Reach of the local couplings, in lattice steps (a little over 2 so that rounding keeps 2).
const LOCAL_REACH: f64 = 2.01;
/// Index of `Q_yy` in the row-major 3 x 3 `Q(theta)` of a model with three free axes.
const QYY: usize = 4;
/// The constant forward drag `Q_yy(0)` of [`local_model`].
const LOCAL_FORWARD_DRAG: f64 = 0.24;
/// The target speed of [`local_model`], m/s.
const LOCAL_SPEED: f64 = 0.4;

/// Triplets of the cores of `J0`, `D`, `Lambda_y` and `Q_y` in [`local_model`].
#[derive(Default)]
struct LocalCores {
    j0: Vec<(usize, usize, f64)>,
    d: Vec<(usize, usize, f64)>,
    lam: Vec<(usize, usize, f64)>,
    q: Vec<(usize, usize, f64)>,
}

/// The mass-mass couplings of [`local_model`]: right-wing pairs within [`LOCAL_REACH`]
/// lattice steps and their mirror images.
fn local_mass_couplings(g: &Geometry, mirror: &[usize], rng: &mut Rng, cores: &mut LocalCores) {
    let n = g.n_masses();
    let d = g.wings[0].spacing;
    let near = |a: usize, b: usize| {
        let (pa, pb) = (g.masses[a].position, g.masses[b].position);
        let reach = LOCAL_REACH * d;
        g.masses[a].wing == g.masses[b].wing && (pa[0] - pb[0]).abs() <= reach && (pa[1] - pb[1]).abs() <= reach
    };
    let sym_push = |t: &mut Vec<(usize, usize, f64)>, a: usize, b: usize, v: f64, symmetric: bool| {
        let (ma, mb) = (mirror[a], mirror[b]);
        t.push((a, b, v));
        t.push((ma, mb, v));
        if symmetric && a != b {
            t.push((b, a, v));
            t.push((mb, ma, v));
        }
    };
    for a in (0..n).filter(|&a| g.masses[a].wing == 0) {
        for b in (a..n).filter(|&b| near(a, b)) {
            let m = g.masses[a].mass;
            let c = g.masses[a].c_n;
            if a == b {
                sym_push(&mut cores.j0, a, a, m * (1.0 + 0.1 * rng.uniform()), true);
                sym_push(&mut cores.d, a, a, c * (1.0 + 0.2 * rng.uniform()), true);
            } else {
                sym_push(&mut cores.d, a, b, -0.02 * c * rng.uniform(), true);
            }
            sym_push(&mut cores.lam, a, b, c * (rng.uniform() - 0.5), false);
            sym_push(&mut cores.lam, b, a, c * (rng.uniform() - 0.5), false);
            sym_push(&mut cores.q, a, b, 0.05 * c * (rng.uniform() - 0.5), true);
        }
    }
}

/// The orientation rows and columns of [`local_model`]: every mass couples to yaw, roll
/// and pitch through its lever arm; then the angles' own diagonal.
fn local_angle_couplings(g: &Geometry, mirror: &[usize], rng: &mut Rng, cores: &mut LocalCores) {
    let n = g.n_masses();
    // the sign of an angle under the mirror: yaw, roll -> -1, pitch -> +1
    let ang_sign = [-1.0, -1.0, 1.0];
    for a in (0..n).filter(|&a| g.masses[a].wing == 0) {
        let p = g.masses[a].position;
        let (m, c) = (g.masses[a].mass, g.masses[a].c_n);
        for (k, s) in ang_sign.iter().enumerate() {
            let lever = [p[1], p[0], p[0]][k];
            let row = n + k;
            for (t, v) in
                [(&mut cores.j0, m * lever * 0.3), (&mut cores.d, c * lever * 0.3), (&mut cores.q, 0.01 * c * lever)]
            {
                t.push((a, row, v));
                t.push((row, a, v));
                t.push((mirror[a], row, s * v));
                t.push((row, mirror[a], s * v));
            }
            let v1 = c * lever * (rng.uniform() - 0.5);
            let v2 = c * lever * (rng.uniform() - 0.5);
            cores.lam.extend([(a, row, v1), (row, a, v2), (mirror[a], row, s * v1), (row, mirror[a], s * v2)]);
        }
    }
    let r2 = |w: &dyn Fn(usize) -> f64| -> f64 {
        (0..n).map(|i| w(i) * (g.masses[i].position[0].powi(2) + g.masses[i].position[1].powi(2))).sum()
    };
    let sum_m: f64 = g.masses.iter().map(|m| m.mass).sum();
    let (m_r2, c_r2) = (r2(&|i| g.masses[i].mass), r2(&|i| g.masses[i].c_n));
    for k in 0..3 {
        cores.j0.push((n + k, n + k, g.body.inertia[k] + 2.0 * m_r2));
        cores.d.push((n + k, n + k, 2.0 * c_r2 + 0.01 * m_r2 / sum_m));
    }
}

/// A model on `geometry` (two mirror-image wings, free orientation and three free axes,
/// e.g. [`LatticeSpec::paper_triangle`]) with the compiled model's sparsity pattern:
/// per-mass local couplings, dense orientation rows and columns, centre-of-mass terms in
/// the cores; mirror-symmetric coefficients.
pub fn local_model(geometry: Geometry) -> Result<BilinearModel, LocalModelError> {
    let g = geometry;
    let n = g.n_masses();
    let nt = g.n_theta();
    if !(g.rotation_free && g.free_axes == [true; 3]) {
        return Err(LocalModelError::BodyNotFree);
    }
    let Some(mirror) = g.mirror_map() else {
        return Err(LocalModelError::NotMirrorSymmetric);
    };
    let mut rng = Rng::new(LOCAL_SEED);
    let mut cores = LocalCores::default();
    local_mass_couplings(&g, &mirror, &mut rng, &mut cores);
    local_angle_couplings(&g, &mirror, &mut rng, &mut cores);
    // centre-of-mass coupling in the cores: c mu mu^T for J0 and D (keeps them PSD), mu a^T for Lambda
    let (mu, m_t) = mass_fractions(&g);
    cores.j0.push((nt, nt, 0.1 * m_t));
    cores.d.push((nt, nt, 0.1 * g.masses[0].c_n * n as f64));
    for a in 0..n {
        let v = 0.1 * g.masses[a].c_n * (g.masses[a].position[1] / 0.1);
        cores.lam.extend([(a, nt, v), (nt, a, -v)]);
    }
    let core = |t: &[(usize, usize, f64)]| ComMatrix { core: Csc::from_triplets(nt + 1, nt + 1, t) };
    let q2: Vec<_> = cores.q.iter().map(|&(a, b, v)| (a, b, 2.0 * v)).collect();
    let nr = 3;
    let mut r0 = vec![0.0; nr * nr];
    r0[QYY] = LOCAL_FORWARD_DRAG;
    let parts = BilinearParts {
        name: "triangular-lattice".into(),
        mu,
        m_t,
        v_y: LOCAL_SPEED,
        j0: core(&cores.j0),
        k: core(&stiffness_triplets(&g)),
        d: core(&cores.d),
        b: input_matrix(&g),
        l0: ComRows { core: Csc::zeros(nt + 1, nr) },
        l1: vec![core(&[]), core(&cores.lam), core(&[])],
        r0,
        r_grad: vec![vec![0.0; nt]; nr * nr],
        r_hess: (0..nr * nr).map(|i| if i == QYY { core(&q2) } else { core(&[]) }).collect(),
        geometry: g,
    };
    BilinearModel::new(parts).map_err(LocalModelError::Model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn synthetic_models_are_mirror_symmetric_and_seeded() {
        let a = synthetic(Synth { seed: 3, ..Default::default() });
        let b = synthetic(Synth { seed: 3, ..Default::default() });
        let c = synthetic(Synth { seed: 4, ..Default::default() });
        assert_eq!(a.parts.j0, b.parts.j0);
        assert_ne!(a.parts.j0, c.parts.j0);
        assert!(a.parts.geometry.mirror_map().is_some());
        let single = synthetic(Synth { two_wings: false, ..Default::default() });
        assert!(single.parts.geometry.mirror_map().is_none());
    }

    #[test]
    fn local_model_needs_a_free_mirror_symmetric_body() {
        let tri = lattice_geometry(&LatticeSpec::paper_triangle(0.04));
        assert!(local_model(tri).is_ok());
        let mut one = LatticeSpec::paper_triangle(0.04);
        one.two_wings = false;
        assert!(local_model(lattice_geometry(&one)).is_err());
    }
}
