//! The period map: the simulator's implicit midpoint steps over one period from a given
//! state, for shooting methods (`crate::periodic`).

use super::stepper::{one_period, PeriodEnd};
use super::{bilinear, full, plant_dyn, reduced, Dynamics, ModelKind, SimError, SimOptions};
use crate::bilinear::BilinearModel;
use wing_model::ReducedPlant;

/// Fewest steps per period (the same bound as the simulator's).
const MIN_STEPS: usize = super::MIN_STEPS_PER_PERIOD;

/// One period of the simulator's integrator for one model and step, started from any state
/// `(theta, theta', v)`: `Phi_T(x)`. The state leaves out the positions `r_t` (nothing
/// depends on them); their change over the period is returned beside the state.
pub struct PeriodMap {
    kind: ModelKind,
    dyn_: Box<dyn Dynamics>,
    period: f64,
    steps: usize,
    opts: SimOptions,
}

impl PeriodMap {
    /// The period map of `kind` for `model` over `period` seconds in `steps` steps; the
    /// implicit steps are solved to the relative tolerance `newton_tol`.
    pub fn new(
        kind: ModelKind,
        model: &BilinearModel,
        period: f64,
        steps: usize,
        newton_tol: f64,
    ) -> Result<Self, SimError> {
        check(period, steps, newton_tol)?;
        let h = period / steps as f64;
        let dyn_: Box<dyn Dynamics> = match kind {
            ModelKind::Reduced => Box::new(reduced::Reduced::new(model, h)?),
            ModelKind::Bilinear => Box::new(bilinear::Bilinear::new(model, h)?),
            ModelKind::Nonlinear => {
                let nl = crate::nonlinear::NonlinearModel::new(&model.parts.geometry);
                Box::new(full::Full::new(nl, h)?)
            }
        };
        let opts = SimOptions { newton_tol, ..SimOptions::default() };
        Ok(PeriodMap { kind, dyn_, period, steps, opts })
    }

    /// The period map of the reduced equations (10) on a reduced plant's `R` coordinates
    /// (dense matrices; the state is `(th_R, th_R', v)`), over `period` seconds in `steps`
    /// steps solved to the relative tolerance `newton_tol`.
    pub fn for_plant(plant: &ReducedPlant, period: f64, steps: usize, newton_tol: f64) -> Result<Self, SimError> {
        check(period, steps, newton_tol)?;
        let dyn_: Box<dyn Dynamics> = Box::new(plant_dyn::PlantDynamics::new(plant)?);
        let opts = SimOptions { newton_tol, ..SimOptions::default() };
        Ok(PeriodMap { kind: ModelKind::Reduced, dyn_, period, steps, opts })
    }

    /// The equations stepped.
    pub fn kind(&self) -> ModelKind {
        self.kind
    }

    /// The period, s.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Steps per period.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Number of theta coordinates (the state is `theta`, then `theta'`, then the velocities).
    pub fn n_theta(&self) -> usize {
        self.dyn_.n_theta()
    }

    /// Inertial axis (0 = x, 1 = y, 2 = z) of each translation velocity in the state.
    pub fn velocity_axes(&self) -> &[usize] {
        self.dyn_.v_axes()
    }

    /// Length of the state `(theta, theta', v)`.
    pub fn state_len(&self) -> usize {
        2 * self.n_theta() + self.velocity_axes().len()
    }

    /// Stored (kinetic + elastic) energy of a state.
    pub fn stored_energy(&self, state: &[f64]) -> f64 {
        let nt = self.n_theta();
        self.dyn_.stored_energy(&state[..nt], &state[nt..])
    }

    /// `Phi_T(state)` for the input `u(t)` (one torque per actuator), from `t = 0`.
    pub fn apply(&mut self, state: &[f64], input: &dyn Fn(f64) -> Vec<f64>) -> Result<PeriodEnd, SimError> {
        let h = self.period / self.steps as f64;
        one_period(self.kind, self.dyn_.as_mut(), input, (0.0, h, self.steps), &self.opts, state)
    }
}

/// A positive period, enough steps and a positive tolerance.
fn check(period: f64, steps: usize, newton_tol: f64) -> Result<(), SimError> {
    if !(period.is_finite() && period > 0.0) || steps < MIN_STEPS || !(newton_tol.is_finite() && newton_tol > 0.0) {
        return Err(SimError::Invalid(format!(
            "the period map needs a positive period, >= {MIN_STEPS} steps and a positive tolerance \
             (got {period}, {steps}, {newton_tol})"
        )));
    }
    Ok(())
}
