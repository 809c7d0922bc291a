//! Gaits solved on a reduced model, reported in the full coordinates: the shape lifted as
//! `th ~ V th_R`, the inputs unchanged (they are not reduced), and what the reduction was
//! ([`Reduction`], the `reduction` object of gait.json).

use super::{BasisFamily, BasisKind, ReduceError, ReducedModel};
use crate::gait::result::phase_reference;
use crate::gait::{steady_speed, Factored, GaitResult, GaitSystem, ShapeReport};
use crate::modes::ModeClass;
use faer::c64;
use serde::{Deserialize, Serialize};

/// How a reduced model was built, and (for a gait) how the full model swims under its input.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reduction {
    /// Number of basis vectors `R`.
    pub modes: usize,
    /// The basis kind (`null`: a basis given from outside).
    pub basis: Option<BasisFamily>,
    /// How many of the `R` vectors are natural modes (the rest are enrichment vectors).
    pub n_modes: usize,
    /// Number of enrichment vectors.
    pub extra: usize,
    /// Expansion frequencies of the enrichment, rad/s (empty for the modal and static bases).
    pub frequencies: Vec<f64>,
    /// Number of coordinates of the full model.
    pub n_theta_full: usize,
    /// Mirror class of each basis vector (`null` for a model without mirror symmetry).
    pub classes: Vec<Option<ModeClass>>,
    /// Averaged speed (10) of the full model driven by the gait's input, m/s (gaits only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_full: Option<f64>,
    /// `speed_full / v_y - 1` (gaits only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_error: Option<f64>,
}

impl ReducedModel {
    /// The description of this reduced model (no gait figures).
    pub fn reduction(&self) -> Reduction {
        let b = &self.basis;
        Reduction {
            modes: b.len(),
            basis: self.kind.as_ref().map(BasisKind::family),
            n_modes: b.n_modes,
            extra: b.len() - b.n_modes,
            frequencies: self.kind.as_ref().map(BasisKind::omegas).unwrap_or_default(),
            n_theta_full: self.n_theta_full,
            classes: b.classes.clone(),
            speed_full: None,
            speed_error: None,
        }
    }
}

/// A gait of the reduced system `red.system` in the full coordinates of `full`, with the
/// reduction it was solved on.
#[derive(Clone, Debug)]
pub struct LiftedGait {
    /// The gait: inputs and checks of the reduced solve, the lifted shape `V th_R` reported
    /// over the full model's lattice (phase reference taken on the lifted shape).
    pub result: GaitResult,
    /// The reduction, with the full model's averaged speed under the gait's input.
    pub reduction: Reduction,
}

/// Lifts `reduced` (an optimal gait solved on `red.system`) to the full model `full`.
/// An infeasible gait (no `gamma`) keeps a zero shape over the full lattice.
pub fn lift_gait(full: &GaitSystem, red: &ReducedModel, reduced: &GaitResult) -> Result<LiftedGait, ReduceError> {
    let mut reduction = red.reduction();
    let w = reduced.omega;
    let mut result = GaitResult { model: full.name.clone(), ..reduced.clone() };
    if reduced.gamma.is_none() || reduced.inputs.is_empty() || w <= 0.0 {
        result.theta = ShapeReport::new(full, &vec![c64::new(0.0, 0.0); full.n_theta], (w > 0.0).then_some(w));
        return Ok(LiftedGait { result, reduction });
    }
    let z = reduced.z();
    let th_r = Factored::new(&red.system, w)?.response(&red.system, &z);
    let th = red.lift(&th_r);
    // the reduced result's phase reference was taken on reduced coordinates: take it again
    // on the lifted lattice shape, and turn the inputs by the same factor
    let (r, _) = phase_reference(&th, full.n_masses);
    let rc = r.conj();
    let th: Vec<c64> = th.iter().map(|x| x * rc).collect();
    let z: Vec<c64> = z.iter().map(|x| x * rc).collect();
    result.inputs = GaitResult::input_entries(full, &z);
    result.theta = ShapeReport::new(full, &th, Some(w));
    // judged on the lifted lattice shape (the reduced coordinates have no masses)
    result.refresh_validity(&full.geometry);
    let th_full = Factored::new(full, w)?.response(full, &z);
    let v = steady_speed(full, w, &th_full);
    reduction.speed_full = Some(v);
    reduction.speed_error = Some(v / full.v_y - 1.0);
    Ok(LiftedGait { result, reduction })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::{optimal_gait, BranchChoice, Cost, Method};
    use crate::reduce::BasisKind;

    fn model(name: &str) -> crate::BilinearModel {
        wing_models::bilinear(name).expect("a paper model")
    }

    #[test]
    fn the_full_basis_lifts_to_the_full_gait() {
        let m = model("high_aspect_single");
        let sys = GaitSystem::new(&m).expect("system");
        let red = ReducedModel::new(&m, &sys, m.n_theta(), &BasisKind::Modal).expect("full basis");
        let w = 20.0;
        let full = optimal_gait(&sys, w, &Cost::effort(), BranchChoice::Both, Method::Auto).expect("full");
        let reduced = optimal_gait(&red.system, w, &Cost::effort(), BranchChoice::Both, Method::Auto).expect("reduced");
        let lifted = lift_gait(&sys, &red, &reduced).expect("lift");
        let (g, gr) = (full.gamma.expect("feasible"), lifted.result.gamma.expect("feasible"));
        assert!((gr / g - 1.0).abs() < 1e-8, "gamma {gr} vs {g}");
        let scale = full.theta.masses.iter().map(|e| e.value.amplitude).fold(0.0, f64::max);
        assert_eq!(lifted.result.theta.masses.len(), full.theta.masses.len());
        for (a, b) in lifted.result.theta.masses.iter().zip(&full.theta.masses) {
            let d = (a.value.complex() - b.value.complex()).norm();
            assert!(d < 1e-7 * scale, "mass {}: {d:e} of {scale:e}", a.index);
        }
        assert_eq!(lifted.result.model, full.model);
        let e = lifted.reduction.speed_error.expect("speed");
        assert!(e.abs() < 1e-8, "the full model under the full basis' input swims at v_y: {e}");
        let r = &lifted.reduction;
        assert_eq!((r.modes, r.basis, r.n_modes, r.extra), (m.n_theta(), Some(BasisFamily::Modal), m.n_theta(), 0));
        assert!(r.frequencies.is_empty());
    }

    #[test]
    fn too_few_enrichment_directions_are_filled_with_modes() {
        let m = model("triangular");
        let sys = GaitSystem::new(&m).expect("system");
        // one frequency gives 4 vectors per mirror branch: 8 < 14 directions
        let kind = BasisFamily::Gait.kind(32, None, &[4.0]);
        assert_eq!(kind, BasisKind::Gait { extra: 14, omegas: vec![4.0] });
        let red = ReducedModel::new(&m, &sys, 32, &kind).expect("filled basis");
        let r = red.reduction();
        assert_eq!(r.modes, 32);
        assert_eq!(r.n_modes + r.extra, 32);
        assert!(r.extra <= 8 && r.n_modes >= 24, "{} modes + {} vectors", r.n_modes, r.extra);
        assert_eq!(r.frequencies, vec![4.0]);
        assert_eq!(r.basis, Some(BasisFamily::Gait));
    }

    #[test]
    fn the_arrays_have_the_projected_shapes() {
        let m = model("high_aspect_single");
        let sys = GaitSystem::new(&m).expect("system");
        let red = ReducedModel::new(&m, &sys, 12, &BasisFamily::Static.kind(12, None, &[])).expect("basis");
        assert_eq!(red.reduction().extra, 3, "R/4 static vectors by default");
        let b = red.basis.array();
        assert_eq!((b.name, b.shape.clone()), ("basis", vec![m.n_theta(), 12]));
        assert_eq!(b.data[1], red.basis.vectors[(0, 1)], "row-major");
        let arrays = red.matrices.arrays();
        let names: Vec<&str> = arrays.iter().map(|a| a.name).collect();
        assert_eq!(names, ["j0", "k", "d", "lambda", "q_y", "b", "y_c", "g", "l0_ey"]);
        for a in &arrays {
            let want = match a.name {
                "b" => vec![12, sys.n_inputs],
                "g" | "l0_ey" => vec![12],
                _ => vec![12, 12],
            };
            assert_eq!(a.shape, want, "{}", a.name);
            assert_eq!(a.data.len(), want.iter().product::<usize>(), "{}", a.name);
        }
    }

    #[test]
    fn default_extras_follow_the_accuracy_table() {
        assert_eq!(BasisFamily::Modal.default_extra(24), 0);
        assert_eq!(BasisFamily::Static.default_extra(24), 6);
        assert_eq!(BasisFamily::Krylov.default_extra(24), 12);
        assert_eq!(BasisFamily::Gait.default_extra(8), 4);
        assert_eq!(BasisFamily::Gait.default_extra(24), 14);
        assert_eq!(BasisFamily::Gait.default_extra(64), 14);
        assert_eq!(BasisFamily::Modal.kind(8, Some(3), &[4.0]), BasisKind::Modal);
        assert!(BasisFamily::ALL.iter().all(|f| f.kind(16, None, &[4.0]).family() == *f));
        assert_eq!(BasisFamily::Krylov.to_string(), "krylov");
    }
}
