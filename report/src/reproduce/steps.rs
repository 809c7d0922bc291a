//! The computing steps of the study: calibration, basic gaits, optimal gaits, the search.
//! Each writes its result directories and figures and records how to rerun it.

use super::figures;
use super::{
    default_k, model_at, tunables_at, AnimationRef, BasicSummary, Calibration, FigureRef, ModeRow, OptimalSummary,
    SearchSummary, BASIC_OMEGA, FILE_AGREEMENT, HIGH, LOW, OPTIMAL_OMEGAS, REPORTED_MODES, SEARCH, STIFFNESS,
    TARGET_FIRST_MODE, TRIANGULAR,
};
use crate::error::{failed, ReportError};
use crate::gait_out::{solve_optimal, write_outputs, SolveOptions, Target};
use crate::modes::{calibrate, first_elastic, mode_class_name};
use crate::output::OutputDir;
use wing_runtime::gait::result::WaveCount;
use wing_runtime::gait::Station;
use wing_runtime::gait::{basic_gait, basic_result, search::gammas_at, Branch, GaitResult, GaitSystem, Method};
use wing_runtime::BilinearModel;

/// What the steps collect for the report besides their summaries.
#[derive(Default)]
pub struct Study {
    /// Figures with captions, in report order.
    pub figures: Vec<FigureRef>,
    /// Animated views of gaits, in report order.
    pub animations: Vec<AnimationRef>,
    /// `(what, command)` that recomputes each part.
    pub rerun: Vec<(String, String)>,
    /// The ` --set k=...` flag (with its leading space) that gives the study's stiffness to a
    /// command, empty where the study runs at the model file's value.
    pub kset: String,
}

/// The stiffness calibration, the value the study uses (the file's where the calibration
/// reproduces it, [`FILE_AGREEMENT`]) and the natural modes there.
pub fn calibration(study: &mut Study) -> Result<(Calibration, BilinearModel), ReportError> {
    let k0 = default_k(TRIANGULAR)?;
    let c = calibrate(STIFFNESS, k0, TARGET_FIRST_MODE, |k| model_at(TRIANGULAR, Some(k)))?;
    let (used_value, modes, model) = if ((c.value - k0) / k0).abs() <= FILE_AGREEMENT {
        let model = model_at(TRIANGULAR, None)?;
        let (_, modes) = first_elastic(&model, &format!("{STIFFNESS} = {k0:e}"))?;
        (k0, modes, model)
    } else {
        (c.value, c.modes, c.model)
    };
    let rows = modes
        .elastic()
        .take(REPORTED_MODES)
        .enumerate()
        .map(|(i, md)| ModeRow {
            order: i + 1,
            omega: md.omega,
            hertz: md.hertz,
            class: mode_class_name(md.class).into(),
        })
        .collect();
    let cal = Calibration {
        param: STIFFNESS.into(),
        default_value: c.default_value,
        default_first_omega: c.default_first_omega,
        value: c.value,
        first_omega: c.first_omega,
        used_value,
        rigid: modes.rigid_expected,
        modes: rows,
    };
    // with a leading space, so that a command without it reads as typed
    study.kset = if used_value == k0 { String::new() } else { format!(" --set {STIFFNESS}={used_value:e}") };
    study.rerun.push((
        "calibrated stiffness".into(),
        format!("wingc calibrate {TRIANGULAR} --param {STIFFNESS} --omega {TARGET_FIRST_MODE}"),
    ));
    study.rerun.push((
        if used_value == k0 {
            "natural modes".into()
        } else {
            "natural modes (at the model file's k; the frequencies scale with sqrt(k))".into()
        },
        format!("wingc modes {TRIANGULAR}"),
    ));
    Ok((cal, model))
}

fn wave(w: &[WaveCount], wing: usize, station: Station) -> f64 {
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

/// The validity warnings of a gait (none when it was not judged).
fn warnings(r: &GaitResult) -> Vec<String> {
    r.validity.as_ref().map(|v| v.warnings.clone()).unwrap_or_default()
}

fn max_amplitude(r: &GaitResult) -> f64 {
    r.theta.masses.iter().map(|m| m.value.amplitude).fold(0.0, f64::max)
}

/// The basic gaits of the two single wings, scaled at one common frequency.
pub fn basic_gaits(
    dir: &mut OutputDir,
    study: &mut Study,
    cal: &Calibration,
) -> Result<Vec<(BasicSummary, GaitResult)>, ReportError> {
    let mut systems = Vec::new();
    let mut hashes = Vec::new();
    for name in [HIGH, LOW] {
        let m = model_at(name, Some(cal.used_value))?;
        let sys = GaitSystem::new(&m).map_err(failed(name))?;
        let b = basic_gait(&sys).map_err(failed(name))?;
        systems.push((sys, b));
        hashes.push(m.model_hash);
    }
    let max_min = systems.iter().map(|(_, b)| b.min_omega).fold(0.0, f64::max);
    let w_basic = if BASIC_OMEGA > max_min { BASIC_OMEGA } else { 2.0 * max_min };
    let mut basics = Vec::new();
    for (((sys, b), name), hash) in systems.iter().zip([HIGH, LOW]).zip(hashes) {
        let r = basic_result(sys, b, Some(w_basic)).with_provenance(hash, &tunables_at(name, Some(cal.used_value)));
        let sub = format!("basic_{name}");
        dir.record_all(write_outputs(&dir.path(&sub), &r, sys, &tunables_at(name, Some(cal.used_value)))?);
        let (outward_growth, corr_span, corr_radial) = growth(sys, &r);
        let summary = BasicSummary {
            model: name.into(),
            omega: w_basic,
            lambda_o: b.lambda_o,
            min_omega: b.min_omega,
            v_y: sys.v_y,
            max_amplitude: max_amplitude(&r),
            waves_root: wave(&r.theta.wave_counts, 0, Station::Root),
            waves_mid: wave(&r.theta.wave_counts, 0, Station::Mid),
            outward_growth,
            corr_span,
            corr_radial,
            warnings: warnings(&r),
            dir: sub.clone(),
        };
        basics.push((summary, r));
        let cmd = format!("wingc gait basic {name} --omega {w_basic}{} --out {sub}", study.kset);
        study.rerun.push((format!("basic gait of {name}"), cmd));
    }
    let figs = figures::basic_figures(dir, &systems, &basics)?;
    study.figures.extend(figs);
    Ok(basics)
}

fn optimal_summary(w: f64, r: &GaitResult, dir: String) -> OptimalSummary {
    let t = &r.theta;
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
        max_amplitude: max_amplitude(r),
        span: r.validity.as_ref().map_or(f64::NAN, |v| v.span),
        waves_root: wave(&t.wave_counts, 0, Station::Root),
        waves_mid: wave(&t.wave_counts, 0, Station::Mid),
        warnings: warnings(r),
        dir,
    }
}

/// The optimal gaits of the triangular model at the paper's two frequencies.
#[allow(clippy::type_complexity)]
pub fn optimal_gaits(
    dir: &mut OutputDir,
    study: &mut Study,
    tri: &BilinearModel,
    cal: &Calibration,
) -> Result<(GaitSystem, Vec<(OptimalSummary, GaitResult)>), ReportError> {
    let sys = GaitSystem::new(tri).map_err(failed(TRIANGULAR))?;
    let provenance = tunables_at(TRIANGULAR, Some(cal.used_value));
    let mut optimal = Vec::new();
    for w in OPTIMAL_OMEGAS {
        let r =
            solve_optimal(&sys, Target::At(w), &SolveOptions::effort())?.with_provenance(tri.model_hash, &provenance);
        let sub = format!("optimal_w{w}");
        dir.record_all(write_outputs(&dir.path(&sub), &r, &sys, &provenance)?);
        optimal.push((optimal_summary(w, &r, sub.clone()), r));
        let cmd = format!("wingc gait optimal {TRIANGULAR} --omega {w}{} --out {sub}", study.kset);
        study.rerun.push((format!("optimal gait at w = {w}"), cmd));
    }
    let figs = figures::optimal_figures(dir, &sys, &optimal)?;
    study.figures.extend(figs);
    study.animations.extend(figures::optimal_views(dir, &sys, &optimal, tri.model_hash, &provenance)?);
    Ok((sys, optimal))
}

/// The global search over the paper's range, with the cost at each branch crossing, and
/// the optimal gait it found (with its curve).
pub fn search(
    dir: &mut OutputDir,
    study: &mut Study,
    sys: &GaitSystem,
    model_hash: u64,
    cal: &Calibration,
    optimal: &[(OptimalSummary, GaitResult)],
    show_bar: bool,
) -> Result<(SearchSummary, GaitResult), ReportError> {
    let opts = SolveOptions { show_bar, ..SolveOptions::effort() };
    let found = solve_optimal(sys, Target::Search(SEARCH), &opts)?
        .with_provenance(model_hash, &tunables_at(TRIANGULAR, Some(cal.used_value)));
    let curve = found.curve.clone().ok_or_else(|| ReportError::Failed("the search returned no curve".into()))?;
    let sub = "search".to_string();
    dir.record_all(write_outputs(&dir.path(&sub), &found, sys, &tunables_at(TRIANGULAR, Some(cal.used_value)))?);
    let mut crossings = Vec::new();
    for &wc in &curve.crossings {
        let g = gammas_at(sys, wc, &opts.cost, &[Branch::Symmetric], Method::Auto).map_err(failed("crossing"))?;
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
    let cmd = format!("wingc gait optimal {TRIANGULAR} --search {}..{}{} --out {sub}", SEARCH.0, SEARCH.1, study.kset);
    study.rerun.push(("global search".into(), cmd));
    study.figures.extend(figures::curve_figure(dir, &curve, &search, optimal)?);
    Ok((search, found))
}
