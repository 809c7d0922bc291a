//! The period map's Jacobian action by directional differences, at a linearization point
//! whose trajectory the perturbed periods follow (docs/simulate.md#periodic-steady-states).

use super::krylov::norm;
use super::phase::Held;
use super::PeriodicError;
use crate::simulate::{PeriodMap, Trajectory};

/// Where the period map is linearized: a state, its period's end and trajectory.
pub(super) struct Anchor<'a> {
    /// The state.
    pub x: &'a [f64],
    /// Its period's end.
    pub fx: &'a [f64],
    /// Its period's trajectory.
    pub near: &'a Trajectory,
}

/// The Jacobian action of the period map at the anchor by one-sided directional
/// differences, restricted to the directions that leave the held ones alone.
pub(super) struct Jacobian<'a> {
    /// The period map.
    pub map: &'a mut PeriodMap,
    /// The input `u(t)`.
    pub input: &'a (dyn Fn(f64) -> Vec<f64> + Sync),
    /// The state, its period's end and trajectory (each perturbed period follows it).
    pub anchor: &'a Anchor<'a>,
    /// Relative size of the perturbation.
    pub step: f64,
    /// The phase condition: the held part of each direction is removed.
    pub held: &'a Held,
    /// The relative tolerance of the perturbed periods' implicit steps.
    pub step_tolerance: f64,
    /// Periods integrated so far.
    pub evals: usize,
}

impl Jacobian<'_> {
    /// `dPhi_T P d` (`P` removes the held part).
    pub(super) fn apply(&mut self, d: &[f64]) -> Result<Vec<f64>, PeriodicError> {
        let d = self.held.apply(d);
        let dn = norm(&d);
        if dn == 0.0 {
            return Ok(vec![0.0; d.len()]);
        }
        let a = self.anchor;
        let eps = self.step * norm(a.x).max(MIN_STATE_NORM) / dn;
        let xp: Vec<f64> = a.x.iter().zip(&d).map(|(x, b)| x + eps * b).collect();
        self.evals += 1;
        let e = self.map.apply_near_to(&xp, self.input, a.near, self.step_tolerance)?;
        Ok(e.state.iter().zip(a.fx).map(|(p, q)| (p - q) / eps).collect())
    }

    /// `(I - dPhi_T P) d`.
    pub(super) fn one_minus(&mut self, d: &[f64]) -> Result<Vec<f64>, PeriodicError> {
        let a = self.apply(d)?;
        Ok(d.iter().zip(&a).map(|(di, ai)| di - ai).collect())
    }
}

/// The perturbation scale when the state itself is (nearly) zero.
const MIN_STATE_NORM: f64 = 1e-6;
