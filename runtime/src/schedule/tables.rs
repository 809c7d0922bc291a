//! The numbers of a schedule as a controller holds them, and their evaluation: the same
//! arrays and the same operations, in the same order, as the emitted C function
//! (docs/controllers.md#speed-schedules), so that Rust and C agree to rounding.

use super::{Schedule, ScheduleError};
use faer::c64;
use std::f64::consts::TAU;

/// Where a commanded speed fell on the grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScheduleStatus {
    /// Inside `[v_lo, v_hi]`: interpolated.
    InRange,
    /// Below the lowest grid speed (or not a number): the lowest speed's gait is used.
    Below,
    /// Above the highest grid speed: the highest speed's gait is used.
    Above,
}

impl ScheduleStatus {
    /// The C function's return value: 0 in range, 1 below, 2 above.
    pub fn code(self) -> i32 {
        match self {
            ScheduleStatus::InRange => 0,
            ScheduleStatus::Below => 1,
            ScheduleStatus::Above => 2,
        }
    }
}

/// The grid, the frequencies and the scaled phasors `q_k = z_k / sqrt(v_k)` (inputs and
/// joint angles, real and imaginary parts, one row per grid speed).
#[derive(Clone, Debug, PartialEq)]
pub struct ScheduleTables {
    /// Grid speeds, ascending, m/s.
    pub speeds: Vec<f64>,
    /// Frequencies, rad/s.
    pub omegas: Vec<f64>,
    /// `Re q` of the inputs, `[k][j]`.
    pub u_re: Vec<Vec<f64>>,
    /// `Im q` of the inputs.
    pub u_im: Vec<Vec<f64>>,
    /// `Re q` of the actuated joints' angles.
    pub joint_re: Vec<Vec<f64>>,
    /// `Im q` of the actuated joints' angles.
    pub joint_im: Vec<Vec<f64>>,
}

impl ScheduleTables {
    /// The tables of `s`.
    pub fn new(s: &Schedule) -> ScheduleTables {
        let scaled = |f: &dyn Fn(&super::SchedulePoint) -> Vec<f64>| -> Vec<Vec<f64>> {
            s.points.iter().map(|p| f(p).into_iter().map(|x| x / p.speed.sqrt()).collect()).collect()
        };
        ScheduleTables {
            speeds: s.speeds(),
            omegas: s.points.iter().map(|p| p.omega).collect(),
            u_re: scaled(&|p| p.z.iter().map(|h| h.re).collect()),
            u_im: scaled(&|p| p.z.iter().map(|h| h.im).collect()),
            joint_re: scaled(&|p| p.joints.iter().map(|h| h.re).collect()),
            joint_im: scaled(&|p| p.joints.iter().map(|h| h.im).collect()),
        }
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.u_re.first().map_or(0, Vec::len)
    }

    /// Number of joint references.
    pub fn n_joints(&self) -> usize {
        self.joint_re.first().map_or(0, Vec::len)
    }

    /// The segment `k`, the fraction `t` in it, the clamped speed and the status of `v_cmd`.
    fn locate(&self, v_cmd: f64) -> (usize, f64, f64, ScheduleStatus) {
        let s = &self.speeds;
        let n = s.len();
        // `!(v >= lo)` also catches NaN, as the C code does
        let (v, status) = if !(v_cmd >= s[0]) {
            (s[0], ScheduleStatus::Below)
        } else if v_cmd > s[n - 1] {
            (s[n - 1], ScheduleStatus::Above)
        } else {
            (v_cmd, ScheduleStatus::InRange)
        };
        let mut k = 0;
        while k + 2 < n && v >= s[k + 1] {
            k += 1;
        }
        (k, (v - s[k]) / (s[k + 1] - s[k]), v, status)
    }

    /// The interpolated frequency and phasors `z(v)` and joint phasors at `v_cmd` (clamped).
    pub fn phasors_at(&self, v_cmd: f64) -> (f64, Vec<c64>, Vec<c64>, ScheduleStatus) {
        let (k, t, v, status) = self.locate(v_cmd);
        let root = v.sqrt();
        let lerp = |a: &[Vec<f64>], j: usize| a[k][j] + t * (a[k + 1][j] - a[k][j]);
        let z = (0..self.n_inputs()).map(|j| c64::new(lerp(&self.u_re, j), lerp(&self.u_im, j)) * root).collect();
        let a = (0..self.n_joints()).map(|j| c64::new(lerp(&self.joint_re, j), lerp(&self.joint_im, j)) * root).collect();
        let w = self.omegas[k] + t * (self.omegas[k + 1] - self.omegas[k]);
        (w, z, a, status)
    }

    /// One controller tick: advances `phase` by `w(v_cmd) dt` (wrapped to `[0, 2 pi)`), then
    /// writes `u_j = Re[z_j(v_cmd) e^{j phase}]` and the joint references likewise. The
    /// buffers must hold exactly [`ScheduleTables::n_inputs`] and
    /// [`ScheduleTables::n_joints`] values.
    pub fn eval(
        &self,
        v_cmd: f64,
        dt: f64,
        phase: &mut f64,
        u: &mut [f64],
        joint_ref: &mut [f64],
    ) -> Result<ScheduleStatus, ScheduleError> {
        if u.len() != self.n_inputs() || joint_ref.len() != self.n_joints() {
            return Err(ScheduleError::InvalidArgument(format!(
                "the schedule writes {} inputs and {} joint references, the buffers hold {} and {}",
                self.n_inputs(),
                self.n_joints(),
                u.len(),
                joint_ref.len()
            )));
        }
        let (k, t, v, status) = self.locate(v_cmd);
        let w = self.omegas[k] + t * (self.omegas[k + 1] - self.omegas[k]);
        let mut p = (*phase + w * dt) % TAU;
        if p < 0.0 {
            p += TAU;
        }
        *phase = p;
        let (c, s) = (p.cos(), p.sin());
        let root = v.sqrt();
        let fill = |re: &[Vec<f64>], im: &[Vec<f64>], out: &mut [f64]| {
            for (j, o) in out.iter_mut().enumerate() {
                let a = re[k][j] + t * (re[k + 1][j] - re[k][j]);
                let b = im[k][j] + t * (im[k + 1][j] - im[k][j]);
                *o = root * (a * c - b * s);
            }
        };
        fill(&self.u_re, &self.u_im, u);
        fill(&self.joint_re, &self.joint_im, joint_ref);
        Ok(status)
    }
}
