//! Each actuator's peak torque against its torque limit, and the fastest speed the gait's
//! shape reaches within the limits (docs/gait-json.md#limits).
//!
//! The bilinear model's speed is quadratic in the input amplitude
//! (docs/model.md#the-bilinear-model): scaling every input by `s` scales the speed by `s^2`.
//! So the largest scale within the limits is `s = min_j limit_j / peak_j` over the limited
//! actuators, and the fastest speed of this gait's shape is `s^2 v_y` to leading order, a
//! bilinear prediction. The averaged equation (10) adds the amplitude-dependent drag
//! `th^H Q_y th` to `2 a_y`; its speed of the scaled shape is reported beside it.

use super::optimal::steady_speed;
use super::result::GaitResult;
use super::system::GaitSystem;
use faer::c64;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Samples per period and per harmonic order when a multi-harmonic input's peak is found by
/// sampling (the sampled peak is within `1 - cos(pi / 64)`, about 0.12 %, of the true peak).
pub const SAMPLES_PER_ORDER: usize = 64;

/// How the peaks were found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PeakMethod {
    /// One harmonic: the peak of `Re[z_j e^{j w t}]` is exactly `|z_j|`.
    Amplitude,
    /// Several harmonics: the largest `|u_j(t)|` over samples of one period.
    Sampled,
}

/// One actuator's peak torque and limit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActuatorLimit {
    /// Index into the inputs `u` (the columns of B).
    pub index: usize,
    /// Joint index (rows of `T_tau`), as in gait.json's `inputs`.
    pub joint: usize,
    /// Peak of `|u_j(t)|` over a period, N m.
    pub peak: f64,
    /// The torque limit, N m.
    pub limit: f64,
    /// `peak / limit`.
    pub ratio: f64,
}

/// gait.json's `limits`: the gait's torques against the model's torque limits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LimitReport {
    /// Number of actuators with a limit.
    pub actuators_limited: usize,
    /// The input index of the actuator with the largest `peak / limit`.
    pub worst_actuator: usize,
    /// Its joint index.
    pub worst_joint: usize,
    /// The largest `peak / limit`.
    pub worst_ratio: f64,
    /// `worst_ratio <= 1`.
    pub within_limits: bool,
    /// `s = 1 / worst_ratio`, the largest input scale within the limits (`null` when no
    /// limited actuator moves).
    pub scale: Option<f64>,
    /// `s^2 v_y`, m/s: the bilinear prediction of the fastest speed of this gait's shape
    /// within the limits, to leading order (`null` when no limited actuator moves).
    pub max_speed_within_limits: Option<f64>,
    /// The steady speed of the averaged equation (10) for the shape scaled by `s`, m/s,
    /// which keeps the drag term `th^H Q_y th` (`null` for multi-harmonic gaits, or when no
    /// limited actuator moves).
    pub max_speed_averaged: Option<f64>,
    /// How the peaks were found.
    pub peak_method: PeakMethod,
    /// Every limited actuator, in input order.
    pub per_actuator: Vec<ActuatorLimit>,
}

/// The peak of `|sum_h Re[z_h e^{j h phi}]|` over `phi` in one period.
fn peak_of(harmonics: &[(usize, c64)]) -> (f64, PeakMethod) {
    if let [(_, z)] = harmonics {
        return (z.norm(), PeakMethod::Amplitude);
    }
    let max_order = harmonics.iter().map(|h| h.0).max().unwrap_or(1).max(1);
    let n = SAMPLES_PER_ORDER * max_order;
    let peak = (0..n)
        .map(|k| {
            let phi = TAU * k as f64 / n as f64;
            harmonics.iter().map(|(h, z)| (z * c64::from_polar(1.0, *h as f64 * phi)).re).sum::<f64>().abs()
        })
        .fold(0.0, f64::max);
    (peak, PeakMethod::Sampled)
}

/// The limit report of `r` (solved on `sys`) under `sys.torque_limits`; `None` when no
/// actuator is limited, the gait has no inputs (a basic gait, an infeasible one), or the
/// limits do not match the gait's inputs.
pub fn limit_report(r: &GaitResult, sys: &GaitSystem) -> Option<LimitReport> {
    let limits = &sys.torque_limits;
    if r.inputs.is_empty() || limits.len() != r.inputs.len() || limits.iter().all(Option::is_none) {
        return None;
    }
    let harmonics = r.input_harmonics();
    let mut method = PeakMethod::Amplitude;
    let mut per_actuator = Vec::new();
    for (j, limit) in limits.iter().enumerate() {
        let Some(limit) = *limit else { continue };
        let hs: Vec<(usize, c64)> = harmonics.iter().filter_map(|(h, z)| z.get(j).map(|z| (*h, *z))).collect();
        let (peak, m) = peak_of(&hs);
        if m == PeakMethod::Sampled {
            method = m;
        }
        per_actuator.push(ActuatorLimit { index: j, joint: r.inputs[j].joint, peak, limit, ratio: peak / limit });
    }
    let worst = per_actuator.iter().max_by(|a, b| a.ratio.total_cmp(&b.ratio))?.clone();
    let scale = (worst.ratio > 0.0 && worst.ratio.is_finite()).then(|| 1.0 / worst.ratio);
    Some(LimitReport {
        actuators_limited: per_actuator.len(),
        worst_actuator: worst.index,
        worst_joint: worst.joint,
        worst_ratio: worst.ratio,
        within_limits: worst.ratio <= 1.0,
        scale,
        max_speed_within_limits: scale.map(|s| s * s * r.v_y),
        max_speed_averaged: scale.and_then(|s| averaged_speed(r, sys, s, method)),
        peak_method: method,
        per_actuator,
    })
}

/// The averaged-equation speed of `r`'s shape scaled by `s` (single-harmonic gaits whose
/// shape lives on `sys`'s coordinates).
fn averaged_speed(r: &GaitResult, sys: &GaitSystem, s: f64, method: PeakMethod) -> Option<f64> {
    let th: Vec<c64> = r.theta.theta().iter().map(|x| x * s).collect();
    (method == PeakMethod::Amplitude && th.len() == sys.n_theta && r.omega > 0.0)
        .then(|| steady_speed(sys, r.omega, &th))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_harmonic_peaks_at_its_amplitude() {
        let (p, m) = peak_of(&[(1, c64::new(3.0, -4.0))]);
        assert_eq!(m, PeakMethod::Amplitude);
        assert!((p - 5.0).abs() < 1e-15);
    }

    #[test]
    fn sampled_peak_matches_a_known_two_harmonic_signal() {
        // cos(phi) + cos(2 phi) peaks at phi = 0 with 2, and never reaches the bound 2 elsewhere
        let (p, m) = peak_of(&[(1, c64::new(1.0, 0.0)), (2, c64::new(1.0, 0.0))]);
        assert_eq!(m, PeakMethod::Sampled);
        assert!((p - 2.0).abs() < 1e-12, "{p}");
        // sin(phi) + sin(3 phi) / 3 peaks below its amplitude sum 4/3
        let (q, _) = peak_of(&[(1, c64::new(0.0, -1.0)), (3, c64::new(0.0, -1.0 / 3.0))]);
        let dense = (0..100_000).map(|k| {
            let t = TAU * k as f64 / 1e5;
            (t.sin() + (3.0 * t).sin() / 3.0).abs()
        });
        let truth = dense.fold(0.0, f64::max);
        assert!(q <= truth + 1e-12 && q > truth * (1.0 - 2e-3), "{q} vs {truth}");
        assert!(q < 4.0 / 3.0 - 1e-3, "the amplitude sum is only an upper bound");
    }
}
