//! The periodic steady state driven by a gait: shooting on the simulator's period map
//! (`wing_runtime::periodic`) and its `periodic.json` (docs/simulate.md#periodic-steady-states).

use super::Settings;
use crate::error::ReportError;
use crate::output::OutputDir;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;
use wing_runtime::gait::GaitResult;
use wing_runtime::periodic::{periodic_state, Forcing, Harmonic, PeriodicError, PeriodicOptions, PeriodicState, Start};
use wing_runtime::reduce::Reduction;
use wing_runtime::simulate::ModelKind;
use wing_runtime::BilinearModel;

/// The periodic state `x* = (theta, theta', v)` at `t = 0`, split by part.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StateParts {
    /// `theta` (mass displacements, then yaw, roll, pitch when the body rotates).
    pub theta: Vec<f64>,
    /// `theta'`.
    pub theta_dot: Vec<f64>,
    /// Translation velocities, one per entry of `velocity_axes`.
    pub velocity: Vec<f64>,
    /// Inertial axis (0 = x, 1 = y, 2 = z) of each velocity.
    pub velocity_axes: Vec<usize>,
}

/// `periodic.json`: the periodic steady state of one gait and its figures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PeriodicSummary {
    /// Model name.
    pub model: String,
    /// The equations.
    pub equations: ModelKind,
    /// The gait file.
    pub gait: String,
    /// Drive frequency, rad/s.
    pub omega: f64,
    /// Amplitude scale `S`.
    pub amplitude_scale: f64,
    /// Time steps per period of the period map.
    pub steps_per_period: usize,
    /// The time-stepping rule of the period map: `midpoint` or `sdirk2`.
    pub scheme: wing_runtime::simulate::Scheme,
    /// `|Phi_T(x) - x| / |x|` at the periodic state.
    pub residual: f64,
    /// The largest Floquet multiplier modulus (below 1: stable; the held neutral body angles left out).
    pub floquet_max: f64,
    /// The leading Floquet multiplier moduli found, largest first.
    pub floquet_leading: Vec<f64>,
    /// Whether the largest converged (otherwise `floquet_max` is the estimate after the most
    /// Arnoldi steps, and the largest may be larger).
    pub floquet_converged: bool,
    /// Mean forward (world y) velocity over a period, m/s.
    pub mean_velocity: f64,
    /// Mean velocity of the centre of mass (x, y, z), m/s.
    pub mean_velocity_vector: [f64; 3],
    /// Its length, m/s (independent of the neutral heading).
    pub speed: f64,
    /// The gait's target speed `v_y`, m/s.
    pub target_velocity: f64,
    /// `S^2 v_y`, m/s.
    pub predicted_velocity: f64,
    /// `mean(u^T u)`, N^2 m^2.
    pub effort: f64,
    /// Mean dissipated power, W.
    pub dissipated_power: f64,
    /// Mean actuator power, W.
    pub actuator_power: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Periods integrated in all.
    pub period_evaluations: usize,
    /// Wall time of the shooting, s.
    pub wall_s: f64,
    /// The periodic state (over the `R` reduced coordinates when `reduction` is present).
    pub state: StateParts,
    /// The reduced model the state was found on (`wingc simulate --periodic --modes R`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reduction: Option<Reduction>,
}

/// Finds the periodic state of `kind` driven by `gait` at the scale and step count of `s`,
/// started from the gait's linear prediction; returns it with its wall time.
pub fn run_periodic(
    kind: ModelKind,
    bil: &BilinearModel,
    gait: &GaitResult,
    s: &Settings,
) -> Result<(PeriodicState, f64), ReportError> {
    s.validate_periodic()?;
    s.validate_scale_for(gait)?;
    let forcing = forcing_of(gait, s);
    let th = gait.theta.theta();
    let start = if th.len() == bil.n_theta() { Start::Shape(th) } else { Start::Rest };
    let opts = PeriodicOptions { steps_per_period: s.steps_per_period, scheme: s.scheme, ..PeriodicOptions::default() };
    let t0 = Instant::now();
    let p = periodic_state(kind, bil, &forcing, &start, &opts).map_err(periodic_error)?;
    Ok((p, t0.elapsed().as_secs_f64()))
}

/// The periodic input of `gait` at the scale of `s`, every harmonic.
pub(crate) fn forcing_of(gait: &GaitResult, s: &Settings) -> Forcing {
    Forcing {
        omega: gait.omega,
        amplitude_scale: s.amplitude_scale,
        harmonics: gait.input_harmonics().into_iter().map(|(order, z)| Harmonic { order, z }).collect(),
    }
}

/// Bad input is the caller's; the rest is a failure of the shooting.
pub(crate) fn periodic_error(e: PeriodicError) -> ReportError {
    match e {
        PeriodicError::Invalid(_) => ReportError::Invalid(e.to_string()),
        _ => ReportError::Failed(e.to_string()),
    }
}

/// The summary of a periodic state driven by `gait` (read from `gait_name`).
pub fn periodic_summary(
    p: &PeriodicState,
    gait: &GaitResult,
    gait_name: &str,
    s: &Settings,
    wall_s: f64,
) -> PeriodicSummary {
    let nt = p.n_theta;
    PeriodicSummary {
        model: gait.model.clone(),
        equations: p.model,
        gait: gait_name.to_string(),
        omega: p.omega,
        amplitude_scale: s.amplitude_scale,
        steps_per_period: p.steps_per_period,
        scheme: s.scheme,
        residual: p.residual,
        floquet_max: p.floquet_max,
        floquet_leading: p.floquet_leading.clone(),
        floquet_converged: p.floquet_converged,
        mean_velocity: p.forward_velocity(),
        mean_velocity_vector: p.mean_velocity,
        speed: p.speed,
        target_velocity: gait.v_y,
        predicted_velocity: s.predicted_velocity(gait),
        effort: p.effort,
        dissipated_power: p.dissipated_power,
        actuator_power: p.actuator_power,
        iterations: p.iterations,
        period_evaluations: p.period_evaluations,
        wall_s,
        state: StateParts {
            theta: p.state[..nt].to_vec(),
            theta_dot: p.state[nt..2 * nt].to_vec(),
            velocity: p.state[2 * nt..].to_vec(),
            velocity_axes: p.velocity_axes.clone(),
        },
        reduction: None,
    }
}

/// Writes `periodic.json` into `dir`; returns its path. A time run's files an earlier run
/// left in `dir` are removed first (a directory holds one result).
pub fn write_periodic(dir: &Path, summary: &PeriodicSummary) -> Result<PathBuf, ReportError> {
    use super::output::{PERIODIC_MANIFEST, TIME_FILES, TIME_MANIFEST};
    let mut out = OutputDir::create(dir)?;
    out.remove_earlier(TIME_MANIFEST)?;
    out.remove_unwritten(&TIME_FILES)?;
    Ok(out.write_json(PERIODIC_MANIFEST, summary)?)
}
