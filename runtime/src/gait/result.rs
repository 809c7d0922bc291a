//! The gait result written to `gait.json`, following the reporting conventions of
//! docs/model.md#reporting-conventions.
//!
//! Every complex amplitude `x` is reported as `amplitude = |x|` (metres for masses, radians
//! for angles, N m for actuator torques) and `phase = arg(x) / (2 pi)` in `[0, 1)`, after one
//! global phase rotation shared by `theta` and `z`: the first mass (theta order) whose
//! amplitude is within `1e-9` relative of the largest gets phase 0. The time signal is
//! `x(t) = amplitude cos(w t + 2 pi phase) = Re[x e^{j w t}]`; `re`, `im` give `x` itself.
//!
//! Layout of [`GaitResult`] (serde field names; `null` marks "not applicable" or
//! "infeasible", never NaN):
//!
//! ```text
//! { "model", "kind": "optimal" | "basic", "omega", "period", "v_y",
//!   "cost_criterion": "effort" | "curvature" | "power" | "effort=1,power=0.5" | null,
//!   "branch": "full" | "symmetric" | "antisymmetric",
//!   "gamma": minimal mean cost to swim at v_y (null: infeasible at omega, or a basic gait),
//!   "basic": { lambda_o, ratio, min_omega, scale, speed, eigen_residual } | null,
//!   "inputs": [ { index, joint, kind, mass, wing, amplitude, phase, re, im } ],  // z, per actuator
//!   "theta": {
//!     "masses": [ { index, wing, row, span_index, position, amplitude, phase, re, im } ],
//!     "angles": [ { name: "yaw" | "roll" | "pitch", amplitude, phase, re, im } ],
//!     "roll", "pitch", "yaw",                                  // amplitudes, rad
//!     "symmetric_fraction", "antisymmetric_fraction",          // of sum |z_i|^2
//!     "wave_counts": [ { wing, station: "root" | "mid", span_index, n_masses, waves } ],
//!     "snapshots": [ { fraction: 0 | 0.25 | 0.5 | 0.75, t, theta: [..] } ] },
//!   "checks": { z_y_z, mean_u_u, cost, eigen_residual, speed } | null,
//!   "branches": { gamma_sym, gamma_anti, gamma_full, optimal, symmetry_defect } | null,
//!   "curve": { lo, hi, points: [ { omega, gamma, gamma_sym, gamma_anti } ],
//!              local_minima: [ { branch, omega, gamma, at_boundary } ], crossings: [..],
//!              optimum_omega, optimum_gamma, optimum_branch, evaluations } | null,
//!   "model_hash": "0x<16 hex digits>" | null,                 // the model solved for
//!   "tunables": { name: value } | null,                        // the parameters solved with
//!   "validity": { max_deflection, span, deflection_ratio, max_joint_angle, max_joint,
//!                 optimum_at_range_end, limits, warnings: [..] } | null }
//! ```
//!
//! The flat arrays for CSV/NPY writers are available through [`GaitResult::input_amplitudes`],
//! [`GaitResult::input_phases`], [`GaitResult::theta_amplitudes`], [`GaitResult::theta_phases`],
//! [`GaitResult::z`], [`ShapeReport::theta`] and the snapshot vectors.

use super::cost::Cost;
use super::search::Curve;
use super::system::{GaitSystem, Symmetry};
use super::theorem1::Branch;
use super::validity::{validity, Validity};
use crate::geometry::{Angle, Geometry, JointKind};
use faer::c64;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use wing_model::provenance::tunables_mismatch;

/// Masses within this fraction of the largest amplitude are candidates for the phase reference.
pub const PHASE_REFERENCE_TOL: f64 = 1e-9;

/// The unit factor `r` and the largest amplitude of `th[..n_masses]`: dividing by `r` gives the
/// first mass within [`PHASE_REFERENCE_TOL`] relative of the largest amplitude phase 0
/// (docs/model.md#reporting-conventions).
pub fn phase_reference(th: &[c64], n_masses: usize) -> (c64, f64) {
    let amax = th[..n_masses].iter().map(|x| x.norm()).fold(0.0, f64::max);
    if amax == 0.0 {
        return (c64::new(1.0, 0.0), 0.0);
    }
    let i = th[..n_masses].iter().position(|x| x.norm() >= amax * (1.0 - PHASE_REFERENCE_TOL)).unwrap_or(0);
    (th[i] / th[i].norm(), amax)
}

/// `arg(x) / (2 pi)` in `[0, 1)`.
pub fn phase_cycles(x: c64) -> f64 {
    let p = x.arg() / (2.0 * PI);
    let p = if p < 0.0 { p + 1.0 } else { p };
    if p >= 1.0 {
        0.0
    } else {
        p
    }
}

/// One complex amplitude in the reporting convention.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// `|x|`.
    pub amplitude: f64,
    /// `arg(x) / (2 pi)` in `[0, 1)`.
    pub phase: f64,
    /// `Re x` (after the global phase rotation).
    pub re: f64,
    /// `Im x`.
    pub im: f64,
}

impl Harmonic {
    /// Amplitude and phase of `x`.
    pub fn of(x: c64) -> Harmonic {
        Harmonic { amplitude: x.norm(), phase: phase_cycles(x), re: x.re, im: x.im }
    }

    /// The complex amplitude back.
    pub fn complex(&self) -> c64 {
        c64::new(self.re, self.im)
    }
}

/// One mass of `theta-hat`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MassEntry {
    /// Index in theta.
    pub index: usize,
    /// Wing index (declaration order).
    pub wing: usize,
    /// Chordwise row `k` within the wing (0 = smallest y).
    pub row: usize,
    /// Spanwise index `i >= 1`.
    pub span_index: usize,
    /// Nominal body-frame position, metres.
    pub position: [f64; 3],
    /// The vertical displacement `z_i`.
    #[serde(flatten)]
    pub value: Harmonic,
}

/// One orientation angle of `theta-hat`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AngleEntry {
    /// Which angle (`yaw`, `roll` or `pitch` in JSON).
    pub name: Angle,
    /// The angle, radians.
    #[serde(flatten)]
    pub value: Harmonic,
}

/// One actuator input of `z`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InputEntry {
    /// Index in `u`.
    pub index: usize,
    /// Index of its joint (row of `T_tau`).
    pub joint: usize,
    /// Kind of joint.
    pub kind: JointKind,
    /// The mass the joint sits at.
    pub mass: usize,
    /// Wing index.
    pub wing: usize,
    /// The torque `u_j`, N m.
    #[serde(flatten)]
    pub value: Harmonic,
}

/// A spanwise station where the chordwise waves are counted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Station {
    /// The root: span index 1.
    Root,
    /// Mid-span: span index `(N + 1) / 2`, N the largest on the wing.
    Mid,
}

impl std::fmt::Display for Station {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Station::Root => "root",
            Station::Mid => "mid",
        })
    }
}

/// Chordwise wave count at one spanwise station (docs/model.md#reporting-conventions): the phase unwrapped from tail
/// (smallest y) to head, `phase_head - phase_tail` in cycles, positive for a wave running head to tail.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WaveCount {
    /// Wing index.
    pub wing: usize,
    /// The station: root (span index 1) or mid-span.
    pub station: Station,
    /// The span index of the station.
    pub span_index: usize,
    /// Masses on the station.
    pub n_masses: usize,
    /// Waves along the chord.
    pub waves: f64,
}

/// `theta(t)` at one instant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// `t` as a fraction of the period (0, 0.25, 0.5, 0.75).
    pub fraction: f64,
    /// `t`, seconds.
    pub t: f64,
    /// `Re[th e^{j w t}]`, theta order (metres, then radians).
    pub theta: Vec<f64>,
}

/// The harmonic shape `theta-hat` reported per docs/model.md#reporting-conventions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShapeReport {
    /// Masses in theta order.
    pub masses: Vec<MassEntry>,
    /// Orientation angles (empty when rotation is fixed).
    pub angles: Vec<AngleEntry>,
    /// Body roll amplitude (radians), when rotation is free.
    pub roll: Option<f64>,
    /// Body pitch amplitude.
    pub pitch: Option<f64>,
    /// Body yaw amplitude.
    pub yaw: Option<f64>,
    /// Symmetric fraction of `sum |z_i|^2` (mirror-symmetric models).
    pub symmetric_fraction: Option<f64>,
    /// Antisymmetric fraction of `sum |z_i|^2`.
    pub antisymmetric_fraction: Option<f64>,
    /// Chordwise wave counts at the root and mid-span station of every wing.
    pub wave_counts: Vec<WaveCount>,
    /// `theta(t)` at `t = 0, T/4, T/2, 3T/4` (`T = 2 pi / w`; omitted for a shape without frequency).
    pub snapshots: Vec<Snapshot>,
}

impl ShapeReport {
    /// Reports `th` (already phase-normalized), with snapshots when `w > 0`.
    pub fn new(sys: &GaitSystem, th: &[c64], w: Option<f64>) -> ShapeReport {
        let g = &sys.geometry;
        let n = sys.n_masses;
        let masses = g
            .masses
            .iter()
            .enumerate()
            .map(|(i, m)| MassEntry {
                index: i,
                wing: m.wing,
                row: m.row,
                span_index: m.span_index,
                position: m.position,
                value: Harmonic::of(th[i]),
            })
            .collect();
        let angles: Vec<AngleEntry> = if g.rotation_free && th.len() >= n + 3 {
            Angle::ALL
                .iter()
                .enumerate()
                .map(|(a, &name)| AngleEntry { name, value: Harmonic::of(th[n + a]) })
                .collect()
        } else {
            Vec::new()
        };
        let amp = |name: Angle| angles.iter().find(|a| a.name == name).map(|a| a.value.amplitude);
        let (roll, pitch, yaw) = (amp(Angle::Roll), amp(Angle::Pitch), amp(Angle::Yaw));
        let fr = sys.symmetry.as_ref().and_then(|s: &Symmetry| s.fractions(th));
        let snapshots = match w {
            Some(w) if w > 0.0 => {
                let period = 2.0 * PI / w;
                // e^{j w t} at t = kT/4 is j^k
                let rot = [c64::new(1.0, 0.0), c64::new(0.0, 1.0), c64::new(-1.0, 0.0), c64::new(0.0, -1.0)];
                (0..4)
                    .map(|k| Snapshot {
                        fraction: k as f64 / 4.0,
                        t: period * k as f64 / 4.0,
                        theta: th.iter().map(|x| (x * rot[k]).re).collect(),
                    })
                    .collect()
            }
            _ => Vec::new(),
        };
        ShapeReport {
            masses,
            angles,
            roll,
            pitch,
            yaw,
            symmetric_fraction: fr.map(|f| f.0),
            antisymmetric_fraction: fr.map(|f| f.1),
            wave_counts: wave_counts(sys, th),
            snapshots,
        }
    }

    /// The complex amplitudes of theta back (theta order).
    pub fn theta(&self) -> Vec<c64> {
        self.masses.iter().map(|m| m.value.complex()).chain(self.angles.iter().map(|a| a.value.complex())).collect()
    }
}

/// The wave counts of `th` at the root and mid-span stations of every wing.
pub fn wave_counts(sys: &GaitSystem, th: &[c64]) -> Vec<WaveCount> {
    let g = &sys.geometry;
    let mut out = Vec::new();
    for (wi, w) in g.wings.iter().enumerate() {
        let range = w.first_mass..w.first_mass + w.n_masses;
        let n_span = range.clone().map(|i| g.masses[i].span_index).max().unwrap_or(0);
        if n_span == 0 {
            continue;
        }
        let mid = n_span.div_ceil(2);
        for (station, si) in [(Station::Root, 1usize), (Station::Mid, mid)] {
            let mut along: Vec<usize> = range.clone().filter(|&i| g.masses[i].span_index == si).collect();
            along.sort_by(|&a, &b| g.masses[a].position[1].total_cmp(&g.masses[b].position[1]));
            let phases: Vec<f64> = along.iter().map(|&i| phase_cycles(th[i])).collect();
            out.push(WaveCount {
                wing: wi,
                station,
                span_index: si,
                n_masses: along.len(),
                waves: unwrapped_span(&phases),
            });
        }
    }
    out
}

/// `p_last - p_first` after unwrapping the phase sequence `p` (cycles): every step is
/// taken in `[-1/2, 1/2)`.
pub fn unwrapped_span(p: &[f64]) -> f64 {
    let mut total = 0.0;
    for w in p.windows(2) {
        let mut d = w[1] - w[0];
        d -= (d + 0.5).floor();
        total += d;
    }
    total
}

/// The residual checks of an optimal gait.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checks {
    /// `z^H Y z` (1 by normalization).
    pub z_y_z: f64,
    /// `mean(u^T u) = z^H z / 2` (equals gamma for the effort criterion).
    pub mean_u_u: f64,
    /// `z^H X z`, the cost of the returned gait (equals gamma).
    pub cost: f64,
    /// `||Y z - lambda X z|| / (|lambda| ||X z||)`.
    pub eigen_residual: f64,
    /// The steady speed of the averaged rectifier equation for this gait,
    /// `th^H S(w) th / (2 a_y + th^H Q_y th)` (equals `v_y`).
    pub speed: f64,
}

/// The two branches of a mirror-symmetric model at the gait's frequency.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BranchValues {
    /// `gamma_sym(w)` (`None`: infeasible).
    pub gamma_sym: Option<f64>,
    /// `gamma_anti(w)`.
    pub gamma_anti: Option<f64>,
    /// `gamma(w)` over all inputs (equals the better branch for an exactly symmetric model).
    pub gamma_full: Option<f64>,
    /// The cheaper one (`None` when both are infeasible).
    pub optimal: Option<Branch>,
    /// Largest relative coupling of the model matrices between the symmetric and antisymmetric
    /// subspaces (0 for an exactly symmetric model: then the full optimum is the better branch).
    pub symmetry_defect: f64,
}

/// Figures of a basic gait (8).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BasicInfo {
    /// `lambda_o`: the ratio of thrust to curvature is `w lambda_o`.
    pub lambda_o: f64,
    /// `w lambda_o` at the gait's frequency.
    pub ratio: f64,
    /// Frequency below which no amplitude of this shape reaches `v_y`.
    pub min_omega: f64,
    /// The scale `s` applied to the unit shape (`None`: below `min_omega`, the unit shape is reported).
    pub scale: Option<f64>,
    /// Steady speed of the scaled shape (equals `v_y` when `scale` is set).
    pub speed: Option<f64>,
    /// Eigen-residual of `(j S) th = lambda Y_c th`.
    pub eigen_residual: f64,
    /// `|B z - A(w) th| / |A(w) th|` for the least-squares torques `z` of the scaled shape:
    /// the actuators produce the shape (and `inputs` holds `z`) when it is at most
    /// [`super::optimal::REACHABLE`]; absent for the unit shape (docs/solver.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_residual: Option<f64>,
}

/// Which gait a [`GaitResult`] holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GaitKind {
    /// The basic gait (8): the best shape for the curvature it costs, inputs not solved for.
    Basic,
    /// The globally optimal gait of Theorem 1.
    Optimal,
    /// A gait refined on the nonlinear equations (6) (docs/refinement.md): its `inputs` are
    /// the first harmonic, `harmonics` holds every harmonic.
    Refined,
}

impl std::fmt::Display for GaitKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            GaitKind::Basic => "basic",
            GaitKind::Optimal => "optimal",
            GaitKind::Refined => "refined",
        })
    }
}

/// `gait.json` writes the cost criterion as its text form (`effort`, `effort,power=0.5`).
mod cost_text {
    use super::Cost;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(cost: &Option<Cost>, s: S) -> Result<S::Ok, S::Error> {
        match cost {
            Some(c) => s.collect_str(c),
            None => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Cost>, D::Error> {
        Option::<String>::deserialize(d)?.map(|t| t.parse().map_err(serde::de::Error::custom)).transpose()
    }
}

/// `gait.json`: an optimal (Theorem 1) or basic gait with its checks and the cost curve.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct GaitResult {
    /// Model name.
    pub model: String,
    /// Optimal (Theorem 1) or basic (8).
    pub kind: GaitKind,
    /// Frequency `w`, rad/s.
    pub omega: f64,
    /// Period `2 pi / w`, s.
    pub period: f64,
    /// Target speed `v_y`, m/s.
    pub v_y: f64,
    /// The cost criterion (optimal gaits), written as its text form.
    #[serde(with = "cost_text")]
    pub cost_criterion: Option<Cost>,
    /// The inputs optimized over.
    pub branch: Branch,
    /// `gamma(w)`, the minimal cost to swim at `v_y` (optimal gaits).
    pub gamma: Option<f64>,
    /// The basic gait's figures (basic gaits).
    pub basic: Option<BasicInfo>,
    /// The inputs `z` (optimal gaits; empty for basic).
    pub inputs: Vec<InputEntry>,
    /// `theta-hat`.
    pub theta: ShapeReport,
    /// Residual checks (optimal gaits).
    pub checks: Option<Checks>,
    /// Both branches at `w` (mirror-symmetric models).
    pub branches: Option<BranchValues>,
    /// The cost curve `gamma(w)` when the gait came from a search.
    pub curve: Option<Curve>,
    /// The model hash of the model the gait was solved for, `0x` and 16 hex digits
    /// (docs/gait-json.md); `null` when unknown (files written before it existed).
    #[serde(default)]
    pub model_hash: Option<String>,
    /// The tunable parameter values the gait was solved with, name -> value (`null` when
    /// unknown).
    #[serde(default)]
    pub tunables: Option<BTreeMap<String, f64>>,
    /// The small-amplitude check of the shape and, for a search, whether the optimum sits at
    /// a range end, with warnings (docs/gait-json.md#validity); `null` when not computed (a
    /// basic gait's unit shape, an infeasible gait, files written before it existed).
    #[serde(default)]
    pub validity: Option<Validity>,
    /// Every input harmonic of a multi-harmonic gait (refined gaits), so that
    /// `u_j(t) = sum_h Re[z_hj e^{j h w t}]`; absent for single-harmonic gaits, whose input
    /// is `inputs` alone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub harmonics: Option<Vec<InputHarmonic>>,
}

/// One harmonic of a gait's input in gait.json: `Re[z_j e^{j order w t}]` per actuator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InputHarmonic {
    /// The harmonic order `h >= 1`.
    pub order: usize,
    /// `z_hj` per actuator, in the usual input order.
    pub inputs: Vec<ReIm>,
}

/// A complex number as `{re, im}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReIm {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

pub use wing_model::provenance::TUNABLE_RTOL;

/// `0x` and 16 lower-case hex digits: the form of [`GaitResult::model_hash`].
pub fn model_hash_text(hash: u64) -> String {
    format!("0x{hash:016x}")
}

impl GaitResult {
    /// The result with what it was computed from: the model's hash and the tunable values.
    pub fn with_provenance(mut self, model_hash: u64, tunables: &[(String, f64)]) -> Self {
        self.model_hash = Some(model_hash_text(model_hash));
        self.tunables = Some(tunables.iter().cloned().collect());
        self
    }

    /// Recomputes [`GaitResult::validity`] from the reported shape over the lattice of `g`
    /// and the curve; `None` when there is no gait to judge (infeasible, or an unscaled
    /// basic shape).
    pub fn refresh_validity(&mut self, g: &Geometry) {
        let unscaled = self.basic.as_ref().is_some_and(|b| b.scale.is_none());
        let infeasible = self.basic.is_none() && self.gamma.is_none();
        self.validity = if unscaled || infeasible || self.theta.masses.is_empty() {
            None
        } else {
            Some(validity(g, &self.theta.theta(), self.curve.as_ref()))
        };
    }

    /// Input entries of `z` (phase-normalized).
    pub fn input_entries(sys: &GaitSystem, z: &[c64]) -> Vec<InputEntry> {
        let g = &sys.geometry;
        g.actuated_joints()
            .into_iter()
            .enumerate()
            .map(|(i, j)| {
                let joint = &g.joints[j];
                InputEntry {
                    index: i,
                    joint: j,
                    kind: joint.kind,
                    mass: joint.mass,
                    wing: joint.wing,
                    value: Harmonic::of(z[i]),
                }
            })
            .collect()
    }

    /// Why this gait does not belong to the model with hash `model_hash` at the tunable
    /// values `tunables`, naming both sides; `None` when it does. A gait that recorded
    /// neither (written before they existed) is not checked; one that recorded only one of
    /// them has been edited and is refused.
    pub fn provenance_mismatch(&self, model_hash: u64, tunables: &[(String, f64)]) -> Option<String> {
        let mut problems = Vec::new();
        let ours = model_hash_text(model_hash);
        if let Some(h) = self.model_hash.as_deref().filter(|h| **h != ours) {
            problems.push(format!("it was solved for model hash {h}, the model's hash is {ours}"));
        }
        if let Some(problem) = self.tunables.as_ref().and_then(|r| tunables_mismatch(r, tunables)) {
            problems.push(problem);
        }
        // the two are written together (`with_provenance`); a file without either predates
        // them, a file with one only has been edited and proves nothing
        match (&self.model_hash, &self.tunables) {
            (Some(_), None) => problems.push("it records a model hash but not the tunables it was solved at".into()),
            (None, Some(_)) => problems.push("it records its tunables but not the model hash".into()),
            _ => {}
        }
        (!problems.is_empty())
            .then(|| format!("the gait of model `{}` is foreign: {}", self.model, problems.join("; ")))
    }

    /// Every harmonic `(order, z_h)` of the input: `harmonics` when present, else the
    /// first harmonic `inputs`.
    pub fn input_harmonics(&self) -> Vec<(usize, Vec<c64>)> {
        match &self.harmonics {
            Some(hs) if !hs.is_empty() => {
                hs.iter().map(|h| (h.order, h.inputs.iter().map(|v| c64::new(v.re, v.im)).collect())).collect()
            }
            _ => vec![(1, self.z())],
        }
    }

    /// The complex inputs `z` back.
    pub fn z(&self) -> Vec<c64> {
        self.inputs.iter().map(|e| e.value.complex()).collect()
    }

    /// Amplitudes of `z` (for CSV/NPY writers).
    pub fn input_amplitudes(&self) -> Vec<f64> {
        self.inputs.iter().map(|e| e.value.amplitude).collect()
    }

    /// Phases of `z` in cycles.
    pub fn input_phases(&self) -> Vec<f64> {
        self.inputs.iter().map(|e| e.value.phase).collect()
    }

    /// Amplitudes of theta (masses then angles).
    pub fn theta_amplitudes(&self) -> Vec<f64> {
        self.theta
            .masses
            .iter()
            .map(|m| m.value.amplitude)
            .chain(self.theta.angles.iter().map(|a| a.value.amplitude))
            .collect()
    }

    /// Phases of theta in cycles.
    pub fn theta_phases(&self) -> Vec<f64> {
        self.theta.masses.iter().map(|m| m.value.phase).chain(self.theta.angles.iter().map(|a| a.value.phase)).collect()
    }
}
