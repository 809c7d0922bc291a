//! The time-simulation check of the study (issue 6): the optimal gaits at w = 4 and 8 drive
//! the reduced (10), bilinear (7) and nonlinear (6) models; the w = 4 gait is also scaled by
//! S in (1/8, 1/4, 1/2, 1), and `mean velocity / (S^2 v_y)` is reported per model.

use super::figures::SimRow;
use super::{FigureRef, OptimalSummary};
use crate::cli::simulate::{run_one, write_run, Settings};
use crate::cli::CliError;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use wing_report::output::OutputDir;
use wing_report::plot::{line_plot, LinePlot, Series, SeriesStyle};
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
/// Worker threads: the study's runs are independent (2 cores in the performance target).
const WORKERS: usize = 2;

fn settings(scale: f64) -> Settings {
    Settings {
        periods: PERIODS,
        steps_per_period: STEPS,
        average_periods: AVERAGE,
        amplitude_scale: scale,
        initial_velocity: None,
        record_every: 4,
    }
}

/// Simulation rows, figures and rerun commands.
#[allow(clippy::type_complexity)]
pub fn simulations(
    dir: &mut OutputDir,
    model: &BilinearModel,
    optimal: &[(OptimalSummary, GaitResult)],
    kset: &str,
) -> Result<(Vec<SimRow>, Vec<FigureRef>, Vec<(String, String)>), CliError> {
    // (gait index, kind, scale): every scale at the first frequency, S = 1 at the others
    let mut jobs = Vec::new();
    for (gi, _) in optimal.iter().enumerate() {
        for kind in KINDS {
            for s in SCALES {
                if gi == 0 || s == 1.0 {
                    jobs.push((gi, kind, s));
                }
            }
        }
    }
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<SimResult, String>>>> = Mutex::new(vec![None; jobs.len()]);
    std::thread::scope(|scope| {
        for _ in 0..WORKERS {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(&(gi, kind, s)) = jobs.get(i) else {
                    break;
                };
                let r = run_one(kind, model, &optimal[gi].1, &settings(s)).map_err(|e| match e {
                    CliError::Failed(m) | CliError::Usage(m) | CliError::Model(m) => m,
                });
                if let Ok(mut all) = results.lock() {
                    all[i] = Some(r);
                }
            });
        }
    });
    let results = results.into_inner().map_err(|_| CliError::Failed("a simulation thread panicked".into()))?;
    let mut rows = Vec::new();
    let mut rerun = Vec::new();
    let mut kept: Vec<(usize, ModelKind, SimResult)> = Vec::new();
    for (&(gi, kind, s), r) in jobs.iter().zip(results) {
        let (o, gait) = &optimal[gi];
        let target = gait.v_y;
        match r {
            Some(Ok(res)) => {
                let ratio = res.mean_velocity / (s * s * target);
                rows.push(SimRow {
                    model: kind.to_string(),
                    omega: o.omega,
                    amplitude_scale: s,
                    mean_velocity: res.mean_velocity,
                    target_velocity: target,
                    ratio,
                    vs_reduced: f64::NAN,
                    energy_residual: res.energy.relative_residual,
                    periods: res.periods,
                    error: if res.mean_velocity.is_finite() { None } else { Some("the solution diverged".into()) },
                });
                if s == 1.0 {
                    let sub = format!("sim_w{}_{kind}", o.omega);
                    let (_, files) =
                        write_run(&dir.path(&sub), &res, gait, &format!("{}/gait.json", o.dir), &settings(s))?;
                    dir.record_all(files);
                    rerun.push((
                        format!("{kind} simulation of the optimal gait at w = {}", o.omega),
                        format!(
                            "wingc simulate triangular --gait {}/gait.json --model {kind} --periods {PERIODS} \
                             --steps-per-period {STEPS} --average-periods {AVERAGE} {kset} --out {sub}",
                            o.dir
                        ),
                    ));
                    kept.push((gi, kind, res));
                }
            }
            other => {
                let msg = match other {
                    Some(Err(m)) => m,
                    _ => "not run".into(),
                };
                rows.push(SimRow {
                    model: kind.to_string(),
                    omega: o.omega,
                    amplitude_scale: s,
                    mean_velocity: f64::NAN,
                    target_velocity: target,
                    ratio: f64::NAN,
                    vs_reduced: f64::NAN,
                    energy_residual: f64::NAN,
                    periods: PERIODS,
                    error: Some(msg),
                });
            }
        }
    }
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
    // time constant of the forward speed at small amplitude, m_t / a_y
    let tau = model.parts.m_t / model.a_y;
    let mut figs = Vec::new();
    for (gi, (o, gait)) in optimal.iter().enumerate() {
        let runs: Vec<&(usize, ModelKind, SimResult)> = kept.iter().filter(|k| k.0 == gi).collect();
        if runs.is_empty() {
            continue;
        }
        let period = 2.0 * std::f64::consts::PI / o.omega;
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
        let ones_x = vec![0.0, PERIODS as f64];
        let ones_y = vec![1.0, 1.0];
        // the bilinear model dashed, so that it shows where it lies on another curve
        let mut series: Vec<Series> = data
            .iter()
            .zip(&runs)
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
        let files = line_plot(
            &dir.path(&format!("figures/{name}")),
            &LinePlot {
                title: &title,
                x_label: "t / T (periods)",
                y_label: "forward velocity / v_y",
                series: &series,
                x_range: Some((0.0, PERIODS as f64)),
                ..Default::default()
            },
        )?;
        dir.record_all(files);
        let means: Vec<String> = rows
            .iter()
            .filter(|r| r.omega == o.omega && r.amplitude_scale == 1.0)
            .map(|r| match &r.error {
                None => format!("{} {}", r.model, super::claims::num(r.ratio)),
                Some(e) => format!("{} failed ({e})", r.model),
            })
            .collect();
        figs.push(FigureRef {
            png: format!("figures/{name}.png"),
            caption: format!(
                "Time simulation of the optimal gait at w = {} rad/s: forward velocity over v_y = {} m/s for the \
                 reduced (10), bilinear (7) and nonlinear (6) models, input ramped in over the first period, started \
                 at v_y. Mean over the last {AVERAGE} periods / v_y: {}.",
                o.omega,
                gait.v_y,
                means.join(", ")
            ),
        });
    }
    // the amplitude study
    let w0 = optimal.first().map(|o| o.0.omega).unwrap_or(f64::NAN);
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
    if !study.is_empty() {
        let series: Vec<Series> =
            study.iter().map(|(name, x, y)| Series { name, x, y, style: SeriesStyle::LinePoints }).collect();
        let name = "sim_amplitude_study";
        let title = format!("Amplitude study at ω = {w0} rad/s: mean velocity / (S² v_y)");
        let files = line_plot(
            &dir.path(&format!("figures/{name}")),
            &LinePlot {
                title: &title,
                x_label: "input amplitude scale S",
                y_label: "mean velocity / (S² v_y)",
                series: &series,
                log_x: true,
                x_range: Some((0.1, 1.2)),
                ..Default::default()
            },
        )?;
        dir.record_all(files);
        figs.push(FigureRef {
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
                tau * w0 / (2.0 * std::f64::consts::PI)
            ),
        });
    }
    Ok((rows, figs, rerun))
}
