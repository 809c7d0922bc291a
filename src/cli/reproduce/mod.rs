//! `wingc reproduce [--out DIR]`: the paper's study (issue 7) from the models compiled into
//! wingc: stiffness calibration and natural modes (MODEL.md 7.3), the basic gait of the
//! high- and low-aspect single wings (7.1), the optimal gait of the triangular model at
//! w = 4 and 8 and the global search (7.2), the time-simulation check (7.4); figures,
//! `results.json`, `report.md` and a self-contained `report.html` (docs/reproduce.md).

mod claims;
mod figures;
mod report;
mod sims;

use super::gait::{write_outputs, Target};
use super::CliError;
use serde::Serialize;
use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;
use wing_report::output::OutputDir;
use wing_runtime::gait::result::WaveCount;
use wing_runtime::gait::{
    basic_gait, basic_result, search::gammas_at, Branch, BranchChoice, Cost, GaitResult, GaitSystem, Method,
};
use wing_runtime::modes::{natural_modes, ModeClass};
use wing_runtime::BilinearModel;

/// The calibrated model and frequencies of the study (MODEL.md 7.2, 7.3).
const TRIANGULAR: &str = "triangular";
const HIGH: &str = "high_aspect_single";
const LOW: &str = "low_aspect_single";
const STIFFNESS: &str = "k";
const TARGET_FIRST_MODE: f64 = 4.0;
const OPTIMAL_OMEGAS: [f64; 2] = [4.0, 8.0];
const SEARCH: (f64, f64) = (0.2, 50.0);
const SEARCH_GRID: usize = 96;
/// Frequency at which the basic-gait shapes are scaled to swim at v_y (their shape does
/// not depend on it); raised to twice the larger minimum frequency if that is higher.
const BASIC_OMEGA: f64 = 20.0;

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

/// The stiffness calibration of MODEL.md 7.3.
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
    /// Rigid modes skipped (by count).
    pub rigid: usize,
    /// The lowest elastic modes at the calibrated value.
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
    /// Chordwise waves at the root station of the right wing.
    pub waves_root: f64,
    /// Chordwise waves at mid-span of the right wing.
    pub waves_mid: f64,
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

/// One claim of MODEL.md section 7 with our measurement and verdict.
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
    pub simulation: Vec<figures::SimRow>,
    /// Claims.
    pub claims: Vec<Claim>,
    /// Figures.
    pub figures: Vec<FigureRef>,
    /// Commands that recompute each part.
    pub rerun: Vec<(String, String)>,
    /// Seconds per step.
    pub timing: Vec<(String, f64)>,
}

/// Progress lines on stdout (a log that reads well in a terminal and in CI).
struct Progress {
    step: usize,
    total: usize,
    start: Instant,
    last: Instant,
    timing: Vec<(String, f64)>,
}

impl Progress {
    fn new(total: usize) -> Self {
        let now = Instant::now();
        Progress { step: 0, total, start: now, last: now, timing: Vec::new() }
    }

    fn begin(&mut self, what: &str) {
        self.step += 1;
        self.last = Instant::now();
        println!("[{}/{}] {what} ...", self.step, self.total);
    }

    fn done(&mut self, what: &str) {
        let dt = self.last.elapsed().as_secs_f64();
        self.timing.push((what.to_string(), dt));
        println!("      done in {dt:.2} s");
    }
}

fn failed<E: std::fmt::Display>(what: &str) -> impl Fn(E) -> CliError + '_ {
    move |e| CliError::Failed(format!("{what}: {e}"))
}

/// The compiled-in model `name` with the tunable `k` set to `k` (others at their defaults).
fn model_at(name: &str, k: Option<f64>) -> Result<BilinearModel, CliError> {
    let names = wing_models::tunable_names(name)
        .ok_or_else(|| CliError::Failed(format!("`{name}` is not compiled into wingc")))?;
    let mut params = wing_models::default_params(name)
        .ok_or_else(|| CliError::Failed(format!("`{name}` is not compiled into wingc")))?;
    if let Some(k) = k {
        let i = names.iter().position(|n| *n == STIFFNESS).ok_or_else(|| {
            CliError::Failed(format!("model `{name}` has no tunable stiffness `{STIFFNESS}` (tunables: {names:?})"))
        })?;
        params[i] = k;
    }
    match wing_models::bilinear_at(name, &params) {
        Some(r) => r.map_err(failed(name)),
        None => Err(CliError::Failed(format!("`{name}`: wrong number of parameters"))),
    }
}

fn default_k(name: &str) -> Result<f64, CliError> {
    let names = wing_models::tunable_names(name).unwrap_or(&[]);
    let params = wing_models::default_params(name).unwrap_or_default();
    names
        .iter()
        .position(|n| *n == STIFFNESS)
        .and_then(|i| params.get(i).copied())
        .ok_or_else(|| CliError::Failed(format!("model `{name}` has no tunable stiffness `{STIFFNESS}`")))
}

fn calibrate() -> Result<(Calibration, BilinearModel), CliError> {
    let k0 = default_k(TRIANGULAR)?;
    let m0 = model_at(TRIANGULAR, None)?;
    let modes0 = natural_modes(&m0).map_err(failed("natural modes"))?;
    let w0 = modes0
        .first_elastic_omega()
        .filter(|w| *w > 0.0)
        .ok_or_else(|| CliError::Failed("the triangular model has no elastic mode".into()))?;
    // J0 does not depend on k and K is proportional to it: w^2 scales with k
    let k = k0 * (TARGET_FIRST_MODE / w0).powi(2);
    let m = model_at(TRIANGULAR, Some(k))?;
    let modes = natural_modes(&m).map_err(failed("natural modes"))?;
    let w1 = modes.first_elastic_omega().unwrap_or(f64::NAN);
    // written so that a NaN frequency fails too
    if (w1 - TARGET_FIRST_MODE).abs().partial_cmp(&(1e-6 * TARGET_FIRST_MODE)) != Some(std::cmp::Ordering::Less) {
        return Err(CliError::Failed(format!(
            "calibration failed: the lowest elastic mode is at {w1} rad/s with k = {k}, not {TARGET_FIRST_MODE}"
        )));
    }
    let rows = modes
        .elastic()
        .take(12)
        .enumerate()
        .map(|(i, md)| ModeRow {
            order: i + 1,
            omega: md.omega,
            hertz: md.hertz,
            class: match md.class {
                Some(ModeClass::Symmetric) => "symmetric".into(),
                Some(ModeClass::Antisymmetric) => "antisymmetric".into(),
                None => "-".into(),
            },
        })
        .collect();
    let cal = Calibration {
        param: STIFFNESS.into(),
        default_value: k0,
        default_first_omega: w0,
        value: k,
        first_omega: w1,
        rigid: modes.rigid_expected,
        modes: rows,
    };
    Ok((cal, m))
}

fn wave(w: &[WaveCount], wing: usize, station: &str) -> f64 {
    w.iter().find(|c| c.wing == wing && c.station == station).map(|c| c.waves).unwrap_or(f64::NAN)
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

/// Amplitude growth away from the body on wing 0: fraction of spanwise neighbour pairs whose
/// amplitude grows outward, and correlations with `sp` and with the distance from the root
/// chord's midpoint.
fn growth(sys: &GaitSystem, r: &GaitResult) -> (f64, f64, f64) {
    let g = &sys.geometry;
    let w = &g.wings[0];
    let range = w.first_mass..w.first_mass + w.n_masses;
    let amp: Vec<f64> = range.clone().map(|i| r.theta.masses[i].value.amplitude).collect();
    let sp: Vec<f64> = range.clone().map(|i| g.masses[i].span_index as f64 * w.spacing).collect();
    let ys: Vec<f64> = range.clone().map(|i| g.masses[i].position[1]).collect();
    let (ylo, yhi) = ys.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| (a.min(y), b.max(y)));
    let yc = 0.5 * (ylo + yhi);
    let radial: Vec<f64> = sp.iter().zip(&ys).map(|(s, y)| (s * s + (y - yc).powi(2)).sqrt()).collect();
    let (mut up, mut pairs) = (0usize, 0usize);
    for i in range.clone() {
        if let Some(o) = g.masses[i].span_out {
            pairs += 1;
            if r.theta.masses[o].value.amplitude > r.theta.masses[i].value.amplitude {
                up += 1;
            }
        }
    }
    let frac = if pairs > 0 { up as f64 / pairs as f64 } else { f64::NAN };
    (frac, correlation(&amp, &sp), correlation(&amp, &radial))
}

/// Runs the study and writes everything into `out`.
pub fn run(out: &Path) -> Result<(), CliError> {
    let mut p = Progress::new(7);
    let mut dir = OutputDir::create(out)?;
    let rel = |name: &str| name.to_string();
    let mut figs: Vec<FigureRef> = Vec::new();
    let mut rerun: Vec<(String, String)> = Vec::new();

    p.begin("calibrating the stiffness of the triangular model (MODEL.md 7.3) and its natural modes");
    let (cal, tri) = calibrate()?;
    let kset = format!("--set {STIFFNESS}={:e}", cal.value);
    rerun.push(("calibrated stiffness".into(), format!("wingc calibrate {TRIANGULAR} --param {STIFFNESS} --omega 4")));
    rerun.push((
        "natural modes (at the model file's k; the frequencies scale with sqrt(k))".into(),
        format!("wingc modes {TRIANGULAR}"),
    ));
    p.done("calibration and modes");

    p.begin("basic gaits of the high- and low-aspect single wings (paper Figs. 4-7)");
    let mut basics = Vec::new();
    let mut basic_sys = Vec::new();
    for name in [HIGH, LOW] {
        let m = model_at(name, Some(cal.value))?;
        let sys = GaitSystem::new(&m).map_err(failed(name))?;
        let b = basic_gait(&sys).map_err(failed(name))?;
        basic_sys.push((sys, b));
    }
    let max_min = basic_sys.iter().map(|(_, b)| b.min_omega).fold(0.0, f64::max);
    let w_basic = if BASIC_OMEGA > max_min { BASIC_OMEGA } else { 2.0 * max_min };
    for ((sys, b), name) in basic_sys.iter().zip([HIGH, LOW]) {
        let r = basic_result(sys, b, Some(w_basic));
        let sub = format!("basic_{name}");
        dir.record_all(write_outputs(&dir.path(&sub), &r, sys, &[(STIFFNESS.into(), cal.value)])?);
        let (frac, cs, cr) = growth(sys, &r);
        basics.push((
            BasicSummary {
                model: name.into(),
                omega: w_basic,
                lambda_o: b.lambda_o,
                min_omega: b.min_omega,
                v_y: sys.v_y,
                max_amplitude: r.theta.masses.iter().map(|m| m.value.amplitude).fold(0.0, f64::max),
                waves_root: wave(&r.theta.wave_counts, 0, "root"),
                waves_mid: wave(&r.theta.wave_counts, 0, "mid"),
                outward_growth: frac,
                corr_span: cs,
                corr_radial: cr,
                dir: rel(&sub),
            },
            r,
        ));
        rerun.push((
            format!("basic gait of {name}"),
            format!("wingc gait basic {name} --omega {w_basic} {kset} --out {sub}"),
        ));
    }
    figs.extend(figures::basic_figures(&mut dir, &basic_sys, &basics)?);
    p.done("basic gaits");

    p.begin("optimal gaits of the triangular model at w = 4 and 8 rad/s (paper Figs. 8-11)");
    let sys = GaitSystem::new(&tri).map_err(failed(TRIANGULAR))?;
    let cost = Cost::effort();
    let mut optimal = Vec::new();
    for w in OPTIMAL_OMEGAS {
        let r = super::gait::solve_optimal(&sys, Target::At(w), &cost, BranchChoice::Both, SEARCH_GRID, false)?;
        let sub = format!("optimal_w{w}");
        dir.record_all(write_outputs(&dir.path(&sub), &r, &sys, &[(STIFFNESS.into(), cal.value)])?);
        let t = &r.theta;
        optimal.push((
            OptimalSummary {
                omega: w,
                gamma: r.gamma.unwrap_or(f64::NAN),
                branch: r.branch.to_string(),
                gamma_sym: r.branches.as_ref().and_then(|b| b.gamma_sym),
                gamma_anti: r.branches.as_ref().and_then(|b| b.gamma_anti),
                symmetric_fraction: t.symmetric_fraction.unwrap_or(f64::NAN),
                antisymmetric_fraction: t.antisymmetric_fraction.unwrap_or(f64::NAN),
                roll: t.roll.unwrap_or(f64::NAN),
                pitch: t.pitch.unwrap_or(f64::NAN),
                yaw: t.yaw.unwrap_or(f64::NAN),
                max_amplitude: t.masses.iter().map(|m| m.value.amplitude).fold(0.0, f64::max),
                waves_root: wave(&t.wave_counts, 0, "root"),
                waves_mid: wave(&t.wave_counts, 0, "mid"),
                dir: rel(&sub),
            },
            r,
        ));
        rerun.push((
            format!("optimal gait at w = {w}"),
            format!("wingc gait optimal {TRIANGULAR} --omega {w} {kset} --out {sub}"),
        ));
    }
    figs.extend(figures::optimal_figures(&mut dir, &sys, &optimal)?);
    p.done("optimal gaits");

    p.begin("gamma(w) over [0.2, 50] rad/s with both branches and the global optimum");
    let show_bar = std::io::stdout().is_terminal();
    let found =
        super::gait::solve_optimal(&sys, Target::Search(SEARCH), &cost, BranchChoice::Both, SEARCH_GRID, show_bar)?;
    let curve = found.curve.clone().ok_or_else(|| CliError::Failed("the search returned no curve".into()))?;
    let sub = "search".to_string();
    dir.record_all(write_outputs(&dir.path(&sub), &found, &sys, &[(STIFFNESS.into(), cal.value)])?);
    let mut crossings = Vec::new();
    for &wc in &curve.crossings {
        let g = gammas_at(&sys, wc, &cost, &[Branch::Symmetric], Method::Auto).map_err(failed("crossing"))?;
        crossings.push((wc, g[0].unwrap_or(f64::NAN)));
    }
    let search = SearchSummary {
        lo: SEARCH.0,
        hi: SEARCH.1,
        optimum_omega: found.omega,
        optimum_gamma: found.gamma.unwrap_or(f64::NAN),
        optimum_branch: found.branch.to_string(),
        crossings,
        local_minima: curve.local_minima.iter().map(|m| (m.branch.to_string(), m.omega, m.gamma)).collect(),
        dir: sub.clone(),
    };
    rerun.push((
        "global search".into(),
        format!("wingc gait optimal {TRIANGULAR} --search {}..{} {kset} --out {sub}", SEARCH.0, SEARCH.1),
    ));
    figs.extend(figures::curve_figure(&mut dir, &curve, &search, &optimal)?);
    p.done("search");

    p.begin("time simulation of the optimal gaits (reduced, bilinear, nonlinear) and the amplitude study");
    let (sim_rows, sim_figs, sim_rerun) = sims::simulations(&mut dir, &tri, &optimal, &kset)?;
    figs.extend(sim_figs);
    rerun.extend(sim_rerun);
    p.done("simulations");

    p.begin("judging the paper's claims (MODEL.md section 7)");
    let basic_only: Vec<BasicSummary> = basics.iter().map(|b| b.0.clone()).collect();
    let opt_only: Vec<OptimalSummary> = optimal.iter().map(|o| o.0.clone()).collect();
    let claims = claims::judge(&cal, &basic_only, &opt_only, &search, &sim_rows);
    p.done("claims");

    p.begin("writing results.json, report.md and report.html");
    let mut results = Results {
        version: env!("CARGO_PKG_VERSION").into(),
        calibration: cal,
        basic: basic_only,
        optimal: opt_only,
        search,
        simulation: sim_rows,
        claims,
        figures: figs,
        rerun,
        timing: Vec::new(),
    };
    // the report's own time is not in its table
    results.timing = p.timing.clone();
    results.timing.push(("total".into(), p.start.elapsed().as_secs_f64()));
    dir.write_json("results.json", &results)?;
    report::write(&mut dir, &results)?;
    p.done("report");
    println!("wrote {} files to {} in {:.1} s", dir.files().len(), out.display(), p.start.elapsed().as_secs_f64());
    println!("report: {}", dir.path("report.md").display());
    Ok(())
}
