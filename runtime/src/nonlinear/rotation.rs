//! The body orientation: `R = Rz(alpha) Ry(beta) Rx(gamma)` and its angular-velocity map
//! (docs/model.md#generalized-coordinates).

use super::{M3, V3};

pub(super) fn skew(v: &V3) -> M3 {
    M3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// `R = Rz(alpha) Ry(beta) Rx(gamma)`.
pub(super) fn rotation_matrix(phi: &V3) -> M3 {
    let (sa, ca) = phi.x.sin_cos();
    let (sb, cb) = phi.y.sin_cos();
    let (sg, cg) = phi.z.sin_cos();
    let rz = M3::new(ca, -sa, 0.0, sa, ca, 0.0, 0.0, 0.0, 1.0);
    let ry = M3::new(cb, 0.0, sb, 0.0, 1.0, 0.0, -sb, 0.0, cb);
    let rx = M3::new(1.0, 0.0, 0.0, 0.0, cg, -sg, 0.0, sg, cg);
    rz * ry * rx
}

/// `E(phi)` with `w = E phi'` for `R = Rz Ry Rx`: `w = gamma' e_x + Rx^T beta' e_y + Rx^T Ry^T alpha' e_z`.
pub(super) fn euler_rate_matrix(phi: &V3) -> M3 {
    let (sb, cb) = phi.y.sin_cos();
    let (sg, cg) = phi.z.sin_cos();
    M3::new(-sb, 0.0, 1.0, cb * sg, cg, 0.0, cb * cg, -sg, 0.0)
}

/// `(dE/dt) phi'` at the given angles and rates: the part of `w'` not proportional to `phi''`.
pub(super) fn euler_rate_bias(phi: &V3, rate: &V3) -> V3 {
    let (sb, cb) = phi.y.sin_cos();
    let (sg, cg) = phi.z.sin_cos();
    let (ad, bd, gd) = (rate.x, rate.y, rate.z);
    V3::new(
        -ad * bd * cb,
        -bd * gd * sg + ad * (-bd * sb * sg + gd * cb * cg),
        -bd * gd * cg + ad * (-bd * sb * cg - gd * cb * sg),
    )
}

/// The unit vector `e_z`.
pub(super) fn e_z() -> V3 {
    V3::new(0.0, 0.0, 1.0)
}
