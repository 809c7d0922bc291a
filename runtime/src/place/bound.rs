//! The fully actuated gamma: every joint of the model actuated, a lower bound of `gamma`
//! for every actuator set (more inputs never cost more). Solved by the ordinary gait
//! solvers on the model with all joints actuated, not by the placement's own path.

use super::candidates::with_actuators;
use super::greedy::Frequencies;
use crate::gait::{search_curve, solve_at, Branch, Cost, GaitError, GaitSystem, Method, SearchOptions};
use crate::BilinearModel;

/// `gamma` and its frequency with every joint actuated (`None`: no gait reaches `v_y`).
pub fn fully_actuated(model: &BilinearModel, frequencies: Frequencies) -> Result<(Option<f64>, f64), GaitError> {
    let all: Vec<usize> = (0..model.parts.geometry.joints.len()).collect();
    set_gamma(model, &all, frequencies)
}

/// `gamma` and its frequency of the model with its actuators at `joints`, by Theorem 1
/// (one frequency) or the frequency search of the gait solvers.
pub fn set_gamma(
    model: &BilinearModel,
    joints: &[usize],
    frequencies: Frequencies,
) -> Result<(Option<f64>, f64), GaitError> {
    let m = with_actuators(model, joints)?;
    let sys = GaitSystem::new(&m)?;
    match frequencies {
        Frequencies::Fixed(w) => Ok((solve_at(&sys, w, &Cost::effort(), Branch::Full, Method::Auto)?.gamma, w)),
        Frequencies::Search { lo, hi, grid } => {
            let mut opts = SearchOptions::new(&sys, lo, hi);
            opts.grid = grid;
            let curve = search_curve(&sys, &opts, None)?;
            Ok((curve.optimum_gamma, curve.optimum_omega.unwrap_or(f64::NAN)))
        }
    }
}
