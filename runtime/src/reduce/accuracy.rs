//! Accuracy of a reduced model: `gamma_R(w) / gamma(w) - 1`, and the averaged speed (10)
//! of the full model driven by the reduced optimal gait's input.

use super::{ReduceError, ReducedModel};
use crate::gait::{solve_at, steady_speed, Branch, Cost, Factored, GaitSystem, Method, Theorem1Point};
use serde::{Deserialize, Serialize};

/// The reduced model against the full one at one frequency (actuation effort, the best branch).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AccuracyPoint {
    /// Frequency, rad/s.
    pub omega: f64,
    /// `gamma(w)` of the full model (`None`: infeasible).
    pub gamma_full: Option<f64>,
    /// `gamma_R(w)` of the reduced model.
    pub gamma_reduced: Option<f64>,
    /// `gamma_R / gamma - 1` when both are feasible.
    pub rel_error: Option<f64>,
    /// The branch of the reduced optimum.
    pub branch: Option<Branch>,
    /// Averaged steady speed (10) of the full model under the reduced optimal input, m/s.
    pub speed_full: Option<f64>,
    /// `speed_full / v_y - 1`.
    pub speed_error: Option<f64>,
}

/// The branches Theorem 1 is solved on: both mirror branches when the model has them.
fn branches(sys: &GaitSystem) -> Vec<Branch> {
    if sys.symmetry.is_some() {
        vec![Branch::Symmetric, Branch::Antisymmetric]
    } else {
        vec![Branch::Full]
    }
}

/// The feasible point of smallest `gamma` over the branches, if any.
fn best_point(sys: &GaitSystem, w: f64, cost: &Cost) -> Result<Option<Theorem1Point>, ReduceError> {
    let mut best: Option<Theorem1Point> = None;
    for b in branches(sys) {
        let p = solve_at(sys, w, cost, b, Method::Auto)?;
        if let Some(g) = p.gamma {
            if best.as_ref().and_then(|q| q.gamma).is_none_or(|bg| g < bg) {
                best = Some(p);
            }
        }
    }
    Ok(best)
}

/// Compares `reduced` with the full model's system `full` at each frequency of `omegas`.
pub fn accuracy_at(
    full: &GaitSystem,
    reduced: &ReducedModel,
    omegas: &[f64],
) -> Result<Vec<AccuracyPoint>, ReduceError> {
    let cost = Cost::effort();
    let mut out = Vec::with_capacity(omegas.len());
    for &w in omegas {
        let pf = best_point(full, w, &cost)?;
        let pr = best_point(&reduced.system, w, &cost)?;
        let gamma_full = pf.as_ref().and_then(|p| p.gamma);
        let gamma_reduced = pr.as_ref().and_then(|p| p.gamma);
        let rel_error = match (gamma_full, gamma_reduced) {
            (Some(g), Some(gr)) => Some(gr / g - 1.0),
            _ => None,
        };
        let speed_full = match &pr {
            Some(p) => {
                let fac = Factored::new(full, w)?;
                let th = fac.response(full, &p.z);
                Some(steady_speed(full, w, &th))
            }
            None => None,
        };
        out.push(AccuracyPoint {
            omega: w,
            gamma_full,
            gamma_reduced,
            rel_error,
            branch: pr.as_ref().map(|p| p.branch),
            speed_full,
            speed_error: speed_full.map(|v| v / full.v_y - 1.0),
        });
    }
    Ok(out)
}
