//! The time-simulation check of the study (docs/simulate.md): the optimal gaits at w = 4 and
//! 8 drive the reduced (10), bilinear (7) and nonlinear (6) models; the w = 4 gait is also
//! scaled by S in (1/8, 1/4, 1/2, 1), and `mean velocity / (S^2 v_y)` is reported per model.

use super::claims::num;
use super::{FigureRef, OptimalSummary, SimRow};
use crate::error::ReportError;
use crate::output::OutputDir;
use crate::plot::{line_plot, LinePlot, Series, SeriesStyle};
use crate::simulation::{run_one, write_run, Settings};
use std::f64::consts::PI;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use wing_runtime::gait::GaitResult;
use wing_runtime::simulate::{ModelKind, SimResult};
use wing_runtime::BilinearModel;

const KINDS: [ModelKind; 3] = [ModelKind::Reduced, ModelKind::Bilinear, ModelKind::Nonlinear];
const SCALES: [f64; 4] = [0.125, 0.25, 0.5, 1.0];
/// 20 periods: the forward speed relaxes with a time constant of a few periods after the
/// input's ramp; 100 steps per period change the mean speeds by less than 1e-4 relative
/// against 200 (implicit midpoint, checked on the triangular model).
const PERIODS: usize = 20;
const STEPS: usize = 100;
const AVERAGE: usize = 2;
/// Every this many steps is kept in the time series.
const RECORD_EVERY: usize = 4;
/// Worker threads: the study's runs are independent (2 cores in the performance target).
const WORKERS: usize = 2;

fn settings(scale: f64) -> Settings {
    Settings {
        periods: PERIODS,
        steps_per_period: STEPS,
        average_periods: AVERAGE,
        amplitude_scale: scale,
        initial_velocity: None,
        record_every: RECORD_EVERY,
        // the paper's study: the rule its figures were measured with
        scheme: wing_runtime::simulate::Scheme::Midpoint,
    }
}

/// One run: which optimal gait, which equations, which amplitude scale.
type Job = (usize, ModelKind, f64);

/// Every scale at the first frequency, S = 1 at the others.
fn jobs(n_gaits: usize) -> Vec<Job> {
    let mut jobs = Vec::new();
    for gi in 0..n_gaits {
        for kind in KINDS {
            for s in SCALES {
                if gi == 0 || s == 1.0 {
                    jobs.push((gi, kind, s));
                }
            }
        }
    }
    jobs
}

/// Runs `jobs` on [`WORKERS`] threads; `None`: not run.
fn run_jobs(
    jobs: &[Job],
    model: &BilinearModel,
    optimal: &[(OptimalSummary, GaitResult)],
) -> Result<Vec<Option<Result<SimResult, String>>>, ReportError> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<SimResult, String>>>> = Mutex::new(vec![None; jobs.len()]);
    std::thread::scope(|scope| {
        for _ in 0..WORKERS {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(&(gi, kind, s)) = jobs.get(i) else {
                    break;
                };
                let r = run_one(kind, model, &optimal[gi].1, &settings(s)).map_err(|e| e.to_string());
                if let Ok(mut all) = results.lock() {
                    all[i] = Some(r);
                }
            });
        }
    });
    results.into_inner().map_err(|_| ReportError::Failed("a simulation thread panicked".into()))
}

fn row(kind: ModelKind, omega: f64, s: f64, target: f64, r: &Result<SimResult, String>) -> SimRow {
    match r {
        Ok(res) => SimRow {
            model: kind.to_string(),
            omega,
            amplitude_scale: s,
            mean_velocity: res.mean_velocity,
            target_velocity: target,
            ratio: res.mean_velocity / (s * s * target),
            vs_reduced: f64::NAN,
            energy_residual: res.energy.relative_residual,
            periods: res.periods,
            error: if res.mean_velocity.is_finite() { None } else { Some("the solution diverged".into()) },
        },
        Err(msg) => SimRow {
            model: kind.to_string(),
            omega,
            amplitude_scale: s,
            mean_velocity: f64::NAN,
            target_velocity: target,
            ratio: f64::NAN,
            vs_reduced: f64::NAN,
            energy_residual: f64::NAN,
            periods: PERIODS,
            error: Some(msg.clone()),
        },
    }
}

/// Each row's mean speed over the reduced model's at the same frequency and scale.
fn fill_vs_reduced(rows: &mut [SimRow]) {
    let reduced: Vec<(f64, f64, f64)> = rows
        .iter()
        .filter(|r| r.model == ModelKind::Reduced.to_string())
        .map(|r| (r.omega, r.amplitude_scale, r.mean_velocity))
        .collect();
    for r in rows.iter_mut() {
        if let Some(&(_, _, v)) = reduced.iter().find(|x| x.0 == r.omega && x.1 == r.amplitude_scale) {
            r.vs_reduced = r.mean_velocity / v;
        }
    }
}

/// The forward velocity of each model over v_y, driven by the optimal gait `o` at S = 1.
fn velocity_figure(
    dir: &mut OutputDir,
    o: &OptimalSummary,
    gait: &GaitResult,
    runs: &[&(usize, ModelKind, SimResult)],
    rows: &[SimRow],
) -> Result<FigureRef, ReportError> {
    let period = 2.0 * PI / o.omega;
    let data: Vec<(String, Vec<f64>, Vec<f64>)> = runs
        .iter()
        .map(|(_, kind, r)| {
            (
                format!("{kind} model"),
                r.series.t.iter().map(|t| t / period).collect(),
                r.series.forward_velocity.iter().map(|v| v / gait.v_y).collect(),
            )
        })
        .collect();
    let (ones_x, ones_y) = (vec![0.0, PERIODS as f64], vec![1.0, 1.0]);
    // the bilinear model dashed, so that it shows where it lies on another curve
    let mut series: Vec<Series> = data
        .iter()
        .zip(runs)
        .map(|((name, x, y), run)| Series {
            name,
            x,
            y,
            style: if run.1 == ModelKind::Bilinear { SeriesStyle::Dashed } else { SeriesStyle::Line },
        })
        .collect();
    series.push(Series { name: "target v_y", x: &ones_x, y: &ones_y, style: SeriesStyle::Dashed });
    let name = format!("sim_velocity_w{}", o.omega);
    let title = format!("Forward velocity driven by the optimal gait at ω = {} rad/s (S = 1)", o.omega);
    let plot = LinePlot {
        title: &title,
        x_label: "t / T (periods)",
        y_label: "forward velocity / v_y",
        series: &series,
        x_range: Some((0.0, PERIODS as f64)),
        ..Default::default()
    };
    dir.record_all(line_plot(&dir.path(&format!("figures/{name}")), &plot)?);
    let means: Vec<String> = rows
        .iter()
        .filter(|r| r.omega == o.omega && r.amplitude_scale == 1.0)
        .map(|r| match &r.error {
            None => format!("{} {}", r.model, num(r.ratio)),
            Some(e) => format!("{} failed ({e})", r.model),
        })
        .collect();
    Ok(FigureRef {
        png: format!("figures/{name}.png"),
        caption: format!(
            "Time simulation of the optimal gait at w = {} rad/s: forward velocity over v_y = {} m/s for the \
             reduced (10), bilinear (7) and nonlinear (6) models, input ramped in over the first period, started \
             at v_y. Mean over the last {AVERAGE} periods / v_y: {}.",
            o.omega,
            gait.v_y,
            means.join(", ")
        ),
    })
}

/// `mean velocity / (S^2 v_y)` against S per model at the first frequency `w0`; `None`
/// when no run at `w0` succeeded. `tau`: the forward speed's time constant, s.
fn amplitude_figure(dir: &mut OutputDir, rows: &[SimRow], w0: f64, tau: f64) -> Result<Option<FigureRef>, ReportError> {
    let study: Vec<(String, Vec<f64>, Vec<f64>)> = KINDS
        .iter()
        .map(|k| {
            let pts: Vec<&SimRow> =
                rows.iter().filter(|r| r.model == k.to_string() && r.omega == w0 && r.ratio.is_finite()).collect();
            (
                format!("{k} model"),
                pts.iter().map(|r| r.amplitude_scale).collect::<Vec<f64>>(),
                pts.iter().map(|r| r.ratio).collect::<Vec<f64>>(),
            )
        })
        .filter(|s| !s.1.is_empty())
        .collect();
    if study.is_empty() {
        return Ok(None);
    }
    let series: Vec<Series> =
        study.iter().map(|(name, x, y)| Series { name, x, y, style: SeriesStyle::LinePoints }).collect();
    let name = "sim_amplitude_study";
    let title = format!("Amplitude study at ω = {w0} rad/s: mean velocity / (S² v_y)");
    let plot = LinePlot {
        title: &title,
        x_label: "input amplitude scale S",
        y_label: "mean velocity / (S² v_y)",
        series: &series,
        log_x: true,
        x_range: Some((0.1, 1.2)),
        ..Default::default()
    };
    dir.record_all(line_plot(&dir.path(&format!("figures/{name}")), &plot)?);
    Ok(Some(FigureRef {
        png: format!("figures/{name}.png"),
        caption: format!(
            "The optimal gait at w = {w0} rad/s with its input scaled by S = 1/8, 1/4, 1/2, 1: mean forward \
             velocity over the last {AVERAGE} of {PERIODS} periods divided by the bilinear prediction S² v_y, per \
             model (1: the prediction holds). Missing points: the integration failed or diverged. Even the reduced \
             model (10) falls short of 1 at S < 1: its shape equation carries the simulated speed, \
             (K + v Lambda) theta, with v near S² v_y instead of the design's v_y, so the scaled input no longer \
             produces the designed shape; the report's table also lists each model's speed over the reduced \
             model's at the same S, which isolates the approximations of (7) and (6). The forward speed relaxes \
             with m_t / a_y = {tau:.1} s ({:.1} periods) at small amplitude, well inside the run.",
            tau * w0 / (2.0 * PI)
        ),
    }))
}

/// Simulation rows, figures and rerun commands.
#[allow(clippy::type_complexity)]
pub fn simulations(
    dir: &mut OutputDir,
    model: &BilinearModel,
    optimal: &[(OptimalSummary, GaitResult)],
    kset: &str,
) -> Result<(Vec<SimRow>, Vec<FigureRef>, Vec<(String, String)>), ReportError> {
    let jobs = jobs(optimal.len());
    let results = run_jobs(&jobs, model, optimal)?;
    let mut rows = Vec::new();
    let mut rerun = Vec::new();
    let mut kept: Vec<(usize, ModelKind, SimResult)> = Vec::new();
    for (&(gi, kind, s), r) in jobs.iter().zip(results) {
        let (o, gait) = &optimal[gi];
        let r = r.unwrap_or_else(|| Err("not run".into()));
        rows.push(row(kind, o.omega, s, gait.v_y, &r));
        let (Ok(res), true) = (r, s == 1.0) else { continue };
        let sub = format!("sim_w{}_{kind}", o.omega);
        let gait_file = format!("{}/gait.json", o.dir);
        let (_, files) = write_run(&dir.path(&sub), &res, gait, &gait_file, &settings(s), &model.parts.geometry)?;
        dir.record_all(files);
        rerun.push((
            format!("{kind} simulation of the optimal gait at w = {}", o.omega),
            format!(
                "wingc simulate triangular --gait {gait_file} --model {kind} --periods {PERIODS} \
                 --steps-per-period {STEPS} --average-periods {AVERAGE}{kset} --out {sub}"
            ),
        ));
        kept.push((gi, kind, res));
    }
    fill_vs_reduced(&mut rows);
    let mut figs = Vec::new();
    for (gi, (o, gait)) in optimal.iter().enumerate() {
        let runs: Vec<&(usize, ModelKind, SimResult)> = kept.iter().filter(|k| k.0 == gi).collect();
        if !runs.is_empty() {
            figs.push(velocity_figure(dir, o, gait, &runs, &rows)?);
        }
    }
    // time constant of the forward speed at small amplitude, m_t / a_y
    let tau = model.parts.m_t / model.a_y;
    let w0 = optimal.first().map(|o| o.0.omega).unwrap_or(f64::NAN);
    figs.extend(amplitude_figure(dir, &rows, w0, tau)?);
    Ok((rows, figs, rerun))
}
