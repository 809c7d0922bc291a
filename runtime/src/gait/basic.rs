//! The basic gait (8), paper section 3.2, on the shape coordinates only (docs/model.md#the-basic-gait):
//! the shape maximizing the thrust-to-curvature ratio, `(j S) th = lambda Y_c th`.

use super::lanczos::{lanczos, Start};
use super::linalg::{cdot, cnorm, gen_herm_eigen, pseudo_random_vector};
use super::result::phase_reference;
use super::system::{DenseMatrices, GaitError, GaitSystem};
use crate::factor::cholesky::OrderedCholesky;
use faer::sparse::{SparseColMat, Triplet};
use faer::{c64, Mat};
use serde::{Deserialize, Serialize};

/// The basic gait: the top eigenpair of `(j S_zz) th = lambda Y_c th`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BasicGait {
    /// `lambda_o`, the largest eigenvalue; the ratio at frequency `w` is `w lambda_o`.
    pub lambda_o: f64,
    /// The shape `th_o` over the masses, largest entry exactly 1 (global phase of docs/model.md#reporting-conventions).
    pub shape: Vec<c64>,
    /// `th_o^H Y_c th_o` (curvature form of the normalized shape).
    pub curvature_form: f64,
    /// `th_o^H Q_y th_o` over the masses (the speed-dependent drag of the shape).
    pub drag_form: f64,
    /// Frequency below which `th_o^H (S(w) - v_y Q_y) th_o <= 0`, so that no amplitude of this
    /// shape reaches `v_y` (0 when every `w > 0` works).
    pub min_omega: f64,
    /// `||j S th - lambda Y_c th|| / (|lambda| ||Y_c th||)`.
    pub eigen_residual: f64,
}

impl BasicGait {
    /// Thrust-to-curvature ratio `w lambda_o` at frequency `w`.
    pub fn ratio(&self, w: f64) -> f64 {
        w * self.lambda_o
    }

    /// The amplitude scale `s` with `s^2 = 2 a_y v_y / th_o^H (S(w) - v_y Q_y) th_o`;
    /// `None` when the denominator is not positive (w at or below [`BasicGait::min_omega`]).
    pub fn scale_at(&self, sys: &GaitSystem, w: f64) -> Option<f64> {
        let den = w * self.lambda_o * self.curvature_form - sys.v_y * self.drag_form;
        if den > 0.0 {
            Some((2.0 * sys.a_y * sys.v_y / den).sqrt())
        } else {
            None
        }
    }

    /// `s th_o` padded with zero orientation angles (length `n_theta`): the gait swimming at `v_y`.
    pub fn theta_at(&self, sys: &GaitSystem, w: f64) -> Option<Vec<c64>> {
        let s = self.scale_at(sys, w)?;
        let mut th: Vec<c64> = self.shape.iter().map(|x| x * s).collect();
        th.resize(sys.n_theta, c64::new(0.0, 0.0));
        Some(th)
    }
}

/// Computes the basic gait of `sys`: `Y_c` is reduced by its Cholesky factor (dense), or
/// above the dense limit the top eigenpair comes from Lanczos in the `Y_c` inner product on
/// a sparse Cholesky factorization of `Y_c` (docs/scale.md). Errors when `Y_c` is singular (a
/// lattice where some shape has no curvature at any joint) or when no shape produces thrust
/// (`S_zz = 0`).
pub fn basic_gait(sys: &GaitSystem) -> Result<BasicGait, GaitError> {
    let n = sys.n_masses;
    if n == 0 {
        return Err(GaitError::InvalidArgument("the model has no masses".into()));
    }
    let Some(m) = sys.dense.as_ref() else {
        return sparse_basic_gait(sys);
    };
    let js = Mat::from_fn(n, n, |i, j| c64::new(0.0, m.s[(i, j)]));
    let yc = Mat::from_fn(n, n, |i, j| c64::new(m.y_c[(i, j)], 0.0));
    let e = gen_herm_eigen(&js, &yc, "Y_c").map_err(|_| singular_curvature())?;
    let lambda_o = e.values[n - 1];
    if lambda_o.is_nan() || lambda_o <= 0.0 {
        return Err(no_thrust());
    }
    let raw: Vec<c64> = (0..n).map(|i| e.vectors[(i, n - 1)]).collect();
    Ok(BasicGait::with_ratio(sys, &DenseForms(m), &raw, lambda_o))
}

fn singular_curvature() -> GaitError {
    GaitError::NotPositiveDefinite(
        "the curvature matrix Y_c = T_c^T T_c (some shape bends no joint, so the ratio is unbounded)".into(),
    )
}

fn no_thrust() -> GaitError {
    GaitError::InvalidArgument(
        "no shape produces thrust: S = (Lambda - Lambda^T)/2 vanishes on the shape coordinates".into(),
    )
}

/// The three forms over the masses a basic gait is measured with: `j S_zz z`, `Y_c z`, `Q_zz z`.
trait ShapeForms {
    fn js(&self, z: &[c64]) -> Vec<c64>;
    fn yc(&self, z: &[c64]) -> Vec<c64>;
    fn qz(&self, z: &[c64]) -> Vec<c64>;
}

/// The forms from the dense matrices.
struct DenseForms<'a>(&'a DenseMatrices);

fn dense_mv(n: usize, z: &[c64], a: impl Fn(usize, usize) -> c64) -> Vec<c64> {
    (0..n).map(|i| (0..n).map(|j| a(i, j) * z[j]).sum()).collect()
}

impl ShapeForms for DenseForms<'_> {
    fn js(&self, z: &[c64]) -> Vec<c64> {
        dense_mv(z.len(), z, |i, j| c64::new(0.0, self.0.s[(i, j)]))
    }
    fn yc(&self, z: &[c64]) -> Vec<c64> {
        dense_mv(z.len(), z, |i, j| c64::new(self.0.y_c[(i, j)], 0.0))
    }
    fn qz(&self, z: &[c64]) -> Vec<c64> {
        dense_mv(z.len(), z, |i, j| c64::new(self.0.q_y[(i, j)], 0.0))
    }
}

/// The forms from the structured thrust form and the sparse `Y_c`.
struct SparseForms<'a> {
    sys: &'a GaitSystem,
    y_c: SparseColMat<usize, f64>,
}

impl SparseForms<'_> {
    /// `|| |Y_c| |z| ||`: the size of the terms `Y_c z` sums (a squared second difference
    /// cancels most of them on a smooth shape), which bounds the rounding error of
    /// evaluating it.
    fn yc_abs_norm(&self, z: &[c64]) -> f64 {
        let a = self.y_c.as_ref();
        let mut out = vec![0.0f64; z.len()];
        for (j, zj) in z.iter().enumerate() {
            let (rows, vals) = (a.row_idx_of_col_raw(j), a.val_of_col(j));
            for (&i, &v) in rows.iter().zip(vals) {
                out[i] += v.abs() * zj.norm();
            }
        }
        out.iter().map(|x| x * x).sum::<f64>().sqrt()
    }

    /// The rounding floor of the relative residual of the pair with shape `x` and
    /// `yx = Y_c x` (see [`ROUNDING_FLOOR_FACTOR`]).
    fn rounding_floor(&self, x: &[c64], yx: &[c64]) -> f64 {
        f64::EPSILON * self.yc_abs_norm(x) / cnorm(yx)
    }

    /// The masses rows of `H(w) [z; 0]` at speed `v` (`w = 1, v = 0`: `j S`; `w = 0, v = -1`: `Q_y`).
    fn thrust(&self, w: f64, v: f64, z: &[c64]) -> Vec<c64> {
        let n_theta = self.sys.n_theta;
        let mut x = vec![c64::new(0.0, 0.0); n_theta];
        x[..z.len()].copy_from_slice(z);
        let mut out = vec![c64::new(0.0, 0.0); n_theta];
        self.sys.thrust.apply_at(w, v, &x, &mut out);
        out.truncate(z.len());
        out
    }
}

impl ShapeForms for SparseForms<'_> {
    fn js(&self, z: &[c64]) -> Vec<c64> {
        self.thrust(1.0, 0.0, z)
    }
    fn yc(&self, z: &[c64]) -> Vec<c64> {
        let a = self.y_c.as_ref();
        let mut out = vec![c64::new(0.0, 0.0); z.len()];
        for (j, zj) in z.iter().enumerate() {
            let (rows, vals) = (a.row_idx_of_col_raw(j), a.val_of_col(j));
            for (&i, &v) in rows.iter().zip(vals) {
                out[i] += zj * v;
            }
        }
        out
    }
    fn qz(&self, z: &[c64]) -> Vec<c64> {
        self.thrust(0.0, -1.0, z)
    }
}

/// `Y_c` over the masses as a sparse matrix (both triangles), from the joint stencils.
fn curvature_sparse(sys: &GaitSystem) -> Result<SparseColMat<usize, f64>, GaitError> {
    let g = &sys.geometry;
    let mut t: Vec<Triplet<usize, usize, f64>> = Vec::new();
    for joint in &g.joints {
        let d = g.wings[joint.wing].spacing;
        for &(a, ca) in &joint.stencil {
            for &(b, cb) in &joint.stencil {
                t.push(Triplet::new(a, b, ca * cb / (d * d)));
            }
        }
    }
    let n = sys.n_masses;
    SparseColMat::try_new_from_triplets(n, n, &t)
        .map_err(|e| GaitError::InvalidArgument(format!("the curvature matrix: {e:?}")))
}

/// A Ritz pair of the sparse basic gait is accepted at this relative residual, or at
/// [`ROUNDING_FLOOR_FACTOR`] times its rounding floor where that is larger. The residual
/// has a rounding floor that grows with the refinement, because `Y_c` is a squared
/// second-difference operator (about `5e-10` at 6,400 masses, while the eigenvalue has
/// converged to 15 digits); the residual reached is reported as `eigen_residual`.
const SPARSE_BASIC_TOL: f64 = 1e-8;
/// A Ritz pair is also accepted at this many times the residual's rounding floor,
/// `eps || |Y_c| |x| || / || Y_c x ||`: evaluating `Y_c x` sums terms that cancel (a squared
/// second difference on a smooth shape) and leaves an error of about `eps |Y_c| |x|`, so no
/// basis can show a smaller residual. Measured on the triangular model, the floor grows
/// about 11 times per halving of the spacing: 5.6e-10 at 6,400 masses (residual reached
/// 5.4e-10), 6.3e-9 at 25,600 (residual 7.3e-9) and 7.1e-8 to 7.6e-8 at 102,400 (residuals
/// 1.0e-7 and 1.2e-7, the two mirror classes). So from 25,600 masses on the fixed tolerance
/// alone is met by a margin of rounding or not at all: at 25,600 a factor stored otherwise
/// left 1.1e-8 (1.7 times the floor), restarted the basis up to its limit and failed, and a
/// larger basis only accumulates rounding (the residual rose from 1.1e-8 to 1.9e-8 between
/// 60 and 800 vectors). The residuals reached were 1.0 to 1.7 times the floor; 4 leaves a
/// margin over that without accepting a pair far from what the arithmetic can show.
const ROUNDING_FLOOR_FACTOR: f64 = 4.0;
/// Largest Lanczos basis of the sparse basic gait.
const SPARSE_BASIC_MAX_BASIS: usize = 800;

/// The basic gait above the dense limit: the largest eigenvalue of `Y_c^{-1} (j S_zz)`,
/// which is self-adjoint in the `Y_c` inner product, per mirror class (see [`top_pair`]).
fn sparse_basic_gait(sys: &GaitSystem) -> Result<BasicGait, GaitError> {
    let n = sys.n_masses;
    let forms = SparseForms { sys, y_c: curvature_sparse(sys)? };
    let llt = OrderedCholesky::new(&forms.y_c, &crate::factor::mass_points(&sys.geometry))
        .map_err(GaitError::InvalidArgument)?
        .ok_or_else(singular_curvature)?;
    let solve = |x: &mut Vec<c64>| {
        let mut re = Mat::<f64>::from_fn(n, 1, |i, _| x[i].re);
        let mut im = Mat::<f64>::from_fn(n, 1, |i, _| x[i].im);
        llt.solve_in_place(re.as_mut());
        llt.solve_in_place(im.as_mut());
        for (i, v) in x.iter_mut().enumerate() {
            *v = c64::new(re[(i, 0)], im[(i, 0)]);
        }
    };
    // each mirror class on its own: the two wings make the top eigenvalue nearly double
    // otherwise, and Lanczos would not separate the pair
    let mirror = sys.symmetry.as_ref().map(|s| s.mass_mirror.clone());
    let classes: Vec<Option<f64>> = match mirror {
        Some(_) => vec![Some(1.0), Some(-1.0)],
        None => vec![None],
    };
    let mut best: Option<(f64, Vec<c64>)> = None;
    for sign in classes {
        let project = |x: &mut [c64]| {
            if let (Some(sign), Some(map)) = (sign, &mirror) {
                let y: Vec<c64> = (0..x.len()).map(|i| (x[i] + x[map[i]] * sign) * 0.5).collect();
                x.copy_from_slice(&y);
            }
        };
        if let Some((lambda, x)) = top_pair(&forms, &solve, &project, n)? {
            if best.as_ref().is_none_or(|b| lambda > b.0) {
                best = Some((lambda, x));
            }
        }
    }
    let (lambda, x) = best.ok_or_else(no_thrust)?;
    Ok(BasicGait::with_ratio(sys, &forms, &x, lambda))
}

/// The largest eigenpair of `Y_c^{-1} (j S)` on the subspace `project` keeps, by Lanczos in the
/// `Y_c` inner product with full reorthogonalization, restarted from scratch with a larger
/// basis until the true residual meets [`SPARSE_BASIC_TOL`]; `None` when the subspace is
/// empty or makes no thrust.
fn top_pair(
    forms: &SparseForms,
    solve: &dyn Fn(&mut Vec<c64>),
    project: &dyn Fn(&mut [c64]),
    n: usize,
) -> Result<Option<(f64, Vec<c64>)>, GaitError> {
    let mut m = 60.min(n);
    loop {
        // Y_c^{-1} j S q: <q_i, r>_Yc = q_i^H j S q_j
        let op = |q: &[c64], _yq: &[c64]| -> Vec<c64> {
            let mut r = forms.js(q);
            solve(&mut r);
            r
        };
        let start = pseudo_random_vector(n, 0xba51c);
        let krylov = match lanczos(m, start, &op, &|x| forms.yc(x), project) {
            Ok(k) => k,
            Err(Start::NotANumber) => return Err(singular_curvature()),
            Err(Start::Zero) => return Ok(None),
        };
        let steps = krylov.steps;
        let t = Mat::<c64>::from_fn(steps, steps, |i, j| krylov.t[i][j]);
        let eig = t.self_adjoint_eigen(faer::Side::Lower).map_err(|_| GaitError::EigenFailed)?;
        let top = steps - 1;
        let lambda = eig.S()[top].re;
        if lambda.is_nan() || lambda <= 0.0 {
            return Ok(None);
        }
        let x = krylov.combine(|i| eig.U()[(i, top)]);
        let (sx, yx) = (forms.js(&x), forms.yc(&x));
        let res: Vec<c64> = sx.iter().zip(&yx).map(|(a, b)| a - b * lambda).collect();
        // accepted at the tolerance, or where rounding leaves the residual (see
        // `ROUNDING_FLOOR_FACTOR`); a basis that stopped early spans an invariant subspace:
        // the pair is exact
        let tolerance = SPARSE_BASIC_TOL.max(ROUNDING_FLOOR_FACTOR * forms.rounding_floor(&x, &yx));
        if cnorm(&res) <= tolerance * lambda * cnorm(&yx) || steps < m {
            return Ok(Some((lambda, x)));
        }
        if m >= n.min(SPARSE_BASIC_MAX_BASIS) {
            return Err(GaitError::EigenFailed);
        }
        m = (2 * m).min(n).min(SPARSE_BASIC_MAX_BASIS);
    }
}

impl BasicGait {
    /// A shape over the masses of `sys` that was not solved on `sys` (for example one lifted
    /// from a reduced model) as a basic gait: normalized as [`basic_gait`] normalizes, with
    /// `lambda_o` its Rayleigh quotient `th^H (j S) th / th^H Y_c th` on `sys` and
    /// `eigen_residual` how far it is from the eigenvector of `sys`. `None` when the shape
    /// has the wrong length, bends no joint or makes no thrust, or `sys` has no dense matrices.
    pub fn from_shape(sys: &GaitSystem, shape: &[c64]) -> Option<BasicGait> {
        let n = sys.n_masses;
        if shape.len() != n || n == 0 {
            return None;
        }
        let forms = DenseForms(sys.dense.as_ref()?);
        let (curvature, thrust) = (cdot(shape, &forms.yc(shape)).re, cdot(shape, &forms.js(shape)).re);
        let lambda = thrust / curvature;
        (curvature > 0.0 && lambda.is_finite() && lambda > 0.0)
            .then(|| BasicGait::with_ratio(sys, &forms, shape, lambda))
    }

    /// The normalized gait of the shape `raw` whose thrust-to-curvature ratio is `lambda_o`.
    fn with_ratio(sys: &GaitSystem, forms: &dyn ShapeForms, raw: &[c64], lambda_o: f64) -> BasicGait {
        let n = sys.n_masses;
        let (r, amax) = phase_reference(raw, n);
        let shape: Vec<c64> = raw.iter().map(|x| x / (r * amax)).collect();
        let ys = forms.yc(&shape);
        let ss = forms.js(&shape);
        let curvature_form = cdot(&shape, &ys).re;
        let drag_form = cdot(&shape, &forms.qz(&shape)).re;
        let res: Vec<c64> = ss.iter().zip(&ys).map(|(a, b)| a - b * lambda_o).collect();
        let eigen_residual = cnorm(&res) / (lambda_o * cnorm(&ys));
        let min_omega = (sys.v_y * drag_form / (lambda_o * curvature_form)).max(0.0);
        BasicGait { lambda_o, shape, curvature_form, drag_form, min_omega, eigen_residual }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rounding floor's `|| |Y_c| |z| ||` equals the dense curvature matrix's absolute
    /// values applied to `|z|`; on the paper model's basic gait the floor is far below the
    /// tolerance, so there the tolerance alone decides, as before the floor existed (the
    /// refined lattices where the floor decides are too large for a test: docs/scale.md).
    #[test]
    fn the_rounding_floor_sums_the_curvature_terms_magnitudes() {
        for name in ["triangular", "high_aspect_pair"] {
            let model = wing_models::bilinear(name).expect("built-in model");
            let sys = GaitSystem::new(&model).expect("system");
            let forms = SparseForms { sys: &sys, y_c: curvature_sparse(&sys).expect("curvature") };
            let y_c = &sys.dense.as_ref().expect("dense matrices").y_c;
            let n = sys.n_masses;
            let z = pseudo_random_vector(n, 7);
            let terms: Vec<f64> = (0..n).map(|i| (0..n).map(|j| y_c[(i, j)].abs() * z[j].norm()).sum()).collect();
            let dense = terms.iter().map(|t| t * t).sum::<f64>().sqrt();
            assert!((forms.yc_abs_norm(&z) / dense - 1.0).abs() < 1e-12, "{name}");
            let shape = basic_gait(&sys).expect("basic gait").shape;
            let floor = forms.rounding_floor(&shape, &forms.yc(&shape));
            assert!(ROUNDING_FLOOR_FACTOR * floor < 1e-2 * SPARSE_BASIC_TOL, "{name}: floor {floor:e}");
        }
    }
}
