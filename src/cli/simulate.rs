//! `wingc simulate MODEL --gait gait.json --model reduced|bilinear|nonlinear --out DIR`:
//! drives the reduced model (10), the bilinear model (7) or the nonlinear equations (6)
//! with a gait's input `u(t) = S Re[z e^{jwt}]` and writes the time series, `summary.json`
//! and the velocity figure (docs/simulate.md). With `--periodic` it finds the periodic
//! steady state instead and writes `periodic.json` (docs/simulate.md#periodic-steady-states).

use super::model_args::{prepare, ModelArgs};
use super::progress::{self, Step};
use super::reduce::{build_reduced, check_modes, BasisArgs};
use super::CliError;
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use wing_report::output::format_f64;
use wing_report::plant::{run_periodic_plant, run_plant};
use wing_report::simulation::{
    check_gait_provenance, periodic_summary, read_gait, run_one_observed, run_periodic, write_periodic, write_run,
    PeriodicSummary, Settings, Summary,
};
use wing_runtime::gait::GaitSystem;
use wing_runtime::reduce::ReducedModel;
use wing_runtime::simulate::{ModelKind, Scheme, SimProgress, SimResult};

/// The equations to integrate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Equations {
    /// The reduced model (10): the shape equation at the simulated speed, `v_y` a state.
    Reduced,
    /// The bilinear model (7), every free translation velocity a state.
    Bilinear,
    /// The full nonlinear equations (6).
    #[value(alias = "full")]
    Nonlinear,
}

impl From<Equations> for ModelKind {
    fn from(e: Equations) -> Self {
        match e {
            Equations::Reduced => ModelKind::Reduced,
            Equations::Bilinear => ModelKind::Bilinear,
            Equations::Nonlinear => ModelKind::Nonlinear,
        }
    }
}

/// Arguments of `wingc simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The model (the one the gait was computed for).
    #[command(flatten)]
    pub model: ModelArgs,
    /// The gait: a gait.json written by `wingc gait optimal`.
    #[arg(long)]
    pub gait: PathBuf,
    /// The equations.
    #[arg(long = "model", id = "equations", value_enum)]
    pub equations: Equations,
    /// Periods to simulate.
    #[arg(long, default_value_t = 10)]
    pub periods: usize,
    /// Scale S of the gait's input amplitudes (the bilinear speed scales with S^2).
    #[arg(long, default_value_t = 1.0)]
    pub amplitude_scale: f64,
    /// Time steps per period.
    #[arg(long, default_value_t = 200)]
    pub steps_per_period: usize,
    /// Keep every N-th step in the time series (1: every step); a long run needs it, since
    /// the series is held in memory (at most a million rows).
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub record_every: usize,
    /// The time-stepping rule: `midpoint` (energy-exact for the quadratic energy of the
    /// reduced and bilinear models) or `sdirk2` (L-stable: damps the lattice modes a step
    /// does not resolve; docs/simulate.md#time-stepping). Default: `sdirk2` for the periodic
    /// state of the nonlinear equations, `midpoint` otherwise.
    #[arg(long, value_name = "midpoint|sdirk2")]
    pub scheme: Option<Scheme>,
    /// The mean velocity is taken over this many last periods (default: 2, or 1 for a run
    /// of one period).
    #[arg(long, value_name = "N")]
    pub average_periods: Option<usize>,
    /// Initial forward velocity, m/s (default: the predicted S^2 v_y, so that the short run
    /// measures the periodic state rather than the slow speed-up from rest).
    #[arg(long)]
    pub initial_velocity: Option<f64>,
    /// Output directory (optional with --periodic).
    #[arg(long, short, required_unless_present = "periodic")]
    pub out: Option<PathBuf>,
    /// Print summary.json (periodic.json with --periodic) on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Find the periodic steady state by shooting on the period map instead of simulating
    /// from rest (--periods, --average-periods and --initial-velocity do not apply).
    #[arg(long)]
    pub periodic: bool,
    /// Simulate a gait even when it records another model hash or other tunable values.
    #[arg(long)]
    pub allow_foreign_gait: bool,
    /// Integrate the reduced model (10) on R basis vectors with the plant stepper, or with
    /// --periodic find its periodic state on them (the reduced equations only: the bilinear
    /// and nonlinear equations need the lattice).
    #[arg(long, value_name = "R")]
    pub modes: Option<usize>,
    /// The basis of --modes (enriched at the gait's frequency).
    #[command(flatten)]
    pub basis: BasisArgs,
}

/// Why `--modes` goes with `--model reduced` only.
const MODES_NEED_REDUCED: &str = "--modes R needs --model reduced: the bilinear (7) and nonlinear (6) \
    equations need the lattice (the drag of every free axis, L(theta) and Q(theta), or the mass positions), \
    which a projection on R basis vectors does not keep; the reduced model (10) needs only the forward-axis terms";

/// The reduced model of `--modes R`, its basis enriched at the gait's frequency.
fn reduced_for(
    r: usize,
    args: &SimulateArgs,
    prep: &super::model_args::Prepared,
    gait: &wing_runtime::gait::GaitResult,
) -> Result<ReducedModel, CliError> {
    let r = check_modes(r, &prep.bilinear)?;
    let sys = GaitSystem::new(&prep.bilinear).map_err(|e| CliError::Failed(e.to_string()))?;
    build_reduced(&prep.bilinear, &sys, r, &args.basis, &[gait.omega], false)
}

/// The reduced-coordinate run of `--modes R`.
fn run_modes(
    r: usize,
    args: &SimulateArgs,
    prep: &super::model_args::Prepared,
    gait: &wing_runtime::gait::GaitResult,
    settings: &Settings,
) -> Result<SimResult, CliError> {
    let red = reduced_for(r, args, prep, gait)?;
    Ok(run_plant(&red, &prep.bilinear, &prep.params, gait, settings)?)
}

/// The periodic summary printed by default.
fn print_periodic(s: &PeriodicSummary, out: Option<&std::path::Path>) {
    println!(
        "periodic {} state of {} driven by {} (w = {} rad/s, S = {}, {} steps per period, {})",
        s.equations,
        s.model,
        s.gait,
        format_f64(s.omega),
        format_f64(s.amplitude_scale),
        s.steps_per_period,
        s.scheme
    );
    if let Some(r) = &s.reduction {
        let basis = r.basis.map_or_else(|| "given".to_string(), |b| b.to_string());
        println!("  on R = {} reduced coordinates ({basis} basis; the state is over them)", r.modes);
    }
    println!("  residual |Phi_T(x) - x| / |x|  {:.3e}", s.residual);
    let unconverged = if s.floquet_converged { "" } else { " (not converged: the largest may be larger)" };
    println!("  largest Floquet multiplier    {:.6}{unconverged}", s.floquet_max);
    let v = s.mean_velocity_vector;
    println!(
        "  mean forward velocity         {:.6e} m/s (x {:.3e}, z {:.3e}; speed {:.6e})",
        s.mean_velocity, v[0], v[2], s.speed
    );
    println!(
        "  predicted S^2 v_y             {:.6e} m/s (v_y = {} m/s)",
        s.predicted_velocity,
        format_f64(s.target_velocity)
    );
    println!("  effort mean(u^T u)            {:.6e} N^2 m^2", s.effort);
    println!("  dissipated power              {:.6e} W (actuator {:.6e} W)", s.dissipated_power, s.actuator_power);
    println!(
        "  Newton iterations             {} ({} periods integrated, {:.2} s)",
        s.iterations, s.period_evaluations, s.wall_s
    );
    if let Some(dir) = out {
        println!("wrote {}", dir.join("periodic.json").display());
    }
}

/// The summary printed by default.
fn print_summary(s: &Summary, n_files: usize, out: &std::path::Path) {
    println!(
        "{} model of {} driven by {} (w = {} rad/s, S = {})",
        s.equations,
        s.model,
        s.gait,
        format_f64(s.omega),
        format_f64(s.amplitude_scale)
    );
    println!(
        "  periods {} x {} steps (h = {:.3e} s), mean over the last {}",
        s.periods, s.steps_per_period, s.step, s.average_periods
    );
    println!("  mean forward velocity  {:.6e} m/s", s.mean_velocity);
    println!("  predicted S^2 v_y      {:.6e} m/s (v_y = {} m/s)", s.predicted_velocity, format_f64(s.target_velocity));
    println!("  ratio                  {:.6}", s.ratio);
    let e = &s.energy;
    println!(
        "  energy balance         work {:.6e} J = dissipated {:.6e} J + stored change {:.6e} J (relative residual {:.1e})",
        e.actuator_work,
        e.dissipated,
        e.stored_final - e.stored_initial,
        e.relative_residual
    );
    let cols: Vec<&str> = s.recorded.iter().map(|m| m.column.as_str()).collect();
    println!("  recorded masses        {}", cols.join(", "));
    println!("wrote {n_files} files to {}", out.display());
}

/// The rule when `--scheme` is not given. The periodic state of the nonlinear equations
/// takes `sdirk2`: the midpoint rule's one virtue there, an exact energy balance, holds only
/// for the quadratic energy of (7) and (10), while its undamped unresolved lattice modes set
/// the largest Floquet multiplier of its period map (on the paper's triangular model at
/// `w = 4`: 0.8243 at 200 steps per period, 0.6579 at 400, which `sdirk2` gives at 100, 200
/// and 400) and slow the shooting's linear solves (docs/simulate.md#periodic-steady-states).
fn default_scheme(equations: Equations, periodic: bool) -> Scheme {
    match (equations, periodic) {
        (Equations::Nonlinear, true) => Scheme::Sdirk2,
        _ => Scheme::Midpoint,
    }
}

/// The periods the mean velocity is taken over, unless told (fewer in a shorter run).
const DEFAULT_AVERAGE_PERIODS: usize = 2;

/// Runs `wingc simulate`.
pub fn run(args: &SimulateArgs, color: bool) -> Result<(), CliError> {
    let settings = Settings {
        periods: args.periods,
        steps_per_period: args.steps_per_period,
        average_periods: args.average_periods.unwrap_or(DEFAULT_AVERAGE_PERIODS.min(args.periods)),
        amplitude_scale: args.amplitude_scale,
        initial_velocity: args.initial_velocity,
        record_every: args.record_every,
        scheme: args.scheme.unwrap_or_else(|| default_scheme(args.equations, args.periodic)),
    };
    // bad settings are usage errors before anything is loaded; a periodic state is not
    // checked against the settings it does not use
    if args.periodic {
        settings.validate_periodic()?;
    } else {
        settings.validate()?;
    }
    if args.modes.is_some() && args.equations != Equations::Reduced {
        return Err(CliError::Usage(MODES_NEED_REDUCED.into()));
    }
    let prep = prepare(&args.model, color)?;
    let gait = read_gait(&args.gait, &prep.bilinear)?;
    if !args.allow_foreign_gait {
        check_gait_provenance(&gait, &prep.bilinear, &prep.params, "pass --allow-foreign-gait to simulate it anyway")?;
    }
    let gait_name = args.gait.display().to_string();
    let what = format!(
        "{} the {} equations of {} ({} coordinates{})",
        if args.periodic {
            "finding the periodic state of".to_string()
        } else {
            format!("simulating {} periods of", args.periods)
        },
        format!("{:?}", args.equations).to_lowercase(),
        prep.loaded.model.name,
        prep.bilinear.n_theta(),
        args.modes.map_or(String::new(), |r| format!(", reduced to {r}"))
    );
    let step = Step::start(&what, progress::shown(args.json));
    if args.periodic {
        let (p, wall, reduction) = match args.modes {
            Some(r) => {
                let red = reduced_for(r, args, &prep, &gait)?;
                let (p, wall) = run_periodic_plant(&red, &prep.bilinear, &prep.params, &gait, &settings)?;
                (p, wall, Some(red.reduction()))
            }
            None => {
                let (p, wall) = run_periodic(args.equations.into(), &prep.bilinear, &gait, &settings)?;
                (p, wall, None)
            }
        };
        drop(step);
        let summary = PeriodicSummary { reduction, ..periodic_summary(&p, &gait, &gait_name, &settings, wall) };
        if let Some(dir) = &args.out {
            write_periodic(dir, &summary)?;
        }
        if args.json {
            println!("{}", wing_report::output::json_string(&summary)?.trim_end());
        } else {
            print_periodic(&summary, args.out.as_deref());
        }
        return Ok(());
    }
    let Some(out) = &args.out else {
        return Err(CliError::Usage("--out DIR is required (except with --periodic)".into()));
    };
    let r = match args.modes {
        Some(r) => run_modes(r, args, &prep, &gait, &settings)?,
        None => {
            // the spinner says which period runs, so a long run shows how far it has got
            let mut observe = |p: SimProgress| match p {
                SimProgress::SetUp => step.say(&format!("{what}: period 1")),
                SimProgress::Period { done, of } if done < of => step.say(&format!("{what}: period {}", done + 1)),
                SimProgress::Period { .. } => step.say(&format!("{what}: writing the results")),
            };
            run_one_observed(args.equations.into(), &prep.bilinear, &gait, &settings, &mut observe)?
        }
    };
    drop(step);
    let geometry = &prep.bilinear.parts.geometry;
    let (summary, files) = write_run(out, &r, &gait, &gait_name, &settings, geometry)?;
    if args.json {
        println!("{}", wing_report::output::json_string(&summary)?.trim_end());
    } else {
        print_summary(&summary, files.len(), out);
    }
    Ok(())
}
