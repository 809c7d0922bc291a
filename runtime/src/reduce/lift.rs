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
    let th_full = Factored::new(full, w)?.response(full, &z);
    let v = steady_speed(full, w, &th_full);
    reduction.speed_full = Some(v);
    reduction.speed_error = Some(v / full.v_y - 1.0);
    Ok(LiftedGait { result, reduction })
}
