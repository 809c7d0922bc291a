//! Undamped natural modes, `(K - w^2 J0) x = 0` (docs/model.md#the-bilinear-model,
//! docs/model.md#paper-targets-and-calibration).
//!
//! `J0` is symmetric positive definite, so the generalized problem is reduced by its
//! Cholesky factor. Rigid modes (zero frequency) are counted by the number the model must
//! have (the three rotations of a rotation-free model, which `K` does not restrain) and
//! also detected with a relative threshold; both counts are reported. For a mirror-symmetric
//! model the problem is solved separately on the symmetric and the antisymmetric subspace of
//! theta (the model's symmetry makes `K` and `J0` block-diagonal there), so every mode is
//! cleanly one or the other even where frequencies coincide; the full problem is solved too
//! and must give the same frequencies.
//!
//! Above [`MAX_DENSE_THETA`] coordinates (and on request, [`lowest_modes`]) only the rigid
//! modes and the lowest few elastic ones are computed, by shift-invert Lanczos: the sparse
//! factorization of `K + s J0` (the bordered form of the gait solvers, so the centre-of-mass
//! coupling stays low rank) turns the lowest frequencies into the largest eigenvalues of
//! `(K + s J0)^{-1} J0`, which is self-adjoint in the `J0` inner product. Each mirror class
//! is solved on its own subspace, as in the dense path.

mod lowest;

pub use lowest::lowest_modes;

/// What a failed factorization of `J0` means: every mass and inertia is positive (the
/// compiler checks), so `J0` is positive definite and only rounding can make it fail.
const J0_ROUNDING: &str = "the inertia matrix J0 (its masses and inertias are positive, so this is rounding: they \
     span more orders of magnitude than double precision resolves; check the units of `mass` and `density`)";

use crate::bilinear::BilinearModel;
use crate::gait::linalg::{dense_real, gen_sym_eigen_real};
use crate::gait::system::{GaitError, Symmetry, MAX_DENSE_THETA};
use faer::Mat;
use serde::{Deserialize, Serialize};

/// Mirror class of a mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeClass {
    /// `z_left = z_right`, yaw = roll = 0.
    Symmetric,
    /// `z_left = -z_right`, pitch = 0.
    Antisymmetric,
}

/// One undamped mode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    /// Position in ascending frequency (0-based).
    pub index: usize,
    /// Angular frequency `w`, rad/s (0 for rigid modes).
    pub omega: f64,
    /// The eigenvalue `w^2` as computed (may be a rounding-level negative for rigid modes).
    pub omega_squared: f64,
    /// Frequency in Hz, `w / (2 pi)`.
    pub hertz: f64,
    /// Whether it is one of the expected rigid modes (counted, not thresholded).
    pub rigid: bool,
    /// Mirror class (mirror-symmetric models).
    pub class: Option<ModeClass>,
    /// Symmetric fraction of `sum z_i^2` of the shape (of the angles, pitch vs yaw+roll, when
    /// the masses do not move).
    pub symmetric_fraction: Option<f64>,
    /// The mode shape over theta, scaled so that its largest entry (masses, or angles when
    /// the masses do not move) is +1.
    pub shape: Vec<f64>,
}

/// All natural modes of a model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModesResult {
    /// Model name.
    pub model: String,
    /// Number of theta coordinates (= number of modes; `modes` holds fewer when `lowest_only`).
    pub n_theta: usize,
    /// Rigid modes the model must have: 3 for rotation-free models (yaw, roll, pitch), else 0.
    pub rigid_expected: usize,
    /// Modes with `|w^2| <= 1e-9 max w^2` (should equal `rigid_expected`).
    pub rigid_detected: usize,
    /// Whether the modes were computed per mirror subspace.
    pub mirror_symmetric: bool,
    /// `max |w^2_full - w^2_subspaces| / max w^2`: agreement of the full and split problems.
    pub split_check: Option<f64>,
    /// The modes, ascending in `w^2` (rigid ones first).
    pub modes: Vec<Mode>,
    /// `Some(count)` when only the rigid modes and the lowest `count` elastic ones were
    /// computed (shift-invert Lanczos: models above the dense limit, or [`lowest_modes`]);
    /// `None` when all `n_theta` modes were.
    #[serde(default)]
    pub lowest_only: Option<usize>,
}

impl ModesResult {
    /// The elastic (non-rigid) modes, ascending.
    pub fn elastic(&self) -> impl Iterator<Item = &Mode> {
        self.modes.iter().filter(|m| !m.rigid)
    }

    /// The lowest non-rigid frequency (the calibration target of docs/model.md#paper-targets-and-calibration).
    pub fn first_elastic_omega(&self) -> Option<f64> {
        self.elastic().next().map(|m| m.omega)
    }
}

/// Relative tolerance of shape entries: ties for the largest entry, and "the masses do not move".
const SHAPE_TOL: f64 = 1e-9;
/// Eigenvalues `w^2` below this fraction of the largest are rigid-body (zero-frequency) modes.
const RIGID_TOL: f64 = 1e-9;

/// Scales `x` so that its largest-magnitude mass entry (or angle entry when the masses do
/// not move) is +1.
fn normalize_shape(x: &mut [f64], n_masses: usize) {
    let pick = |r: std::ops::Range<usize>, x: &[f64]| {
        r.clone()
            .map(|i| (i, x[i].abs()))
            .fold((usize::MAX, 0.0f64), |a, b| if b.1 > a.1 * (1.0 + SHAPE_TOL) { b } else { a })
    };
    let norm: f64 = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let (mut i, mut a) = pick(0..n_masses, x);
    if a <= SHAPE_TOL * norm {
        let (j, b) = pick(n_masses..x.len(), x);
        i = j;
        a = b;
    }
    if i != usize::MAX && a > 0.0 {
        let s = x[i];
        for v in x.iter_mut() {
            *v /= s;
        }
    }
}

fn symmetric_fraction(sym: &Symmetry, x: &[f64], n_masses: usize) -> Option<f64> {
    let (mut total, mut s) = (0.0, 0.0);
    for (i, &j) in sym.mass_mirror.iter().enumerate() {
        total += x[i] * x[i];
        s += 0.25 * (x[i] + x[j]).powi(2);
    }
    let norm: f64 = x.iter().map(|v| v * v).sum();
    // the masses carry a share of the squared norm above the rounding floor
    if total > SHAPE_TOL * SHAPE_TOL * norm {
        return Some(s / total);
    }
    if x.len() >= n_masses + 3 {
        let (yaw, roll, pitch) = (x[n_masses], x[n_masses + 1], x[n_masses + 2]);
        let t = yaw * yaw + roll * roll + pitch * pitch;
        if t > 0.0 {
            return Some(pitch * pitch / t);
        }
    }
    None
}

/// `(w^2, rigid, class, shape)` of a computed mode, before numbering.
type FoundMode = (f64, bool, Option<ModeClass>, Vec<f64>);

/// The counts and checks of a [`ModesResult`] besides its modes.
struct ModeCounts {
    rigid_expected: usize,
    rigid_detected: usize,
    split_check: Option<f64>,
    lowest_only: Option<usize>,
}

/// The result of the sorted `list`: numbered [`Mode`]s with normalized shapes.
fn modes_result(
    model: &BilinearModel,
    symmetry: Option<&Symmetry>,
    list: Vec<FoundMode>,
    c: ModeCounts,
) -> ModesResult {
    let nm = model.n_masses();
    let modes = list
        .into_iter()
        .enumerate()
        .map(|(index, (w2, rigid, class, mut shape))| {
            normalize_shape(&mut shape, nm);
            let omega = if rigid { 0.0 } else { w2.max(0.0).sqrt() };
            Mode {
                index,
                omega,
                omega_squared: w2,
                hertz: omega / (2.0 * std::f64::consts::PI),
                rigid,
                class,
                symmetric_fraction: symmetry.and_then(|s| symmetric_fraction(s, &shape, nm)),
                shape,
            }
        })
        .collect();
    ModesResult {
        model: model.parts.name.clone(),
        n_theta: model.n_theta(),
        rigid_expected: c.rigid_expected,
        rigid_detected: c.rigid_detected,
        mirror_symmetric: symmetry.is_some(),
        split_check: c.split_check,
        modes,
        lowest_only: c.lowest_only,
    }
}

/// Elastic modes [`natural_modes`] computes for a model above [`MAX_DENSE_THETA`] coordinates.
pub const SPARSE_MODE_COUNT: usize = 12;

/// Natural modes of `model` from `(K - w^2 J0) x = 0`: all of them up to
/// [`MAX_DENSE_THETA`] coordinates, the rigid and the lowest [`SPARSE_MODE_COUNT`] elastic
/// ones above (see [`lowest_modes`]).
pub fn natural_modes(model: &BilinearModel) -> Result<ModesResult, GaitError> {
    if model.n_theta() > MAX_DENSE_THETA {
        return lowest_modes(model, SPARSE_MODE_COUNT);
    }
    dense_modes(model)
}

/// All natural modes by dense generalized eigendecompositions.
fn dense_modes(model: &BilinearModel) -> Result<ModesResult, GaitError> {
    let g = &model.parts.geometry;
    let n = model.n_theta();
    if n > crate::gait::system::MAX_DENSE_THETA {
        return Err(GaitError::InvalidArgument(format!(
            "the model has {n} coordinates; the modal solver is dense and supports at most {} \
             (use a coarser lattice spacing)",
            crate::gait::system::MAX_DENSE_THETA
        )));
    }
    let j0 = dense_real(model, &model.parts.j0);
    let k = dense_real(model, &model.parts.k);
    let j0 = Mat::from_fn(n, n, |i, j| 0.5 * (j0[(i, j)] + j0[(j, i)]));
    let k = Mat::from_fn(n, n, |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
    let full = gen_sym_eigen_real(&k, &j0, "J0").map_err(|_| GaitError::NotPositiveDefinite(J0_ROUNDING.into()))?;
    let rigid_expected = if g.rotation_free { 3 } else { 0 };
    let lmax = full.values.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let rigid_detected = full.values.iter().filter(|v| v.abs() <= RIGID_TOL * lmax).count();
    let symmetry = Symmetry::of(g).ok();
    // (w^2, rigid, class, shape) in ascending w^2
    let mut list: Vec<FoundMode> = Vec::with_capacity(n);
    let mut split_check = None;
    match &symmetry {
        Some(sym) => {
            let mut split_values = Vec::with_capacity(n);
            let bases = sym.bases("the dense natural modes")?;
            for (basis, class, rigid_count) in [
                (&bases.theta_sym, ModeClass::Symmetric, if g.rotation_free { 1 } else { 0 }),
                (&bases.theta_anti, ModeClass::Antisymmetric, if g.rotation_free { 2 } else { 0 }),
            ] {
                if basis.ncols() == 0 {
                    continue;
                }
                let ks = basis.transpose() * &k * basis;
                let js = basis.transpose() * &j0 * basis;
                let ks = Mat::from_fn(ks.nrows(), ks.ncols(), |i, j| 0.5 * (ks[(i, j)] + ks[(j, i)]));
                let js = Mat::from_fn(js.nrows(), js.ncols(), |i, j| 0.5 * (js[(i, j)] + js[(j, i)]));
                let e = gen_sym_eigen_real(&ks, &js, "J0 on a mirror subspace")
                    .map_err(|_| GaitError::NotPositiveDefinite(J0_ROUNDING.into()))?;
                let x = basis * &e.vectors;
                for (c, &v) in e.values.iter().enumerate() {
                    split_values.push(v);
                    list.push((v, c < rigid_count, Some(class), (0..n).map(|i| x[(i, c)]).collect()));
                }
            }
            split_values.sort_by(f64::total_cmp);
            let d = full.values.iter().zip(&split_values).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            split_check = Some(if lmax > 0.0 { d / lmax } else { d });
        }
        None => {
            for c in 0..n {
                list.push((full.values[c], c < rigid_expected, None, (0..n).map(|i| full.vectors[(i, c)]).collect()));
            }
        }
    }
    // rigid modes first (they are the lowest by construction), then ascending w^2
    list.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.total_cmp(&b.0)));
    let counts = ModeCounts { rigid_expected, rigid_detected, split_check, lowest_only: None };
    Ok(modes_result(model, symmetry.as_ref(), list, counts))
}

#[cfg(test)]
mod tests {
    use super::lowest::dot;
    use super::*;
    use faer::linalg::solvers::Solve;
    use wing_testkit::{synthetic, Synth};

    fn check_modes(model: &BilinearModel, r: &ModesResult) {
        let n = model.n_theta();
        let j0 = dense_real(model, &model.parts.j0);
        let k = dense_real(model, &model.parts.k);
        let kscale = k.norm_max();
        assert_eq!(r.modes.len(), n);
        for m in &r.modes {
            let x = Mat::from_fn(n, 1, |i, _| m.shape[i]);
            let res = (&k * &x - (&j0 * &x) * m.omega_squared).norm_max();
            assert!(res < 1e-9 * kscale * x.norm_max(), "mode {}: residual {res}", m.index);
        }
        for w in r.modes.windows(2) {
            assert!(w[0].rigid >= w[1].rigid);
            if w[0].rigid == w[1].rigid {
                assert!(w[0].omega_squared <= w[1].omega_squared);
            }
        }
    }

    #[test]
    fn modes_of_a_mirror_symmetric_free_body() {
        let model = synthetic(Synth { seed: 4, ..Default::default() });
        let r = natural_modes(&model).expect("modes");
        check_modes(&model, &r);
        assert_eq!(r.rigid_expected, 3);
        assert_eq!(r.rigid_detected, 3);
        assert!(r.mirror_symmetric);
        assert!(r.split_check.expect("split") < 1e-10);
        let nm = model.n_masses();
        for m in &r.modes {
            let fs = m.symmetric_fraction.expect("classified");
            match m.class.expect("class") {
                ModeClass::Symmetric => assert!((fs - 1.0).abs() < 1e-10),
                ModeClass::Antisymmetric => assert!(fs < 1e-10),
            }
            if m.rigid {
                // K does not restrain the rotations, and only them: rigid modes move no mass
                assert!(m.shape[..nm].iter().all(|v| v.abs() < 1e-9));
                assert_eq!(m.omega, 0.0);
            } else {
                assert!(m.omega > 0.0);
            }
        }
        let rigid: Vec<_> = r.modes.iter().filter(|m| m.rigid).map(|m| m.class).collect();
        assert_eq!(rigid.iter().filter(|c| **c == Some(ModeClass::Symmetric)).count(), 1);
        assert!(r.first_elastic_omega().expect("elastic") > 0.0);
        assert!(serde_json::to_string(&r).is_ok());
    }

    /// The shift-invert Lanczos modes equal the dense ones: frequencies to 1e-10 relative
    /// to the largest computed, shapes to 1e-8 (same class, same normalization).
    fn check_lowest_against_dense(model: &BilinearModel, count: usize) {
        let dense = dense_modes(model).expect("dense modes");
        let sparse = lowest_modes(model, count).expect("sparse modes");
        assert_eq!(sparse.lowest_only, Some(count));
        let n_rigid = dense.modes.iter().filter(|m| m.rigid).count();
        assert_eq!(sparse.modes.len(), (n_rigid + count).min(dense.modes.len()));
        assert_eq!(sparse.rigid_detected, dense.rigid_detected);
        let scale = sparse.modes.last().expect("modes").omega_squared;
        // rigid modes: the same number per class (their order is rounding noise)
        let rigid_classes = |r: &ModesResult| {
            let mut c: Vec<String> = r.modes.iter().filter(|m| m.rigid).map(|m| format!("{:?}", m.class)).collect();
            c.sort();
            c
        };
        assert_eq!(rigid_classes(&sparse), rigid_classes(&dense));
        // elastic modes class by class (across classes frequencies can coincide, and their
        // order is then rounding noise): each class's list is a prefix of the dense one's
        for class in [None, Some(ModeClass::Symmetric), Some(ModeClass::Antisymmetric)] {
            let of = |r: &ModesResult| r.elastic().filter(|m| m.class == class).cloned().collect::<Vec<_>>();
            let (a_list, b_list) = (of(&sparse), of(&dense));
            assert!(a_list.len() <= b_list.len());
            for (a, b) in a_list.iter().zip(&b_list) {
                let d = (a.omega_squared - b.omega_squared).abs() / scale;
                assert!(d < 1e-10, "mode {}: w^2 {} vs {} ({d:e})", a.index, a.omega_squared, b.omega_squared);
                // the shape lies in the dense eigenspace of its frequency (a cluster where
                // frequencies nearly coincide, as on a fore-aft symmetric rectangle)
                let cluster: Vec<&Mode> =
                    b_list.iter().filter(|m| (m.omega_squared - a.omega_squared).abs() <= 1e-6 * scale).collect();
                let k = cluster.len();
                let g = Mat::from_fn(k, k, |i, j| dot(&cluster[i].shape, &cluster[j].shape));
                let rhs = Mat::from_fn(k, 1, |i, _| dot(&cluster[i].shape, &a.shape));
                let c = g.partial_piv_lu().solve(&rhs);
                let mut r = a.shape.clone();
                for (i, m) in cluster.iter().enumerate() {
                    for (ri, vi) in r.iter_mut().zip(&m.shape) {
                        *ri -= c[(i, 0)] * vi;
                    }
                }
                let rel = (dot(&r, &r) / dot(&a.shape, &a.shape)).sqrt();
                assert!(
                    rel < 1e-8,
                    "{} mode {} ({class:?}, w^2 {}): {rel:e} of the shape is outside the dense eigenspace",
                    model.parts.name,
                    a.index,
                    a.omega_squared
                );
            }
        }
        // and the lowest frequencies over all classes agree in order
        for (a, b) in sparse.elastic().zip(dense.elastic()) {
            let d = (a.omega_squared - b.omega_squared).abs() / scale;
            assert!(d < 1e-10, "mode {}: w^2 {} vs {} ({d:e})", a.index, a.omega_squared, b.omega_squared);
        }
    }

    #[test]
    fn lowest_modes_equal_the_dense_ones_on_random_models() {
        for seed in [3, 4, 9] {
            check_lowest_against_dense(&synthetic(Synth { seed, ..Default::default() }), 6);
        }
        let single = synthetic(Synth { two_wings: false, rotation_free: false, seed: 6, ..Default::default() });
        check_lowest_against_dense(&single, 5);
    }

    #[test]
    fn lowest_modes_equal_the_dense_ones_on_the_paper_models() {
        for name in wing_models::names() {
            let model = wing_models::bilinear(name).expect("built-in model");
            check_lowest_against_dense(&model, 12);
        }
    }

    #[test]
    fn modes_of_a_fixed_single_wing() {
        let model = synthetic(Synth { two_wings: false, rotation_free: false, seed: 6, ..Default::default() });
        let r = natural_modes(&model).expect("modes");
        check_modes(&model, &r);
        assert_eq!(r.rigid_expected, 0);
        assert_eq!(r.rigid_detected, 0);
        assert!(!r.mirror_symmetric);
        assert!(r.modes.iter().all(|m| m.class.is_none() && !m.rigid && m.omega > 0.0));
    }
}
