//! The basic gait (8) on a reduced model (docs/reduction.md#the-basic-gait-on-a-reduced-model).
//!
//! The basic gait is posed over lattice shapes with the body angles at zero: the
//! generalized eigenproblem `(j S_zz) th = lambda Y_c th` over the masses, where `Y_c`, the
//! curvature form, is positive definite (every nonzero lattice shape bends some joint). A
//! reduced basis that keeps the rigid modes has combinations whose lift is a pure body
//! rotation: no mass moves relative to the body, so the projected `Y_c` is singular there
//! and the reduced eigenproblem as posed on all `R` coordinates has no Cholesky factor.
//!
//! The right restriction is the same as the full model's: the reduced coordinates whose
//! lift `V th_R` has zero body angles, the null space `P` of the angle rows `V_a` of the
//! basis. On it the projected curvature `P^T V_z^T Y_c V_z P` is positive definite (a lift
//! with zero angles and zero mass part is zero, and `V` has full column rank), so the
//! eigenproblem `P^T (j S) P x = lambda P^T Y_c P x` is the Rayleigh-Ritz approximation of
//! the full one on `span(V P)`: its `lambda_o` is at most the full model's and equals it
//! when `V` spans the lattice shapes. The shape `V P x` is returned over the full model's
//! masses with its ratio and residual measured on the full model.

use super::{ReduceError, ReducedModel};
use crate::gait::linalg::gen_herm_eigen;
use crate::gait::{BasicGait, GaitSystem};
use faer::linalg::solvers::SelfAdjointEigen;
use faer::{c64, Mat, Side};

/// Directions whose angle content `|V_a x|^2` is below this fraction of the largest are the
/// angle-free subspace (`V_a^T V_a` has rank at most 3; the rest is rounding).
const ANGLE_FREE_TOL: f64 = 1e-12;

/// An orthonormal basis (columns, `R x k`) of the reduced coordinates whose lift has zero
/// body angles: the null space of the basis rows `n_masses..` (all of `R^R` when the body
/// cannot rotate).
fn angle_free_subspace(red: &ReducedModel, n_masses: usize) -> Result<Mat<f64>, ReduceError> {
    let v = &red.basis.vectors;
    let (n, r) = (v.nrows(), v.ncols());
    if n <= n_masses {
        return Ok(Mat::identity(r, r));
    }
    let gram = Mat::from_fn(r, r, |i, j| (n_masses..n).map(|a| v[(a, i)] * v[(a, j)]).sum::<f64>());
    let eig = SelfAdjointEigen::new(gram.as_ref(), Side::Lower).map_err(|_| {
        ReduceError::Invalid("the eigenvalue iteration on the basis' angle rows did not converge".into())
    })?;
    let values = eig.S().column_vector();
    let top = (0..r).map(|i| values[i].abs()).fold(0.0, f64::max);
    let keep: Vec<usize> = (0..r).filter(|&i| values[i].abs() <= ANGLE_FREE_TOL * top.max(f64::MIN_POSITIVE)).collect();
    let u = eig.U();
    Ok(Mat::from_fn(r, keep.len(), |i, c| u[(i, keep[c])]))
}

/// The basic gait of the full model `full` solved on the reduced model `red` (see the module
/// docs): the top eigenpair on the angle-free reduced coordinates, lifted to the full model's
/// masses, normalized as [`crate::gait::basic_gait`] normalizes, with `lambda_o` its
/// thrust-to-curvature ratio on the full model (equal to the reduced eigenvalue: the forms
/// are the same) and `eigen_residual` its residual in the full eigenproblem.
pub fn reduced_basic_gait(full: &GaitSystem, red: &ReducedModel) -> Result<BasicGait, ReduceError> {
    let n_m = full.n_masses;
    if red.n_theta_full != full.n_theta || n_m == 0 {
        return Err(ReduceError::Invalid(format!(
            "a reduced model of {} coordinates for a model of {} ({} masses)",
            red.n_theta_full, full.n_theta, n_m
        )));
    }
    let p = angle_free_subspace(red, n_m)?;
    let k = p.ncols();
    if k == 0 {
        return Err(ReduceError::Invalid(format!(
            "no combination of the R = {} basis vectors leaves the body angles at zero: the basic gait \
             (8) needs lattice shapes; use more basis vectors",
            red.r()
        )));
    }
    let m = &red.matrices;
    // S = (Lambda - Lambda^T) / 2 of the reduced system, over all R coordinates
    let js = p.transpose() * &red.system.dense("the reduced basic gait")?.s * &p;
    let yc = p.transpose() * &m.y_c * &p;
    let js = Mat::from_fn(k, k, |i, j| c64::new(0.0, js[(i, j)]));
    let yc = Mat::from_fn(k, k, |i, j| c64::new(0.5 * (yc[(i, j)] + yc[(j, i)]), 0.0));
    let e = gen_herm_eigen(&js, &yc, "Y_c").map_err(|_| {
        ReduceError::Invalid("the curvature form on the angle-free reduced coordinates is not positive definite".into())
    })?;
    let x: Vec<c64> = (0..k).map(|i| e.vectors[(i, k - 1)]).collect();
    let th_r: Vec<c64> = (0..red.r()).map(|i| (0..k).map(|c| x[c] * p[(i, c)]).sum()).collect();
    let lifted = red.lift(&th_r);
    BasicGait::from_shape(full, &lifted[..n_m]).ok_or_else(|| {
        ReduceError::Invalid("the reduced basic shape bends no joint or makes no thrust on the full model".into())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::basic_gait;
    use crate::reduce::{BasisFamily, BasisKind};

    fn model(name: &str) -> crate::BilinearModel {
        wing_models::bilinear(name).expect("a paper model")
    }

    /// `|a - b| / |b|` after aligning the global phase of `a` to `b`.
    fn shape_error(a: &[c64], b: &[c64]) -> f64 {
        let inner: c64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
        let phase = if inner.norm() > 0.0 { inner / inner.norm() } else { c64::new(1.0, 0.0) };
        let d: f64 = a.iter().zip(b).map(|(x, y)| (x * phase - y).norm_sqr()).sum();
        let n: f64 = b.iter().map(|y| y.norm_sqr()).sum();
        (d / n).sqrt()
    }

    #[test]
    fn the_full_basis_reproduces_the_full_basic_gait_and_r24_is_close() {
        let m = model("triangular");
        let sys = GaitSystem::new(&m).expect("system");
        let full = basic_gait(&sys).expect("full basic gait");
        // every coordinate: the rigid modes are in the basis, so the projected Y_c on all R
        // coordinates is singular and the plain solve fails
        let all = ReducedModel::new(&m, &sys, m.n_theta(), &BasisKind::Modal).expect("full basis");
        assert!(basic_gait(&all.system).is_err(), "the projected Y_c of a basis with rigid modes is singular");
        let b = reduced_basic_gait(&sys, &all).expect("the angle-free subspace");
        assert!((b.lambda_o / full.lambda_o - 1.0).abs() < 1e-9, "lambda_o {} vs {}", b.lambda_o, full.lambda_o);
        assert!(shape_error(&b.shape, &full.shape) < 1e-7, "shape error {:e}", shape_error(&b.shape, &full.shape));
        assert!(b.eigen_residual < 1e-7, "residual in the full problem {:e}", b.eigen_residual);
        assert!((b.min_omega - full.min_omega).abs() <= 1e-8 * full.min_omega.max(1e-300));
        // Rayleigh quotients of the full problem: below it, growing with the nested modal
        // bases, and close to it at R = 24
        let lambda = |kind: &BasisKind, r: usize| {
            let red = ReducedModel::new(&m, &sys, r, kind).expect("basis");
            reduced_basic_gait(&sys, &red).expect("reduced basic gait").lambda_o
        };
        let (m8, m24, g24) = (
            lambda(&BasisKind::Modal, 8),
            lambda(&BasisKind::Modal, 24),
            lambda(&BasisFamily::Gait.kind(24, None, &[4.0]), 24),
        );
        for (what, l) in [("modal 8", m8), ("modal 24", m24), ("gait 24", g24)] {
            assert!(l <= full.lambda_o * (1.0 + 1e-10), "{what}: lambda_o {l} above the full {}", full.lambda_o);
        }
        assert!(m8 <= m24 * (1.0 + 1e-12), "nested bases: {m8} then {m24}");
        for (what, l) in [("modal 24", m24), ("gait 24", g24)] {
            assert!(
                1.0 - l / full.lambda_o < 0.02,
                "{what}: {:.3} % below the full lambda_o",
                100.0 * (1.0 - l / full.lambda_o)
            );
        }
    }

    #[test]
    fn a_model_without_rotation_keeps_every_reduced_coordinate() {
        let m = model("high_aspect_single");
        let sys = GaitSystem::new(&m).expect("system");
        let red = ReducedModel::new(&m, &sys, 12, &BasisKind::Modal).expect("basis");
        assert_eq!(m.n_theta(), sys.n_masses, "the body of this model cannot rotate");
        let p = angle_free_subspace(&red, sys.n_masses).expect("subspace");
        assert_eq!(p.ncols(), 12, "no angle rows: every reduced coordinate is a lattice shape");
        // here the plain solve on the reduced system works and is the same problem
        let plain = basic_gait(&red.system).expect("Y_c is positive definite on this basis");
        let b = reduced_basic_gait(&sys, &red).expect("reduced basic gait");
        assert!((b.lambda_o / plain.lambda_o - 1.0).abs() < 1e-10, "{} vs {}", b.lambda_o, plain.lambda_o);
        let full = basic_gait(&sys).expect("full");
        assert!(b.lambda_o <= full.lambda_o * (1.0 + 1e-10));
    }
}
