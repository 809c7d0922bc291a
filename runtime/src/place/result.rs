//! What a placement found: the curve `gamma(M)` with the chosen joints per `M`.

use serde::{Deserialize, Serialize};

/// The best set found for one actuator count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlacementStep {
    /// Number of actuators `M`.
    pub count: usize,
    /// The actuated joints: indices of rows of `T_tau` (the model's joint order), ascending.
    pub joints: Vec<usize>,
    /// `lambda_max(Y, X)` of the set at `omega` (positive when a gait reaches `v_y`).
    pub lambda_max: f64,
    /// `gamma = 1 / lambda_max`; `None` when no gait of this set reaches `v_y`.
    pub gamma: Option<f64>,
    /// The frequency of `gamma` (the fixed one, or the searched optimum), rad/s.
    pub omega: f64,
    /// Single swaps applied after the forward step.
    pub swaps: usize,
}

/// The result of [`super::place`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    /// The candidate joints (rows of `T_tau`), ascending.
    pub candidates: Vec<usize>,
    /// Whether candidates went in mirror pairs.
    pub symmetric: bool,
    /// The frequencies the sets were compared at (one, or the search grid), rad/s.
    pub frequencies: Vec<f64>,
    /// One entry per count reached, ascending in `count`.
    pub steps: Vec<PlacementStep>,
    /// Set evaluations (exact and bordered) the selection used.
    pub evaluations: usize,
}

impl Placement {
    /// The smallest count from which on a gait reaches `v_y` (`None`: not up to the last count).
    pub fn first_feasible(&self) -> Option<usize> {
        let last_infeasible = self.steps.iter().rposition(|s| s.gamma.is_none());
        match last_infeasible {
            None => self.steps.first().map(|s| s.count),
            Some(i) => self.steps.get(i + 1).map(|s| s.count),
        }
    }
}
