//! The rigid and the lowest elastic natural modes at any size, by shift-invert Lanczos on
//! the sparse factorization of `K + s J0` (see the parent module's documentation).

use super::{modes_result, FoundMode, ModeClass, ModeCounts, ModesResult, RIGID_TOL};
use crate::bilinear::BilinearModel;
use crate::gait::lanczos::lanczos;
use crate::gait::linalg::pseudo_random_vector;
use crate::gait::sparse_op::{Pencil, SparseSystem};
use crate::gait::system::{GaitError, SparseBasis, Symmetry};
use faer::{c64, Mat};

/// A Ritz pair is accepted when `|K x - w^2 J0 x|` is at most this fraction of
/// `max|K_ij| |x| + (|w^2| + s) |J0 x|` (the first term is the scale of `K x` also for rigid
/// modes, where `K x = 0`, as in the dense check).
const LANCZOS_MODE_TOL: f64 = 1e-11;
/// Largest Lanczos basis tried before giving up.
const MAX_LANCZOS_BASIS: usize = 1200;
/// The shift of the first attempt, (rad/s)^2; a second attempt shifts to the lowest
/// elastic `w^2` the first one found.
const FIRST_SHIFT: f64 = 1.0;

/// The rigid modes and the lowest `count` elastic modes of `model`, at any size, by
/// shift-invert Lanczos on each mirror class (see the module documentation). The result
/// has `lowest_only = Some(count)` and no `split_check`; rigid modes are detected relative
/// to the largest computed `w^2`.
pub fn lowest_modes(model: &BilinearModel, count: usize) -> Result<ModesResult, GaitError> {
    let g = &model.parts.geometry;
    let n = model.n_theta();
    if n == 0 {
        return Err(GaitError::InvalidArgument("the model has no coordinates".into()));
    }
    let sparse = SparseSystem::new(model)?;
    let symmetry = Symmetry::of(g).ok();
    let rigid_expected = if g.rotation_free { 3 } else { 0 };
    // the rigid modes are the free rotations, which K does not restrain: the orientation
    // angles' coordinates (pitch symmetric, yaw and roll antisymmetric, as in
    // `Symmetry::of`). They are taken exactly and deflated from the Lanczos runs, which
    // then look for elastic modes only (a repeated rigid frequency would otherwise be found
    // only through rounding).
    let nm = model.n_masses();
    let angles = |list: &[usize]| -> Vec<usize> {
        if g.rotation_free {
            list.iter().map(|a| nm + a).collect()
        } else {
            Vec::new()
        }
    };
    let classes: Vec<(Option<ModeClass>, Vec<usize>, Option<&SparseBasis>)> = match &symmetry {
        Some(sym) => vec![
            (Some(ModeClass::Symmetric), angles(&[2]), Some(&sym.theta_sym_cols)),
            (Some(ModeClass::Antisymmetric), angles(&[0, 1]), Some(&sym.theta_anti_cols)),
        ],
        None => vec![(None, angles(&[0, 1, 2]), None)],
    };
    let mu = &model.parts.mu;
    let j0 = |x: &[f64]| model.parts.j0.mul_vec(mu, x);
    let k = |x: &[f64]| model.parts.k.mul_vec(mu, x);
    let k_scale = model.parts.k.core.iter().fold(0.0f64, |a, (_, _, v)| a.max(v.abs()));
    let nrm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
    // J0-orthonormal rigid shapes of each class, checked to be null vectors of K
    let mut rigid_shapes: Vec<Vec<(Vec<f64>, Vec<f64>)>> = Vec::with_capacity(classes.len());
    for (_, coords, _) in &classes {
        let mut shapes: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
        for &c in coords {
            let mut x = vec![0.0; n];
            x[c] = 1.0;
            for _ in 0..2 {
                for (q, jq) in &shapes {
                    let a = dot(jq, &x);
                    for (xi, qi) in x.iter_mut().zip(q) {
                        *xi -= a * qi;
                    }
                }
            }
            let jx = j0(&x);
            let norm = dot(&x, &jx).sqrt();
            if !(norm > 0.0 && norm.is_finite()) {
                return Err(GaitError::NotPositiveDefinite("the inertia matrix J0 on the orientation angles".into()));
            }
            let (x, jx): (Vec<f64>, Vec<f64>) =
                (x.iter().map(|v| v / norm).collect(), jx.iter().map(|v| v / norm).collect());
            if nrm(&k(&x)) > LANCZOS_MODE_TOL * (k_scale * nrm(&x) + FIRST_SHIFT * nrm(&jx)) {
                return Err(GaitError::InvalidArgument(
                    "the stiffness K restrains an orientation angle, so the rigid modes are not the free rotations; \
                     the sparse modal solver needs them to be (use a model of at most 4096 coordinates)"
                        .into(),
                ));
            }
            shapes.push((x, jx));
        }
        rigid_shapes.push(shapes);
    }
    let mut shift = FIRST_SHIFT;
    let mut found: Option<Vec<FoundMode>> = None;
    for _attempt in 0..2 {
        let fac = sparse
            .factor_pencil(Pencil::shifted_stiffness(shift))
            .map_err(|_| GaitError::NotPositiveDefinite(format!("K + {shift} J0 (the shifted modal operator)")))?;
        let solve = |x: &mut [f64]| {
            let mut z: Vec<c64> = x.iter().map(|&v| c64::new(v, 0.0)).collect();
            fac.solve(&mut z);
            for (a, b) in x.iter_mut().zip(&z) {
                *a = b.re;
            }
        };
        let mut all = Vec::new();
        let mut ok = true;
        for ((class, _, basis), rigid) in classes.iter().zip(&rigid_shapes) {
            for (x, _) in rigid {
                all.push((0.0, true, *class, x.clone()));
            }
            let dim = basis.map_or(n, |b| b.len()).saturating_sub(rigid.len());
            let wanted = count.min(dim);
            if wanted == 0 {
                continue;
            }
            // onto the class, J0-orthogonal to its rigid shapes
            let project = |x: &mut [f64]| {
                if let Some(cols) = basis {
                    let mut out = vec![0.0; x.len()];
                    for col in cols.iter() {
                        let a: f64 = col.iter().map(|&(i, v)| v * x[i]).sum();
                        for &(i, v) in col {
                            out[i] += a * v;
                        }
                    }
                    x.copy_from_slice(&out);
                }
                for (q, jq) in rigid {
                    let a = dot(jq, x);
                    for (xi, qi) in x.iter_mut().zip(q) {
                        *xi -= a * qi;
                    }
                }
            };
            let problem = ShiftInvert { n, dim, shift, k_scale, j0: &j0, k: &k, solve: &solve, project: &project };
            match problem.lowest(wanted) {
                Some(pairs) => {
                    for (w2, x) in pairs {
                        all.push((w2, false, *class, x));
                    }
                }
                None => ok = false,
            }
        }
        if ok {
            found = Some(all);
            break;
        }
        // shift to the lowest elastic frequency found, where the wanted ones separate best
        let lowest_elastic = all.iter().filter(|m| !m.1).map(|m| m.0).fold(f64::INFINITY, f64::min);
        if !(lowest_elastic.is_finite() && lowest_elastic > 0.0) {
            break;
        }
        shift = lowest_elastic;
    }
    let mut list = found.ok_or(GaitError::EigenFailed)?;
    // rigid modes first, then ascending w^2; the lowest `count` elastic ones over the classes
    list.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.total_cmp(&b.0)));
    let n_rigid = list.iter().filter(|m| m.1).count();
    list.truncate(n_rigid + count);
    let lmax = list.iter().fold(0.0f64, |a, m| a.max(m.0.abs()));
    let rigid_detected = list.iter().filter(|m| m.0.abs() <= RIGID_TOL * lmax).count();
    let counts = ModeCounts { rigid_expected, rigid_detected, split_check: None, lowest_only: Some(count) };
    Ok(modes_result(model, symmetry.as_ref(), list, counts))
}

/// One shift-invert Lanczos problem: `T = (K + s J0)^{-1} J0` on a mirror class of dimension
/// `dim` (`project` is the orthogonal projector on it, which `T` commutes with).
struct ShiftInvert<'a> {
    n: usize,
    dim: usize,
    shift: f64,
    /// Largest stored entry of `K`: the scale of `K x` (rigid modes have `K x = 0`).
    k_scale: f64,
    j0: &'a dyn Fn(&[f64]) -> Vec<f64>,
    k: &'a dyn Fn(&[f64]) -> Vec<f64>,
    solve: &'a dyn Fn(&mut [f64]),
    project: &'a dyn Fn(&mut [f64]),
}

/// `x . y`.
pub(super) fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

impl ShiftInvert<'_> {
    /// The `wanted` lowest `(w^2, x)` pairs, ascending, each meeting [`LANCZOS_MODE_TOL`];
    /// `None` when even the largest basis does not get them.
    fn lowest(&self, wanted: usize) -> Option<Vec<(f64, Vec<f64>)>> {
        let mut m = (2 * wanted).max(wanted + 30).min(self.dim);
        loop {
            if let Some(pairs) = self.run(m, wanted) {
                return Some(pairs);
            }
            if m >= self.dim.min(MAX_LANCZOS_BASIS) {
                return None;
            }
            m = (2 * m).min(self.dim).min(MAX_LANCZOS_BASIS);
        }
    }

    /// `m` Lanczos steps in the `J0` inner product ([`lanczos`]: full reorthogonalization),
    /// then the Ritz pairs and their true residuals.
    fn run(&self, m: usize, wanted: usize) -> Option<Vec<(f64, Vec<f64>)>> {
        let start: Vec<f64> = pseudo_random_vector(self.n, 0x6d6f646573).iter().map(|z| z.re).collect();
        // (K + s J0)^{-1} J0 q, from the J0 q the run keeps
        let op = |_q: &[f64], jq: &[f64]| -> Vec<f64> {
            let mut r = jq.to_vec();
            (self.solve)(&mut r);
            r
        };
        let krylov = lanczos(m, start, &op, self.j0, self.project).ok()?;
        let steps = krylov.steps;
        let t = Mat::from_fn(steps, steps, |i, j| krylov.t[i][j]);
        let eig = t.self_adjoint_eigen(faer::Side::Lower).ok()?;
        let (vals, vecs) = (eig.S(), eig.U());
        let mut pairs = Vec::with_capacity(wanted);
        // descending Ritz values theta = 1 / (w^2 + s): the lowest frequencies first
        for c in (0..steps).rev().take(wanted) {
            let theta = vals[c];
            if theta.is_nan() || theta <= 0.0 {
                return None;
            }
            let x = krylov.combine(|i| vecs[(i, c)]);
            let w2 = 1.0 / theta - self.shift;
            let (kx, jx) = ((self.k)(&x), (self.j0)(&x));
            let res: f64 = kx.iter().zip(&jx).map(|(a, b)| (a - w2 * b).powi(2)).sum::<f64>().sqrt();
            let nrm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
            let scale = self.k_scale * nrm(&x) + (w2.abs() + self.shift) * nrm(&jx);
            if res.is_nan() || res > LANCZOS_MODE_TOL * scale {
                return None;
            }
            pairs.push((w2, x));
        }
        (pairs.len() == wanted).then_some(pairs)
    }
}
