//! Speed-scheduled gaits (docs/controllers.md#speed-schedules): the optimal gait of
//! Theorem 1 (docs/model.md#the-optimal-gait-theorem-1) designed at each speed of a grid,
//! with one consistent phase convention, and the evaluation a controller runs between the
//! grid points.
//!
//! - [`solve_schedule`] solves the grid (at a fixed frequency, or with the frequency searched
//!   per speed; on the full model or a reduced one) and measures the interpolation error at
//!   the grid midpoints against the gait solved there;
//! - [`ScheduleTables`] holds exactly the numbers a C header holds and evaluates
//!   `u(t) = Re[z(v_cmd) e^{j phi}]` and the joint references from the commanded speed and a
//!   phase accumulator the caller keeps.
//!
//! Interpolation: the gait of speed `v` needs `|z|^2` proportional to the thrust, which
//! balances the drag `a_y v`, so `z / sqrt(v)` changes little with `v`. Between the grid
//! speeds `v_k < v < v_{k+1}` the scaled phasors `q_k = z_k / sqrt(v_k)` are interpolated
//! linearly in `v` and multiplied by `sqrt(v)`; the frequency is interpolated linearly. The
//! eigenvector phase of each grid gait is arbitrary, so before interpolating each gait is
//! turned so that `<z_k, z_{k+1}> = z_k^H z_{k+1}` is real and positive.

pub mod solve;
pub mod tables;

pub use solve::{solve_schedule, ScheduleOptions};
pub use tables::{ScheduleStatus, ScheduleTables};

use crate::gait::result::Harmonic;
use crate::gait::{Branch, GaitError, Validity};
use crate::reduce::{ReduceError, Reduction};
use serde::{Deserialize, Serialize};

/// How the frequency of each grid gait is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrequencyMode {
    /// One frequency for every speed, rad/s.
    Fixed(f64),
    /// The global optimum over `[lo, hi]` rad/s, searched at each speed on `grid` points.
    Search {
        /// Lower end, rad/s.
        lo: f64,
        /// Upper end, rad/s.
        hi: f64,
        /// Log-spaced grid points of each search.
        grid: usize,
    },
}

/// Why a schedule cannot be made.
#[derive(Clone, Debug, PartialEq)]
pub enum ScheduleError {
    /// Bad arguments (speed range, grid size, frequency, buffer sizes).
    InvalidArgument(String),
    /// No gait reaches the speed at the frequency (or in the range).
    Infeasible {
        /// The target speed, m/s.
        speed: f64,
        /// What failed.
        why: String,
    },
    /// A gait computation failed.
    Gait(GaitError),
    /// The reduced model failed.
    Reduce(ReduceError),
}

impl std::fmt::Display for ScheduleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ScheduleError::InvalidArgument(why) => write!(f, "{why}"),
            ScheduleError::Infeasible { speed, why } => write!(f, "no gait for the speed {speed} m/s: {why}"),
            ScheduleError::Gait(e) => write!(f, "{e}"),
            ScheduleError::Reduce(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ScheduleError {}

impl From<GaitError> for ScheduleError {
    fn from(e: GaitError) -> Self {
        ScheduleError::Gait(e)
    }
}

impl From<ReduceError> for ScheduleError {
    fn from(e: ReduceError) -> Self {
        ScheduleError::Reduce(e)
    }
}

/// One grid gait, its phase aligned with the previous grid gait.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SchedulePoint {
    /// The speed the gait is designed for, m/s.
    pub speed: f64,
    /// Its frequency, rad/s.
    pub omega: f64,
    /// `gamma`: its mean actuation effort `mean(u^T u)`.
    pub gamma: f64,
    /// The inputs optimized over at this speed.
    pub branch: Branch,
    /// The input phasors `z`, one per actuator in the model's input order.
    pub z: Vec<Harmonic>,
    /// The joint-angle phasors `(T_tau th)_j` of the actuated joints, rad, same order.
    pub joints: Vec<Harmonic>,
    /// Averaged speed (10) of the full model under `z`, m/s (equals `speed` up to rounding
    /// on the full model; shows the reduction error on a reduced one).
    pub speed_check: f64,
    /// The small-amplitude check of the gait.
    pub validity: Option<Validity>,
    /// Each actuator's peak torque against its limit and the fastest speed of this point's
    /// shape within the limits (docs/gait-json.md#limits); absent when the model sets none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<crate::gait::LimitReport>,
}

/// The interpolation error at one grid midpoint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MidpointError {
    /// The midpoint speed `v_m`, m/s.
    pub speed: f64,
    /// Frequency of the gait solved at `v_m`, rad/s.
    pub omega_solved: f64,
    /// Interpolated frequency, rad/s.
    pub omega_interpolated: f64,
    /// `gamma` of the gait solved at `v_m`.
    pub effort_solved: f64,
    /// `mean(u^T u) = |z|^2 / 2` of the interpolated gait.
    pub effort_interpolated: f64,
    /// `effort_interpolated / effort_solved - 1`.
    pub effort_error: f64,
    /// Averaged speed (10) of the full model under the interpolated gait, m/s.
    pub speed_interpolated: f64,
    /// `speed_interpolated / v_m - 1`.
    pub speed_error: f64,
    /// Averaged speed (10) of the full model under the gait solved at `v_m`, m/s.
    pub speed_solved: f64,
}

/// A speed schedule: the grid gaits, the interpolation's measured error, warnings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Schedule {
    /// Model name.
    pub model: String,
    /// How the frequency was chosen.
    pub frequency: FrequencyMode,
    /// The interpolation rule (see the module docs): `sqrt_speed_scaled_linear`.
    pub interpolation: String,
    /// The actuated joints (rows of `T_tau`), in input order.
    pub joints: Vec<usize>,
    /// The grid gaits, by ascending speed.
    pub points: Vec<SchedulePoint>,
    /// The error at the midpoints between neighbouring grid speeds.
    pub midpoints: Vec<MidpointError>,
    /// The reduced model the gaits were solved on (`null`: the full model).
    pub reduction: Option<Reduction>,
    /// Validity warnings of the grid gaits and branch changes along the grid.
    pub warnings: Vec<String>,
}

/// The name of the interpolation rule of the module docs.
pub const INTERPOLATION: &str = "sqrt_speed_scaled_linear";

impl Schedule {
    /// The grid speeds, m/s.
    pub fn speeds(&self) -> Vec<f64> {
        self.points.iter().map(|p| p.speed).collect()
    }

    /// Largest `|effort_error|` and `|speed_error|` over the midpoints.
    pub fn worst_errors(&self) -> (f64, f64) {
        self.midpoints
            .iter()
            .fold((0.0, 0.0), |(e, s), m| (f64::max(e, m.effort_error.abs()), f64::max(s, m.speed_error.abs())))
    }
}
