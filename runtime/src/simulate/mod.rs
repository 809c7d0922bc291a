//! Time simulation of the reduced model (10), the bilinear model (7) and the full
//! nonlinear equations (6) (docs/model.md#the-reduced-model,
//! docs/model.md#the-nonlinear-equations), driven by a harmonic input `u(t) = Re[z e^{j w t}]`.
//!
//! All three use the implicit midpoint rule on the first-order form
//! `(theta, theta', v)` (`v = r_t'`, the free translation velocities; the reduced model
//! keeps only `v_y`): A-stable, so the stiff and lightly damped lattice modes (up to
//! about 1300 rad/s) do not limit the step, and for the reduced and bilinear models,
//! whose stored energy is quadratic, the discrete energy balance
//! `E_{n+1} - E_n = h (actuator power - dissipation)` at the midpoint holds exactly up to
//! the Newton tolerance. The input is ramped in with a C2 smoothstep over the first
//! `ramp_periods` periods so that the stiff modes stay quiet.
//!
//! Each step solves the midpoint equations by a simplified Newton iteration whose matrix
//! is a constant sparse part (factored once: inertia and damping diagonals plus the
//! stiffness stencils) plus a few rank-one terms refreshed every step (centre-of-mass
//! coupling `zeta = mu^T z`, orientation, translation velocities); see [`linsolve`].
//! For the nonlinear model the residual is evaluated exactly in O(n) from
//! [`crate::nonlinear::NonlinearModel`] (configuration-dependent inertia, velocity-product
//! forces from Lagrange's equations, exact normals and rotation).

mod bilinear;
mod error;
mod full;
mod linsolve;
mod period;
mod plant_dyn;
mod reduced;
mod stepper;
mod trajectory;

#[cfg(test)]
mod storage;
#[cfg(test)]
mod tests;

use crate::bilinear::BilinearModel;
use crate::geometry::Geometry;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use stepper::run;

pub use error::SimError;
pub use full::{step_matrix, StepMatrix};
pub use period::PeriodMap;
pub use stepper::PeriodEnd;
pub use trajectory::Trajectory;

/// Which equations to integrate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    /// The reduced model (10) with `v_y` a state.
    Reduced,
    /// The bilinear model (7) with every free translation velocity a state.
    Bilinear,
    /// The full nonlinear equations (6).
    Nonlinear,
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ModelKind::Reduced => "reduced",
            ModelKind::Bilinear => "bilinear",
            ModelKind::Nonlinear => "nonlinear",
        })
    }
}

/// The harmonic input `u(t) = S ramp(t) Re[z e^{j w t}]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Drive {
    /// Angular frequency `w`, rad/s.
    pub omega: f64,
    /// Complex amplitude of each actuator torque (N m), in joint order.
    pub z: Vec<Complex64>,
    /// Scale `S` applied to `z` (the amplitude study uses 1/8 .. 1).
    pub amplitude_scale: f64,
    /// Length of the smooth ramp, in periods (1 by default; 0 switches the input on at once).
    pub ramp_periods: f64,
    /// Higher harmonics `(h, z_h)` added to the input, `Re[z_h e^{j h w t}]` per actuator
    /// (empty for a single-harmonic gait); scaled and ramped like `z`.
    pub higher_harmonics: Vec<(usize, Vec<Complex64>)>,
}

impl Drive {
    /// A drive with the default ramp of one period.
    pub fn new(omega: f64, z: Vec<Complex64>, amplitude_scale: f64) -> Self {
        Drive { omega, z, amplitude_scale, ramp_periods: 1.0, higher_harmonics: Vec::new() }
    }

    /// The drive of every harmonic `(h, z_h)` of a gait (the first harmonic is `z`; an
    /// absent order 1 is zero).
    pub fn with_harmonics(omega: f64, harmonics: &[(usize, Vec<Complex64>)], amplitude_scale: f64) -> Self {
        let n = harmonics.first().map_or(0, |h| h.1.len());
        let z = harmonics.iter().find(|h| h.0 == 1).map_or_else(|| vec![Complex64::new(0.0, 0.0); n], |h| h.1.clone());
        let higher = harmonics.iter().filter(|h| h.0 != 1).cloned().collect();
        Drive { omega, z, amplitude_scale, ramp_periods: 1.0, higher_harmonics: higher }
    }

    /// The period `2 pi / w`.
    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega
    }

    /// The ramp factor at time `t`: C2 smoothstep `6x^5 - 15x^4 + 10x^3` of `t / (ramp T)`.
    pub fn ramp(&self, t: f64) -> f64 {
        let len = self.ramp_periods * self.period();
        if len <= 0.0 || t >= len {
            return 1.0;
        }
        let x = (t / len).max(0.0);
        x * x * x * (10.0 + x * (-15.0 + 6.0 * x))
    }

    /// `u(t)`, one torque per actuator.
    pub fn input(&self, t: f64) -> Vec<f64> {
        let f = self.amplitude_scale * self.ramp(t);
        let e = Complex64::from_polar(1.0, self.omega * t);
        let mut u: Vec<f64> = self.z.iter().map(|zj| f * (zj * e).re).collect();
        for (h, zh) in &self.higher_harmonics {
            let eh = Complex64::from_polar(1.0, *h as f64 * self.omega * t);
            for (uj, zj) in u.iter_mut().zip(zh) {
                *uj += f * (zj * eh).re;
            }
        }
        u
    }
}

/// The time-stepping rule (docs/simulate.md#time-stepping).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scheme {
    /// The implicit midpoint rule: second order, symplectic, and energy-exact for the
    /// quadratic parts, so the energy balance closes to rounding; but a mode it does not
    /// resolve (`w_k h >> 1`) keeps its amplitude almost undamped from step to step.
    #[default]
    Midpoint,
    /// The two-stage, stiffly accurate singly diagonally implicit Runge-Kutta method
    /// (Alexander's, `gamma = 1 - 1/sqrt 2`): second order and L-stable, so a mode it does
    /// not resolve loses nearly all of its amplitude within a step (the stability function
    /// tends to 0 as `w_k h` grows), as fast as or faster than the drag damps it in the
    /// exact equations; resolved modes are followed to second order. Each stage is one
    /// implicit solve of the midpoint form, so a step costs about two midpoint steps, and
    /// the energy balance closes only to the scheme's accuracy.
    Sdirk2,
}

/// `gamma = 1 - 1/sqrt(2)` of [`Scheme::Sdirk2`].
pub const SDIRK2_GAMMA: f64 = 1.0 - std::f64::consts::FRAC_1_SQRT_2;

impl Scheme {
    /// The step of the implicit midpoint solves the scheme is made of, for a time step `h`:
    /// `h` itself for the midpoint rule, `2 gamma h` for each SDIRK stage (a stage is a
    /// midpoint solve of that length from a shifted base state).
    pub fn stage_step(self, h: f64) -> f64 {
        match self {
            Scheme::Midpoint => h,
            Scheme::Sdirk2 => 2.0 * SDIRK2_GAMMA * h,
        }
    }

    /// Implicit solves per time step: one midpoint solve, or two SDIRK stages.
    pub fn stages(self) -> usize {
        match self {
            Scheme::Midpoint => 1,
            Scheme::Sdirk2 => 2,
        }
    }

    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Midpoint => "midpoint",
            Scheme::Sdirk2 => "sdirk2",
        }
    }
}

impl std::fmt::Display for Scheme {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Scheme {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "midpoint" => Ok(Scheme::Midpoint),
            "sdirk2" => Ok(Scheme::Sdirk2),
            other => Err(format!("`{other}` is no time-stepping scheme: use midpoint or sdirk2")),
        }
    }
}

/// Integration settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimOptions {
    /// Number of periods to simulate.
    pub periods: usize,
    /// Time steps per period.
    pub steps_per_period: usize,
    /// The mean velocity is taken over this many last periods.
    pub average_periods: usize,
    /// Keep every this many steps in the time series (1 = all).
    pub record_every: usize,
    /// Masses whose `z` is recorded (indices in theta); `None` picks a few (tips and roots of mid rows).
    pub recorded_masses: Option<Vec<usize>>,
    /// Initial forward velocity `v_y(0)` (the shape starts at rest, `theta = 0`).
    pub initial_forward_velocity: f64,
    /// Relative tolerance of the Newton iteration on the velocity increments (an iteration
    /// that stalls within a few hundred times this at the rounding floor also counts as converged).
    pub newton_tol: f64,
    /// Maximum Newton iterations per step.
    pub max_newton: usize,
    /// The Newton matrix is refreshed at least every this many steps (and whenever a step
    /// needed more than a few iterations or failed with a reused matrix).
    pub jacobian_reuse: usize,
    /// The target velocity to report; `None` takes the bilinear model's `v_y` where there is one.
    pub target_velocity: Option<f64>,
    /// The time-stepping rule.
    #[serde(default)]
    pub scheme: Scheme,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            periods: 10,
            steps_per_period: 200,
            average_periods: 2,
            record_every: 1,
            recorded_masses: None,
            initial_forward_velocity: 0.0,
            newton_tol: 1e-10,
            max_newton: 30,
            jacobian_reuse: 8,
            target_velocity: None,
            scheme: Scheme::Midpoint,
        }
    }
}

/// Sampled trajectories.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeSeries {
    /// Time, s.
    pub t: Vec<f64>,
    /// Forward velocity `v_y` (0 when y is fixed), m/s.
    pub forward_velocity: Vec<f64>,
    /// Velocity of the system centre of mass `r_t'` (x, y, z; 0 on fixed axes).
    pub velocity: Vec<[f64; 3]>,
    /// Position of the system centre of mass `r_t` (x, y, z; 0 on fixed axes).
    pub position: Vec<[f64; 3]>,
    /// Orientation (yaw, roll, pitch), rad (0 when rotation is fixed).
    pub orientation: Vec<[f64; 3]>,
    /// Indices (in theta) of the recorded masses.
    pub mass_ids: Vec<usize>,
    /// Body-frame displacement `z` of each recorded mass, one row per sample.
    pub mass_z: Vec<Vec<f64>>,
}

/// The energy balance over the whole run: actuator work = dissipation + change of stored energy.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyBalance {
    /// Actuator work `int u^T (T_a theta') dt`, J.
    pub actuator_work: f64,
    /// Dissipated energy `int q'^T R q' dt` (the damping of the simulated model), J.
    pub dissipated: f64,
    /// Stored (kinetic + elastic) energy at the start, J.
    pub stored_initial: f64,
    /// Stored energy at the end, J.
    pub stored_final: f64,
    /// `actuator_work - dissipated - (stored_final - stored_initial)`, J.
    pub residual: f64,
    /// `|residual| / max(|actuator_work|, dissipated)` (0 when nothing happened).
    pub relative_residual: f64,
}

/// Result of one simulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimResult {
    /// The equations integrated.
    pub model: ModelKind,
    /// Drive frequency, rad/s.
    pub omega: f64,
    /// Amplitude scale `S`.
    pub amplitude_scale: f64,
    /// Periods simulated.
    pub periods: usize,
    /// Time step, s.
    pub step: f64,
    /// Mean forward velocity over the last `average_periods` periods, m/s.
    pub mean_velocity: f64,
    /// Periods the mean is taken over.
    pub average_periods: usize,
    /// The target velocity (the gait's `v_y`), when known.
    pub target_velocity: Option<f64>,
    /// Energy bookkeeping.
    pub energy: EnergyBalance,
    /// Total Newton iterations.
    pub newton_iterations: usize,
    /// Largest Newton iteration count of one step.
    pub max_newton_per_step: usize,
    /// Newton matrices prepared (a step matrix is reused until it ages, see
    /// docs/simulate.md#time-stepping).
    pub newton_refreshes: usize,
    /// The time series.
    pub series: TimeSeries,
}

/// One model's equations in midpoint form, over `x = (theta', v)` (see the module docs).
pub(crate) trait Dynamics {
    /// Number of theta coordinates.
    fn n_theta(&self) -> usize;
    /// Inertial axis (0, 1, 2) of each velocity unknown after theta'.
    fn v_axes(&self) -> &[usize];
    /// Prepares the Newton matrix at the predicted midpoint.
    fn prepare(&mut self, theta_m: &[f64], x_m: &[f64], h: f64) -> Result<(), SimError>;
    /// Overwrites `r` with the Newton matrix's inverse applied to it.
    fn solve(&self, r: &mut [f64]);
    /// `h` times the residual of the midpoint equations for the increment `delta = x_1 - x_0`,
    /// with `bu = B u(t_m)`.
    fn residual(&self, theta_m: &[f64], x_m: &[f64], delta: &[f64], bu: &[f64], h: f64) -> Vec<f64>;
    /// `B u` over theta.
    fn input_force(&self, u: &[f64]) -> Vec<f64>;
    /// Stored (kinetic + elastic) energy.
    fn stored_energy(&self, theta: &[f64], x: &[f64]) -> f64;
    /// Dissipation rate `x^T R x`.
    fn dissipation(&self, theta: &[f64], x: &[f64]) -> f64;
}

/// A few masses worth recording: per wing, the root and tip masses of the middle row.
pub fn default_recorded_masses(geometry: &Geometry) -> Vec<usize> {
    let mut out = Vec::new();
    for (w, wing) in geometry.wings.iter().enumerate() {
        let rows: Vec<usize> = geometry.masses.iter().filter(|m| m.wing == w).map(|m| m.row).collect();
        let (Some(lo), Some(hi)) = (rows.iter().min(), rows.iter().max()) else { continue };
        let mid = (lo + hi) / 2;
        let in_row: Vec<usize> =
            (wing.first_mass..wing.first_mass + wing.n_masses).filter(|&i| geometry.masses[i].row == mid).collect();
        if let (Some(&a), Some(&b)) = (in_row.first(), in_row.last()) {
            out.push(a);
            if b != a {
                out.push(b);
            }
        }
    }
    out
}

/// Fewest steps per period that still resolve the drive (the midpoint rule samples it at
/// quarter periods at least).
const MIN_STEPS_PER_PERIOD: usize = 4;

/// The most time steps one run may take (periods times steps per period): about an hour at
/// 400 masses, far more at larger lattices; a bound that keeps the count from wrapping.
pub const MAX_STEPS: usize = 100_000_000;

pub(crate) fn validate(drive: &Drive, opts: &SimOptions, n_inputs: usize, n_masses: usize) -> Result<(), SimError> {
    if !(drive.omega.is_finite() && drive.omega > 0.0) {
        return Err(SimError::Invalid(format!("omega must be positive, got {}", drive.omega)));
    }
    if drive.z.len() != n_inputs || drive.higher_harmonics.iter().any(|h| h.1.len() != n_inputs || h.0 == 0) {
        return Err(SimError::Invalid(format!(
            "{} input amplitudes (or a harmonic of another length or order 0) for {} actuators",
            drive.z.len(),
            n_inputs
        )));
    }
    if drive.z.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) || !drive.amplitude_scale.is_finite() {
        return Err(SimError::Invalid("input amplitudes must be finite".into()));
    }
    if !(drive.ramp_periods.is_finite() && drive.ramp_periods >= 0.0) {
        return Err(SimError::Invalid("ramp_periods must be >= 0".into()));
    }
    if opts.periods == 0
        || opts.steps_per_period < MIN_STEPS_PER_PERIOD
        || opts.record_every == 0
        || opts.max_newton == 0
    {
        return Err(SimError::Invalid(format!(
            "need periods >= 1, steps_per_period >= {MIN_STEPS_PER_PERIOD}, record_every >= 1, max_newton >= 1"
        )));
    }
    // the step count is a product of two user-given numbers: bounded before it can wrap
    let steps = opts.periods.checked_mul(opts.steps_per_period).filter(|&s| s <= MAX_STEPS);
    if steps.is_none() {
        return Err(SimError::Invalid(format!(
            "{} periods of {} steps is more than the {MAX_STEPS} steps a run may take",
            opts.periods, opts.steps_per_period
        )));
    }
    if opts.average_periods == 0 || opts.average_periods > opts.periods {
        return Err(SimError::Invalid(format!(
            "average_periods must be in 1..={} (the simulated periods)",
            opts.periods
        )));
    }
    if let Some(ids) = &opts.recorded_masses {
        if let Some(bad) = ids.iter().find(|&&i| i >= n_masses) {
            return Err(SimError::Invalid(format!("recorded mass {bad} out of range (n = {n_masses})")));
        }
    }
    if !(opts.newton_tol > 0.0 && opts.initial_forward_velocity.is_finite()) {
        return Err(SimError::Invalid("newton_tol must be positive and the initial velocity finite".into()));
    }
    Ok(())
}

/// How far a simulation has got, reported to the observer of [`simulate_observed`] (for
/// progress displays, and for benchmarks that time the setup apart from the stepping).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SimProgress {
    /// The step matrices are built and factored; the first step comes next.
    SetUp,
    /// `done` of `of` periods are integrated.
    Period {
        /// Periods integrated so far.
        done: usize,
        /// Periods asked for.
        of: usize,
    },
}

/// An observer that ignores every report.
fn unobserved(_: SimProgress) {}

/// The step of one midpoint solve: the period over the steps, or its SDIRK stage's share.
fn stage_step(drive: &Drive, opts: &SimOptions) -> f64 {
    opts.scheme.stage_step(drive.period() / opts.steps_per_period as f64)
}

/// Simulates the reduced model (10): `J0 theta'' + D theta' + (K + v_y Lambda) theta = B u`,
/// `m_t v_y' + (a_y + theta^T Q_y theta) v_y + theta^T Lambda^T theta' = 0`, with `v_y` a state.
pub fn simulate_reduced(model: &BilinearModel, drive: &Drive, opts: &SimOptions) -> Result<SimResult, SimError> {
    simulate_observed(ModelKind::Reduced, model, drive, opts, &mut unobserved)
}

/// Simulates the bilinear model (7) with every free translation velocity a state:
/// `J0 theta'' + K theta + D theta' + L(theta) v = B u`, `m_t v' + L(theta)^T theta' + Q(theta) v = 0`.
pub fn simulate_bilinear(model: &BilinearModel, drive: &Drive, opts: &SimOptions) -> Result<SimResult, SimError> {
    simulate_observed(ModelKind::Bilinear, model, drive, opts, &mut unobserved)
}

/// Simulates the full nonlinear equations (6) of the model with this geometry:
/// `M(theta) q'' + h(theta, q') + K theta + R(theta) q' = B u` (Lagrange's equations,
/// [`crate::nonlinear::NonlinearModel::velocity_force`] for `h`). O(n) per Newton iteration
/// apart from the sparse solves with the constant factored part.
pub fn simulate_nonlinear(geometry: &Geometry, drive: &Drive, opts: &SimOptions) -> Result<SimResult, SimError> {
    nonlinear_observed(geometry, drive, opts, &mut unobserved)
}

fn nonlinear_observed(
    geometry: &Geometry,
    drive: &Drive,
    opts: &SimOptions,
    observe: &mut dyn FnMut(SimProgress),
) -> Result<SimResult, SimError> {
    let nl = crate::nonlinear::NonlinearModel::new(geometry);
    validate(drive, opts, nl.n_inputs(), geometry.n_masses())?;
    let mut d = full::Full::new(nl, stage_step(drive, opts))?;
    run(ModelKind::Nonlinear, &mut d, geometry, drive, opts, None, observe)
}

/// Simulates `kind` for a bilinear model (the nonlinear model is rebuilt from its geometry;
/// its target velocity is the bilinear model's `v_y` unless the options give one).
pub fn simulate(
    kind: ModelKind,
    model: &BilinearModel,
    drive: &Drive,
    opts: &SimOptions,
) -> Result<SimResult, SimError> {
    simulate_observed(kind, model, drive, opts, &mut unobserved)
}

/// [`simulate`], telling `observe` when the setup is done and after every period. The
/// result is the same as [`simulate`]'s, bit for bit.
pub fn simulate_observed(
    kind: ModelKind,
    model: &BilinearModel,
    drive: &Drive,
    opts: &SimOptions,
    observe: &mut dyn FnMut(SimProgress),
) -> Result<SimResult, SimError> {
    let geometry = &model.parts.geometry;
    let target = Some(model.parts.v_y);
    match kind {
        ModelKind::Reduced => {
            validate(drive, opts, model.n_inputs(), model.n_masses())?;
            let mut d = reduced::Reduced::new(model, stage_step(drive, opts))?;
            run(kind, &mut d, geometry, drive, opts, target, observe)
        }
        ModelKind::Bilinear => {
            validate(drive, opts, model.n_inputs(), model.n_masses())?;
            let mut d = bilinear::Bilinear::new(model, stage_step(drive, opts))?;
            run(kind, &mut d, geometry, drive, opts, target, observe)
        }
        ModelKind::Nonlinear => {
            let mut r = nonlinear_observed(geometry, drive, opts, observe)?;
            r.target_velocity = opts.target_velocity.or(target);
            Ok(r)
        }
    }
}
