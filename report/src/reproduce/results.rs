//! What the study measured, as written to `results.json` and rendered as the report.

use serde::Serialize;

/// One natural mode in the report.
#[derive(Clone, Debug, Serialize)]
pub struct ModeRow {
    /// Position among the elastic modes (1 = lowest).
    pub order: usize,
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// Frequency, Hz.
    pub hertz: f64,
    /// `symmetric`, `antisymmetric` or `-`.
    pub class: String,
}

/// The stiffness calibration (docs/model.md#paper-targets-and-calibration).
#[derive(Clone, Debug, Serialize)]
pub struct Calibration {
    /// The tunable scaled.
    pub param: String,
    /// Its value in the model file.
    pub default_value: f64,
    /// The lowest elastic frequency at the default value, rad/s.
    pub default_first_omega: f64,
    /// The calibrated value.
    pub value: f64,
    /// The lowest elastic frequency at the calibrated value (the target is 4 rad/s).
    pub first_omega: f64,
    /// The value every other result of the study uses: the model file's own where the
    /// calibration reproduces it to [`super::FILE_AGREEMENT`] relative, so that the study's
    /// gaits are those of the model files as shipped (no `--set` needed to reuse them), else
    /// the calibrated value (then passed as `--set` in the rerun commands).
    pub used_value: f64,
    /// Rigid modes skipped (by count).
    pub rigid: usize,
    /// The lowest elastic modes at the value used.
    pub modes: Vec<ModeRow>,
}

/// Figures of the basic gait of one wing.
#[derive(Clone, Debug, Serialize)]
pub struct BasicSummary {
    /// Model name.
    pub model: String,
    /// Frequency the shape is scaled at, rad/s.
    pub omega: f64,
    /// `lambda_o`.
    pub lambda_o: f64,
    /// Frequency below which the shape cannot reach v_y, rad/s.
    pub min_omega: f64,
    /// Target speed, m/s.
    pub v_y: f64,
    /// Largest |z_i| of the scaled shape, m.
    pub max_amplitude: f64,
    /// Chordwise waves at the root station.
    pub waves_root: f64,
    /// Chordwise waves at mid-span.
    pub waves_mid: f64,
    /// Fraction of spanwise neighbour pairs whose amplitude grows outward.
    pub outward_growth: f64,
    /// Correlation of the amplitude with the span coordinate `sp`.
    pub corr_span: f64,
    /// Correlation of the amplitude with the distance from the root chord's midpoint.
    pub corr_radial: f64,
    /// The small-amplitude warnings of the gait (docs/gait-json.md#validity).
    pub warnings: Vec<String>,
    /// The result directory (relative to the output root).
    pub dir: String,
}

/// Figures of the optimal gait at one frequency.
#[derive(Clone, Debug, Serialize)]
pub struct OptimalSummary {
    /// Frequency, rad/s.
    pub omega: f64,
    /// `gamma(w)` of the gait.
    pub gamma: f64,
    /// The branch of the gait.
    pub branch: String,
    /// `gamma_sym(w)`.
    pub gamma_sym: Option<f64>,
    /// `gamma_anti(w)`.
    pub gamma_anti: Option<f64>,
    /// Symmetric fraction of sum |z_i|^2.
    pub symmetric_fraction: f64,
    /// Antisymmetric fraction.
    pub antisymmetric_fraction: f64,
    /// Body roll amplitude, rad.
    pub roll: f64,
    /// Body pitch amplitude, rad.
    pub pitch: f64,
    /// Body yaw amplitude, rad.
    pub yaw: f64,
    /// Largest |z_i|, m.
    pub max_amplitude: f64,
    /// The model's largest wing span, m (from the gait's small-amplitude check; NaN when
    /// the gait has none).
    pub span: f64,
    /// Chordwise waves at the root station of the right wing.
    pub waves_root: f64,
    /// Chordwise waves at mid-span of the right wing.
    pub waves_mid: f64,
    /// The small-amplitude warnings of the gait (docs/gait-json.md#validity).
    pub warnings: Vec<String>,
    /// The result directory.
    pub dir: String,
}

/// The global search.
#[derive(Clone, Debug, Serialize)]
pub struct SearchSummary {
    /// Range, rad/s.
    pub lo: f64,
    /// Range, rad/s.
    pub hi: f64,
    /// Global optimum frequency.
    pub optimum_omega: f64,
    /// `gamma` there.
    pub optimum_gamma: f64,
    /// Its branch.
    pub optimum_branch: String,
    /// Branch crossings, rad/s, with the cost there.
    pub crossings: Vec<(f64, f64)>,
    /// Refined local minima `(branch, w, gamma)`, best first.
    pub local_minima: Vec<(String, f64, f64)>,
    /// The result directory.
    pub dir: String,
}

/// One claim of the paper (docs/model.md#paper-targets-and-calibration) with our measurement and verdict.
#[derive(Clone, Debug, Serialize)]
pub struct Claim {
    /// `7.1a`, ...
    pub id: String,
    /// The paper's words.
    pub paper: String,
    /// What the model gives.
    pub measured: String,
    /// `holds`, `differs` or `cannot be judged`.
    pub verdict: String,
    /// Why.
    pub reason: String,
}

/// A figure with its caption.
#[derive(Clone, Debug, Serialize)]
pub struct FigureRef {
    /// Path of the PNG relative to the output root (an SVG sits beside it).
    pub png: String,
    /// Caption.
    pub caption: String,
}

/// An animated 3D view of a gait (docs/view.md): the GIF shown in the report, and the glTF
/// binary and HTML player of the same scene.
#[derive(Clone, Debug, Serialize)]
pub struct AnimationRef {
    /// The animated GIF, relative to the output root.
    pub gif: String,
    /// The glTF binary.
    pub glb: String,
    /// The self-contained HTML player.
    pub html: String,
    /// Caption.
    pub caption: String,
}

/// Everything `reproduce` measured: written as `results.json`, rendered as the report.
#[derive(Clone, Debug, Serialize)]
pub struct Results {
    /// wingc version.
    pub version: String,
    /// Calibration and modes.
    pub calibration: Calibration,
    /// Basic gaits.
    pub basic: Vec<BasicSummary>,
    /// Optimal gaits at 4 and 8 rad/s.
    pub optimal: Vec<OptimalSummary>,
    /// The search.
    pub search: SearchSummary,
    /// Simulation checks (empty when the simulator is not available).
    pub simulation: Vec<SimRow>,
    /// The mesh convergence study of `--deep` (null without it).
    pub convergence: Option<crate::converge::Convergence>,
    /// The nonlinear refinements of `--deep` at w = 4, w = 8 and the global optimum (null
    /// without it).
    pub refinement: Option<Vec<RefinementRow>>,
    /// Claims.
    pub claims: Vec<Claim>,
    /// Figures.
    pub figures: Vec<FigureRef>,
    /// Animated 3D views of the optimal gaits.
    pub animations: Vec<AnimationRef>,
    /// Commands that recompute each part.
    pub rerun: Vec<(String, String)>,
    /// Seconds per step.
    pub timing: Vec<(String, f64)>,
}

/// One refinement of the `--deep` study (docs/refinement.md): the Theorem-1 gait at one
/// frequency refined on the nonlinear equations (6).
#[derive(Clone, Debug, Default, Serialize)]
pub struct RefinementRow {
    /// `w = 4`, `w = 8`, `global optimum`.
    pub label: String,
    /// Frequency, rad/s.
    pub omega: f64,
    /// `gamma(w)` of Theorem 1, N^2 m^2.
    pub bilinear_gamma: Option<f64>,
    /// The nonlinear periodic speed of the Theorem-1 gait, m/s.
    pub theorem1_speed: Option<f64>,
    /// The scale S of the Theorem-1 input that swims at v_y (None: scaling does not reach it).
    pub amplitude_only_scale: Option<f64>,
    /// The effort of that scaled gait, N^2 m^2.
    pub amplitude_only_effort: Option<f64>,
    /// The refined gait's effort (the fastest gait's when v_y was not reached), N^2 m^2.
    pub refined_effort: Option<f64>,
    /// Its nonlinear periodic speed, m/s.
    pub refined_speed: Option<f64>,
    /// v_y, m/s.
    pub target_velocity: f64,
    /// Whether the refined gait swims at v_y (else it is the fastest found).
    pub reached: bool,
    /// Whether the optimizer reached its KKT tolerance.
    pub converged: bool,
    /// The refined periodic state's residual.
    pub periodic_residual: Option<f64>,
    /// Its largest Floquet multiplier modulus.
    pub floquet_max: Option<f64>,
    /// SQP iterations.
    pub iterations: usize,
    /// The input harmonic orders of the refined gait.
    pub harmonics: Vec<usize>,
    /// Why the optimizer or the fastest-gait search stopped short, when it did.
    pub stop: Option<String>,
    /// Wall time of the refinement, s.
    pub wall_s: f64,
    /// The refined gait's directory (relative to the report's).
    pub dir: Option<String>,
    /// Why the refinement failed (the other fields are then mostly empty).
    pub error: Option<String>,
}

/// One time simulation of the study (docs/simulate.md).
#[derive(Clone, Debug, Serialize)]
pub struct SimRow {
    /// `reduced`, `bilinear` or `nonlinear`.
    pub model: String,
    /// Drive frequency, rad/s.
    pub omega: f64,
    /// Amplitude scale S of the optimal gait's input.
    pub amplitude_scale: f64,
    /// Mean forward velocity over the last periods, m/s (NaN: the integration failed).
    pub mean_velocity: f64,
    /// The gait's v_y.
    pub target_velocity: f64,
    /// `mean_velocity / (S^2 v_y)`.
    pub ratio: f64,
    /// `mean_velocity` over that of the reduced model at the same frequency and scale: the
    /// approximations of (7) and (6) alone (at S < 1 the reduced model itself falls short of
    /// `S^2 v_y`, its shape equation using `K + v Lambda` with the simulated speed).
    pub vs_reduced: f64,
    /// Relative residual of the energy balance.
    pub energy_residual: f64,
    /// Periods simulated.
    pub periods: usize,
    /// Why it failed, when it did.
    pub error: Option<String>,
}
