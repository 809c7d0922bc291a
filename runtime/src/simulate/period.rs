//! The period map: the simulator's implicit steps (of either rule) over one period from a given
//! state, for shooting methods (`crate::periodic`).

use super::stepper::{one_period, PeriodEnd};
use super::trajectory::{Guide, Trajectory};
use super::{bilinear, full, plant_dyn, reduced, Dynamics, ModelKind, Scheme, SimError, SimOptions, SDIRK2_GAMMA};
use crate::bilinear::BilinearModel;
use wing_model::ReducedPlant;

/// Fewest steps per period (the same bound as the simulator's).
const MIN_STEPS: usize = super::MIN_STEPS_PER_PERIOD;

/// One period of the simulator's integrator for one model and step, started from any state
/// `(theta, theta', v)`: `Phi_T(x)`. The state leaves out the positions `r_t` (nothing
/// depends on them); their change over the period is returned beside the state.
pub struct PeriodMap {
    kind: ModelKind,
    dyn_: Box<dyn Dynamics + Send>,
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
        Self::with_scheme(kind, model, (period, steps), newton_tol, Scheme::Midpoint)
    }

    /// [`PeriodMap::new`] with the time-stepping rule `scheme`.
    pub fn with_scheme(
        kind: ModelKind,
        model: &BilinearModel,
        (period, steps): (f64, usize),
        newton_tol: f64,
        scheme: Scheme,
    ) -> Result<Self, SimError> {
        check(period, steps, newton_tol)?;
        let h = scheme.stage_step(period / steps as f64);
        let dyn_: Box<dyn Dynamics + Send> = match kind {
            ModelKind::Reduced => Box::new(reduced::Reduced::new(model, h)?),
            ModelKind::Bilinear => Box::new(bilinear::Bilinear::new(model, h)?),
            ModelKind::Nonlinear => {
                let nl = crate::nonlinear::NonlinearModel::new(&model.parts.geometry);
                Box::new(full::Full::new(nl, h)?)
            }
        };
        let opts = SimOptions { newton_tol, scheme, ..SimOptions::default() };
        Ok(PeriodMap { kind, dyn_, period, steps, opts })
    }

    /// The time-stepping rule.
    pub fn scheme(&self) -> Scheme {
        self.opts.scheme
    }

    /// The period map of the reduced equations (10) on a reduced plant's `R` coordinates
    /// (dense matrices; the state is `(th_R, th_R', v)`), over `period` seconds in `steps`
    /// steps of `scheme` solved to the relative tolerance `newton_tol`.
    pub fn for_plant(
        plant: &ReducedPlant,
        (period, steps): (f64, usize),
        newton_tol: f64,
        scheme: Scheme,
    ) -> Result<Self, SimError> {
        check(period, steps, newton_tol)?;
        // the plant's dynamics take the step at each preparation, none is built in
        let dyn_: Box<dyn Dynamics + Send> = Box::new(plant_dyn::PlantDynamics::new(plant)?);
        let opts = SimOptions { newton_tol, scheme, ..SimOptions::default() };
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
        Ok(self.run(state, input, Guide::default())?.0)
    }

    /// [`PeriodMap::apply`], also returning the period's trajectory (every implicit solve's
    /// increment) for [`PeriodMap::apply_near`]. A model too large for the trajectory to fit in
    /// [`MAX_TRAJECTORY_BYTES`] returns an empty one (which guides nothing).
    pub fn apply_recorded(
        &mut self,
        state: &[f64],
        input: &dyn Fn(f64) -> Vec<f64>,
    ) -> Result<(PeriodEnd, Trajectory), SimError> {
        self.apply_recorded_near(state, input, None)
    }

    /// [`PeriodMap::apply_recorded`] whose solves start as [`PeriodMap::apply_near`]'s do
    /// when `near` is given (a Newton trial close to the last iterate): the same map, its
    /// own trajectory recorded.
    pub fn apply_recorded_near(
        &mut self,
        state: &[f64],
        input: &dyn Fn(f64) -> Vec<f64>,
        near: Option<&Trajectory>,
    ) -> Result<(PeriodEnd, Trajectory), SimError> {
        // one increment per solve, over (theta', v)
        let solves = self.steps * self.opts.scheme.stages();
        let width = self.state_len() - self.n_theta();
        let bytes = solves.saturating_mul(width).saturating_mul(std::mem::size_of::<f64>());
        let guide = Guide { follow: near.filter(|t| !t.is_empty()), record: bytes <= MAX_TRAJECTORY_BYTES };
        let (end, recorded) = self.run(state, input, guide)?;
        Ok((end, recorded.unwrap_or_default()))
    }

    /// [`PeriodMap::apply`] from a state near the one `near` was recorded from: each implicit
    /// solve starts from the recorded increment plus the perturbation of the solve before, so
    /// the Newton iterations (to the same tolerance) start close and end sooner. The result is
    /// the same map to the step tolerance: only where the iterations start changes.
    pub fn apply_near(
        &mut self,
        state: &[f64],
        input: &dyn Fn(f64) -> Vec<f64>,
        near: &Trajectory,
    ) -> Result<PeriodEnd, SimError> {
        Ok(self.run(state, input, Guide { follow: Some(near), record: false })?.0)
    }

    /// [`PeriodMap::apply_near`] with the implicit steps solved to `tolerance` instead of the
    /// map's own (a directional difference for a linear solve that asks for little accuracy
    /// needs little: the difference's error is about the tolerance over its step).
    pub fn apply_near_to(
        &mut self,
        state: &[f64],
        input: &dyn Fn(f64) -> Vec<f64>,
        near: &Trajectory,
        tolerance: f64,
    ) -> Result<PeriodEnd, SimError> {
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(SimError::Invalid(format!("the step tolerance must be positive, got {tolerance}")));
        }
        let own = std::mem::replace(&mut self.opts.newton_tol, tolerance);
        let end = self.apply_near(state, input, near);
        self.opts.newton_tol = own;
        end
    }

    fn run(
        &mut self,
        state: &[f64],
        input: &dyn Fn(f64) -> Vec<f64>,
        guide: Guide<'_>,
    ) -> Result<(PeriodEnd, Option<Trajectory>), SimError> {
        let h = self.period / self.steps as f64;
        one_period(self.kind, self.dyn_.as_mut(), input, (0.0, h, self.steps), &self.opts, state, guide)
    }
}

/// The largest trajectory [`PeriodMap::apply_recorded`] keeps (a 25,600-mass model's
/// period of 200 SDIRK steps takes about 82 MB).
pub const MAX_TRAJECTORY_BYTES: usize = 256 << 20;

/// Relative size of the central differences that linearize the midpoint residual (exact
/// for the quadratic velocity terms; the rest is linear or smooth at the reference).
const LINEARIZATION_STEP: f64 = 1e-6;

impl PeriodMap {
    /// The period map of the equations linearized about the straight, undeformed motion
    /// `theta = 0`, `theta' = 0`, forward velocity `forward` (world y; the other velocities
    /// zero) with no input, as a dense matrix over `(theta, theta', v)`: the product of the
    /// linearized midpoint steps of [`PeriodMap::apply`]. It carries the rule's own damping:
    /// once `w_k h >> 1` a mode of frequency `w_k` and damping rate `a` loses only about
    /// `2 a / (w_k^2 h)` per step, far less than `a h / 2`. Its eigenvalues are the Floquet
    /// multipliers of small motions, and they show how many slow directions a Krylov solve
    /// on the period map must resolve (docs/refinement.md#why-the-sensitivity-solve-stalls).
    pub fn linearized_monodromy(&self, forward: f64) -> nalgebra::DMatrix<f64> {
        use nalgebra::DMatrix;
        let nt = self.n_theta();
        let nq = nt + self.velocity_axes().len();
        let step = self.period / self.steps as f64;
        // the residual is that of a midpoint solve of the stage step
        let h = self.opts.scheme.stage_step(step);
        let theta0 = vec![0.0; nt];
        let mut x0 = vec![0.0; nq];
        if let Some(iy) = self.velocity_axes().iter().position(|&a| a == 1) {
            x0[nt + iy] = forward;
        }
        let delta0 = vec![0.0; nq];
        let bu = vec![0.0; nt];
        let dyn_ = self.dyn_.as_ref();
        let eps = LINEARIZATION_STEP * forward.abs().max(1.0);
        // the residual's Jacobians in delta (M), x_m (h R') and theta_m (h K'), by central differences
        let mut m = DMatrix::<f64>::zeros(nq, nq);
        let mut hr = DMatrix::<f64>::zeros(nq, nq);
        let mut hk = DMatrix::<f64>::zeros(nq, nt);
        let column = |f: &dyn Fn(f64) -> Vec<f64>| -> Vec<f64> {
            let (p, q) = (f(eps), f(-eps));
            p.iter().zip(&q).map(|(a, b)| (a - b) / (2.0 * eps)).collect()
        };
        for j in 0..nq {
            let cm = column(&|s| {
                let mut d = delta0.clone();
                d[j] = s;
                dyn_.residual(&theta0, &x0, &d, &bu, h)
            });
            let cr = column(&|s| {
                let mut x = x0.clone();
                x[j] += s;
                dyn_.residual(&theta0, &x, &delta0, &bu, h)
            });
            for i in 0..nq {
                m[(i, j)] = cm[i];
                hr[(i, j)] = cr[i];
            }
            if j < nt {
                let ck = column(&|s| {
                    let mut t = theta0.clone();
                    t[j] = s;
                    dyn_.residual(&t, &x0, &delta0, &bu, h)
                });
                for i in 0..nq {
                    hk[(i, j)] = ck[i];
                }
            }
        }
        // midpoint: theta_m = theta + h/2 w + h/4 delta_w, x_m = x + delta/2 (w = theta' = x[..nt]):
        // M delta + hR (x + delta/2) + hK (theta + h/2 w + h/4 delta_w) = 0
        let mut s = m + &hr * 0.5;
        let mut g_x = -hr;
        for j in 0..nt {
            for i in 0..nq {
                s[(i, j)] += 0.25 * h * hk[(i, j)];
                g_x[(i, j)] -= 0.5 * h * hk[(i, j)];
            }
        }
        let lu = s.lu();
        // delta = G_t theta + G_x x
        let g_t = lu.solve(&(-hk)).unwrap_or_else(|| DMatrix::zeros(nq, nt));
        let g_x = lu.solve(&g_x).unwrap_or_else(|| DMatrix::zeros(nq, nq));
        let len = nt + nq;
        // the solve as a map of the base state z = (theta, x): delta = G z
        let mut g = DMatrix::<f64>::zeros(nq, len);
        g.columns_mut(0, nt).copy_from(&g_t);
        g.columns_mut(nt, nq).copy_from(&g_x);
        let c = match self.opts.scheme {
            Scheme::Midpoint => {
                // theta_1 = theta + h (w + delta_w / 2), x_1 = x + delta
                let mut c = DMatrix::<f64>::identity(len, len);
                for i in 0..nt {
                    c[(i, nt + i)] += h;
                    for j in 0..len {
                        c[(i, j)] += 0.5 * h * g[(i, j)];
                    }
                }
                for i in 0..nq {
                    for j in 0..len {
                        c[(nt + i, j)] += g[(i, j)];
                    }
                }
                c
            }
            Scheme::Sdirk2 => {
                // a stage from the base z: Theta = theta + h/2 w + h/4 delta_w, X = x + delta / 2,
                // X' = delta / h (h the stage step); stage 2's base is
                // (theta + (1 - gamma) dt X_1[w], x + (1 - gamma) dt X_1'), and the step ends there
                let mut stage = DMatrix::<f64>::identity(len, len);
                for i in 0..nt {
                    stage[(i, nt + i)] += 0.5 * h;
                    for j in 0..len {
                        stage[(i, j)] += 0.25 * h * g[(i, j)];
                    }
                }
                for i in 0..nq {
                    for j in 0..len {
                        stage[(nt + i, j)] += 0.5 * g[(i, j)];
                    }
                }
                let b = (1.0 - SDIRK2_GAMMA) * step;
                let mut base2 = DMatrix::<f64>::identity(len, len);
                for i in 0..nt {
                    for j in 0..len {
                        base2[(i, j)] += b * stage[(nt + i, j)];
                    }
                }
                for i in 0..nq {
                    for j in 0..len {
                        base2[(nt + i, j)] += b * g[(i, j)] / h;
                    }
                }
                &stage * &base2
            }
        };
        power(c, self.steps)
    }
}

/// `c^n` by repeated squaring.
fn power(mut c: nalgebra::DMatrix<f64>, mut n: usize) -> nalgebra::DMatrix<f64> {
    let mut out = nalgebra::DMatrix::<f64>::identity(c.nrows(), c.ncols());
    let mut first = true;
    while n > 0 {
        if n & 1 == 1 {
            out = if first { c.clone() } else { &out * &c };
            first = false;
        }
        n >>= 1;
        if n > 0 {
            c = &c * &c;
        }
    }
    out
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
