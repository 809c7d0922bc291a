//! Whether a gait stays within the small-amplitude assumption of the bilinear model
//! (docs/model.md#the-bilinear-model) and whether a searched optimum is interior: the
//! `validity` object of gait.json (docs/gait-json.md#validity).
//!
//! The bilinear model keeps the geometry to first order in the shape: a mass moves
//! vertically by `z_i` with no in-plane shortening, and a joint angle `a` stands for
//! `sin a` and `tan a`. Both limits below sit where the first neglected term is about 12 %
//! of the kept one:
//! - a wing that turns rigidly by `alpha` about its root moves its tip by `span sin(alpha)`
//!   and shortens it by `span (1 - cos alpha)`; at `|z| / span = 0.5` (`alpha = 30 deg`) the
//!   neglected shortening is 13 % of the span, and `|z| > span` is out of reach of any
//!   inextensible wing;
//! - at a joint angle of `0.5 rad`, `1 - cos a = 0.12` and `tan a / a - 1 = 0.09`.
//!
//! A gait beyond either limit gets a warning: its predicted speed and cost are those of the
//! linearized equations, not of the wing; check it with the nonlinear model
//! (`wingc simulate --model nonlinear`).

use super::search::Curve;
use crate::geometry::Geometry;
use faer::c64;
use serde::{Deserialize, Serialize};

/// Largest deflection `max |z_i|` against the wing span before a warning.
pub const DEFLECTION_RATIO_LIMIT: f64 = 0.5;
/// Largest joint angle amplitude (rows of `T_tau` applied to the shape), rad, before a warning.
pub const JOINT_ANGLE_LIMIT: f64 = 0.5;

/// The figures of the small-amplitude check and the warnings they raise.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Validity {
    /// `max_i |z_i|` over the masses, metres.
    pub max_deflection: f64,
    /// The largest wing span of the model (extent of a planform along the span), metres.
    pub span: f64,
    /// `max_deflection / span` (`null` for a model without wings).
    pub deflection_ratio: Option<f64>,
    /// The largest joint-angle amplitude `max_j |(T_tau th)_j|` over all joints, rad.
    pub max_joint_angle: f64,
    /// The joint (row of `T_tau`) where it is reached.
    pub max_joint: Option<usize>,
    /// For a gait from a frequency search: whether its optimum sits at an end of the range
    /// (`null` for a gait at a fixed frequency).
    pub optimum_at_range_end: Option<bool>,
    /// The limits the figures were judged by: deflection ratio, joint angle (rad).
    pub limits: [f64; 2],
    /// One sentence per broken assumption (empty: none).
    pub warnings: Vec<String>,
}

impl Validity {
    /// Whether nothing was flagged.
    pub fn is_clean(&self) -> bool {
        self.warnings.is_empty()
    }
}

/// The largest span of the wings of `g`: the extent of each planform along its span axis.
pub fn largest_span(g: &Geometry) -> f64 {
    g.wings
        .iter()
        .map(|w| {
            let (lo, hi) = w.planform.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p[0]), b.max(p[0])));
            if hi > lo {
                hi - lo
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

/// The joint-angle phasors `T_tau th` of the joints `joints` (indices into `g.joints`).
pub fn joint_phasors(g: &Geometry, th: &[c64], joints: &[usize]) -> Vec<c64> {
    joints
        .iter()
        .map(|&j| g.joints[j].stencil.iter().map(|&(m, c)| th.get(m).copied().unwrap_or_default() * c).sum())
        .collect()
}

/// Whether the optimum of `curve` is one of its local minima that sit at a range end.
fn optimum_at_end(curve: &Curve) -> Option<bool> {
    let w = curve.optimum_omega?;
    // local minima are listed best first: the optimum is the first at its frequency
    let m = curve.local_minima.iter().find(|m| m.omega == w);
    Some(m.map(|m| m.at_boundary).unwrap_or(false))
}

/// The validity of the harmonic shape `th` (theta order, over the lattice of `g`), with the
/// range-end check of `curve` when the gait came from a search.
pub fn validity(g: &Geometry, th: &[c64], curve: Option<&Curve>) -> Validity {
    let n = g.n_masses().min(th.len());
    let max_deflection = th[..n].iter().map(|x| x.norm()).fold(0.0, f64::max);
    let span = largest_span(g);
    let deflection_ratio = (span > 0.0).then(|| max_deflection / span);
    let all: Vec<usize> = (0..g.joints.len()).collect();
    let angles = joint_phasors(g, th, &all);
    let (max_joint, max_joint_angle) = angles
        .iter()
        .enumerate()
        .map(|(j, a)| (Some(j), a.norm()))
        .fold((None, 0.0), |best, x| if x.1 > best.1 { x } else { best });
    let optimum_at_range_end = curve.and_then(optimum_at_end);
    let mut warnings = Vec::new();
    if let Some(r) = deflection_ratio.filter(|&r| r > DEFLECTION_RATIO_LIMIT) {
        warnings.push(format!(
            "the largest deflection {max_deflection:.3e} m is {r:.2} times the span {span:.3e} m (limit \
             {DEFLECTION_RATIO_LIMIT}): beyond the small-amplitude assumption of the bilinear model"
        ));
    }
    if max_joint_angle > JOINT_ANGLE_LIMIT {
        warnings.push(format!(
            "the largest joint angle {max_joint_angle:.3} rad (joint {}) exceeds {JOINT_ANGLE_LIMIT} rad: beyond \
             the small-amplitude assumption of the bilinear model",
            max_joint.unwrap_or(0)
        ));
    }
    if let (Some(true), Some(c)) = (optimum_at_range_end, curve) {
        warnings.push(format!(
            "the optimum sits at an end of the searched range [{}, {}] rad/s: widen the range",
            c.lo, c.hi
        ));
    }
    Validity {
        max_deflection,
        span,
        deflection_ratio,
        max_joint_angle,
        max_joint,
        optimum_at_range_end,
        limits: [DEFLECTION_RATIO_LIMIT, JOINT_ANGLE_LIMIT],
        warnings,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry() -> Geometry {
        wing_models::bilinear("high_aspect_single").expect("a paper model").parts.geometry
    }

    #[test]
    fn small_shapes_are_clean_and_large_ones_warn() {
        let g = geometry();
        let span = largest_span(&g);
        assert!(span > 0.0);
        let n = g.n_theta();
        let small = vec![c64::new(1e-6 * span, 0.0); n];
        assert!(validity(&g, &small, None).is_clean());
        // a rigid offset has no joint angle at the interior joints but a deflection of a span
        let big = vec![c64::new(span, 0.0); n];
        let v = validity(&g, &big, None);
        assert!((v.deflection_ratio.expect("wings") - 1.0).abs() < 1e-12);
        assert!(v.warnings.iter().any(|w| w.contains("times the span")), "{:?}", v.warnings);
        assert_eq!(v.optimum_at_range_end, None);
    }

    #[test]
    fn joint_phasors_are_the_stencils_applied_to_the_shape() {
        let g = geometry();
        let th: Vec<c64> = (0..g.n_theta()).map(|i| c64::new(i as f64, -0.5 * i as f64)).collect();
        let a = joint_phasors(&g, &th, &[0]);
        let expect: c64 = g.joints[0].stencil.iter().map(|&(m, c)| th[m] * c).sum();
        assert_eq!(a, vec![expect]);
    }
}
