//! `wingc simulate MODEL --gait gait.json --model reduced|bilinear|nonlinear --out DIR`:
//! drives the reduced model (10), the bilinear model (7) or the nonlinear equations (6)
//! with a gait's input `u(t) = S Re[z e^{jwt}]` (issue 6) and writes the time series,
//! `summary.json` and a velocity plot.

use super::gait::{prepare, ModelArgs};
use super::CliError;
use clap::Args;
use serde::Serialize;
use std::path::{Path, PathBuf};
use wing_report::output::{format_f64, OutputDir, Table};
use wing_report::plot::{line_plot, LinePlot, Series, SeriesStyle};
use wing_runtime::gait::GaitResult;
use wing_runtime::simulate::{simulate, Drive, EnergyBalance, ModelKind, SimOptions, SimResult};
use wing_runtime::BilinearModel;

/// Arguments of `wingc simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The model (the one the gait was computed for).
    #[command(flatten)]
    pub model: ModelArgs,
    /// The gait: a gait.json written by `wingc gait optimal`.
    #[arg(long)]
    pub gait: PathBuf,
    /// The equations: reduced (10), bilinear (7) or nonlinear (6).
    #[arg(long = "model", id = "equations", value_name = "reduced|bilinear|nonlinear")]
    pub equations: String,
    /// Periods to simulate.
    #[arg(long, default_value_t = 10)]
    pub periods: usize,
    /// Scale S of the gait's input amplitudes (the bilinear speed scales with S^2).
    #[arg(long, default_value_t = 1.0)]
    pub amplitude_scale: f64,
    /// Time steps per period (implicit midpoint rule).
    #[arg(long, default_value_t = 200)]
    pub steps_per_period: usize,
    /// The mean velocity is taken over this many last periods.
    #[arg(long, default_value_t = 2)]
    pub average_periods: usize,
    /// Initial forward velocity, m/s (default: the predicted S^2 v_y, so that the short run
    /// measures the periodic state rather than the slow speed-up from rest).
    #[arg(long)]
    pub initial_velocity: Option<f64>,
    /// Output directory.
    #[arg(long, short)]
    pub out: PathBuf,
    /// Print summary.json on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `summary.json`: the result of one simulation without its time series.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Model name.
    pub model: String,
    /// The equations integrated.
    pub equations: ModelKind,
    /// The gait file.
    pub gait: String,
    /// Drive frequency, rad/s.
    pub omega: f64,
    /// Amplitude scale S.
    pub amplitude_scale: f64,
    /// Periods simulated.
    pub periods: usize,
    /// Time steps per period.
    pub steps_per_period: usize,
    /// Time step, s.
    pub step: f64,
    /// Initial forward velocity, m/s.
    pub initial_velocity: f64,
    /// Mean forward velocity over the last `average_periods` periods, m/s.
    pub mean_velocity: f64,
    /// Periods the mean is taken over.
    pub average_periods: usize,
    /// The gait's target velocity v_y, m/s.
    pub target_velocity: f64,
    /// What the bilinear theory predicts at scale S: `S^2 v_y`.
    pub predicted_velocity: f64,
    /// `mean_velocity / (S^2 v_y)`.
    pub ratio: f64,
    /// Energy balance: actuator work = dissipation + change of stored energy.
    pub energy: EnergyBalance,
    /// Newton iterations in total.
    pub newton_iterations: usize,
    /// Largest Newton iteration count of a step.
    pub max_newton_per_step: usize,
    /// Theta indices of the masses in the time series.
    pub recorded_masses: Vec<usize>,
    /// Files written.
    pub files: Vec<String>,
}

/// Parses `reduced`, `bilinear` or `nonlinear`.
pub fn parse_kind(s: &str) -> Result<ModelKind, CliError> {
    match s {
        "reduced" => Ok(ModelKind::Reduced),
        "bilinear" => Ok(ModelKind::Bilinear),
        "nonlinear" | "full" => Ok(ModelKind::Nonlinear),
        other => Err(CliError::Usage(format!("--model must be reduced, bilinear or nonlinear, got `{other}`"))),
    }
}

/// Reads a gait.json and checks that it can drive `bil`.
pub fn read_gait(path: &Path, bil: &BilinearModel) -> Result<GaitResult, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Failed(format!("cannot read the gait `{}`: {e}", path.display())))?;
    let gait: GaitResult = serde_json::from_str(&text)
        .map_err(|e| CliError::Failed(format!("`{}` is not a gait.json: {e}", path.display())))?;
    if gait.inputs.is_empty() {
        return Err(CliError::Failed(format!(
            "`{}` holds a {} gait without actuator inputs; simulate needs the inputs z of an optimal gait \
             (wingc gait optimal ... --out DIR)",
            path.display(),
            gait.kind
        )));
    }
    if gait.model != bil.parts.name || gait.inputs.len() != bil.n_inputs() {
        return Err(CliError::Failed(format!(
            "the gait is for model `{}` with {} inputs, the model is `{}` with {}",
            gait.model,
            gait.inputs.len(),
            bil.parts.name,
            bil.n_inputs()
        )));
    }
    if !(gait.omega.is_finite() && gait.omega > 0.0) {
        return Err(CliError::Failed(format!("the gait's frequency {} is not positive", gait.omega)));
    }
    Ok(gait)
}

/// Simulation settings of a run.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Periods.
    pub periods: usize,
    /// Steps per period.
    pub steps_per_period: usize,
    /// Averaging window, periods.
    pub average_periods: usize,
    /// Amplitude scale.
    pub amplitude_scale: f64,
    /// Initial forward velocity (`None`: `S^2 v_y`).
    pub initial_velocity: Option<f64>,
    /// Keep every this many steps.
    pub record_every: usize,
}

/// Runs one simulation of `kind` driven by `gait`.
pub fn run_one(kind: ModelKind, bil: &BilinearModel, gait: &GaitResult, s: &Settings) -> Result<SimResult, CliError> {
    if !(s.amplitude_scale.is_finite() && s.amplitude_scale >= 0.0) {
        return Err(CliError::Usage(format!("--amplitude-scale must be >= 0, got {}", s.amplitude_scale)));
    }
    if s.periods == 0 || s.average_periods == 0 || s.average_periods > s.periods || s.steps_per_period < 4 {
        return Err(CliError::Usage(format!(
            "need --periods >= 1, 1 <= --average-periods <= --periods and --steps-per-period >= 4 (got {}, {}, {})",
            s.periods, s.average_periods, s.steps_per_period
        )));
    }
    let drive = Drive::new(gait.omega, gait.z(), s.amplitude_scale);
    let v0 = s.initial_velocity.unwrap_or(s.amplitude_scale * s.amplitude_scale * gait.v_y);
    let opts = SimOptions {
        periods: s.periods,
        steps_per_period: s.steps_per_period,
        average_periods: s.average_periods,
        record_every: s.record_every.max(1),
        initial_forward_velocity: v0,
        target_velocity: Some(gait.v_y),
        ..SimOptions::default()
    };
    simulate(kind, bil, &drive, &opts).map_err(|e| CliError::Failed(format!("{kind} simulation: {e}")))
}

/// Writes the time series (CSV, NPY), the velocity plot and summary.json into `dir`.
pub fn write_run(
    dir: &Path,
    r: &SimResult,
    gait: &GaitResult,
    gait_name: &str,
    s: &Settings,
) -> Result<(Summary, Vec<PathBuf>), CliError> {
    let mut out = OutputDir::create(dir)?;
    let ser = &r.series;
    let mut table = Table::new().column("t", ser.t.clone());
    for (c, name) in ["v_x", "v_y", "v_z"].iter().enumerate() {
        table.push(*name, ser.velocity.iter().map(|v| v[c]).collect::<Vec<_>>());
    }
    for (c, name) in ["x", "y", "z"].iter().enumerate() {
        table.push(*name, ser.position.iter().map(|v| v[c]).collect::<Vec<_>>());
    }
    for (c, name) in ["yaw", "roll", "pitch"].iter().enumerate() {
        table.push(*name, ser.orientation.iter().map(|v| v[c]).collect::<Vec<_>>());
    }
    for (k, id) in ser.mass_ids.iter().enumerate() {
        table.push(
            format!("z_{id}"),
            ser.mass_z.iter().map(|row| row.get(k).copied().unwrap_or(f64::NAN)).collect::<Vec<_>>(),
        );
    }
    out.write_csv("timeseries.csv", &table)?;
    let cols = table.columns();
    let n = table.n_rows();
    let mut flat = Vec::with_capacity(n * cols.len());
    for i in 0..n {
        flat.extend(cols.iter().map(|c| c.1[i]));
    }
    out.write_npy("timeseries.npy", &[n, cols.len()], &flat)?;
    let predicted = s.amplitude_scale * s.amplitude_scale * gait.v_y;
    let title = format!(
        "{} model, {}: forward velocity (w = {} rad/s, S = {})",
        r.model,
        gait.model,
        format_f64(gait.omega),
        format_f64(s.amplitude_scale)
    );
    let flat_line = vec![predicted; ser.t.len()];
    let t_end = ser.t.last().copied().unwrap_or(0.0);
    let t_avg = t_end - r.average_periods as f64 * 2.0 * std::f64::consts::PI / gait.omega;
    let avg_t = vec![t_avg, t_end];
    let avg_v = vec![r.mean_velocity; 2];
    let series = [
        Series { name: "forward velocity v_y(t)", x: &ser.t, y: &ser.forward_velocity, style: SeriesStyle::Line },
        Series { name: "predicted S² v_y", x: &ser.t, y: &flat_line, style: SeriesStyle::Dashed },
        Series { name: "mean over the last periods", x: &avg_t, y: &avg_v, style: SeriesStyle::Line },
    ];
    let files = line_plot(
        &out.path("velocity"),
        &LinePlot {
            title: &title,
            x_label: "t [s]",
            y_label: "forward velocity [m/s]",
            series: &series,
            ..Default::default()
        },
    )?;
    out.record_all(files);
    let summary = Summary {
        model: gait.model.clone(),
        equations: r.model,
        gait: gait_name.to_string(),
        omega: r.omega,
        amplitude_scale: r.amplitude_scale,
        periods: r.periods,
        steps_per_period: s.steps_per_period,
        step: r.step,
        initial_velocity: s.initial_velocity.unwrap_or(predicted),
        mean_velocity: r.mean_velocity,
        average_periods: r.average_periods,
        target_velocity: gait.v_y,
        predicted_velocity: predicted,
        ratio: if predicted > 0.0 { r.mean_velocity / predicted } else { f64::NAN },
        energy: r.energy.clone(),
        newton_iterations: r.newton_iterations,
        max_newton_per_step: r.max_newton_per_step,
        recorded_masses: ser.mass_ids.clone(),
        files: out
            .relative_files()
            .iter()
            .map(|p| p.display().to_string())
            .chain(std::iter::once("summary.json".to_string()))
            .collect(),
    };
    out.write_json("summary.json", &summary)?;
    Ok((summary, out.files().to_vec()))
}

/// Runs `wingc simulate`.
pub fn run(args: &SimulateArgs, color: bool) -> Result<(), CliError> {
    let kind = parse_kind(&args.equations)?;
    let settings = Settings {
        periods: args.periods,
        steps_per_period: args.steps_per_period,
        average_periods: args.average_periods,
        amplitude_scale: args.amplitude_scale,
        initial_velocity: args.initial_velocity,
        record_every: 1,
    };
    if let Some(v) = args.initial_velocity {
        if !v.is_finite() {
            return Err(CliError::Usage(format!("--initial-velocity must be finite, got {v}")));
        }
    }
    let prep = prepare(&args.model, color)?;
    let gait = read_gait(&args.gait, &prep.bilinear)?;
    let r = run_one(kind, &prep.bilinear, &gait, &settings)?;
    let (summary, files) = write_run(&args.out, &r, &gait, &args.gait.display().to_string(), &settings)?;
    if args.json {
        println!("{}", wing_report::output::json_string(&summary)?.trim_end());
        return Ok(());
    }
    println!(
        "{} model of {} driven by {} (w = {} rad/s, S = {})",
        kind,
        summary.model,
        summary.gait,
        format_f64(summary.omega),
        format_f64(summary.amplitude_scale)
    );
    println!(
        "  periods {} x {} steps (h = {:.3e} s), mean over the last {}",
        summary.periods, summary.steps_per_period, summary.step, summary.average_periods
    );
    println!("  mean forward velocity  {:.6e} m/s", summary.mean_velocity);
    println!(
        "  predicted S^2 v_y      {:.6e} m/s (v_y = {} m/s)",
        summary.predicted_velocity,
        format_f64(summary.target_velocity)
    );
    println!("  ratio                  {:.6}", summary.ratio);
    let e = &summary.energy;
    println!(
        "  energy balance         work {:.6e} J = dissipated {:.6e} J + stored change {:.6e} J (relative residual {:.1e})",
        e.actuator_work,
        e.dissipated,
        e.stored_final - e.stored_initial,
        e.relative_residual
    );
    println!("wrote {} files to {}", files.len(), args.out.display());
    Ok(())
}
