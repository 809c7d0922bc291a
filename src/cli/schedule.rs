//! `wingc gait schedule MODEL --speeds LO..HI --n N (--omega W | --search LO..HI)`: optimal
//! gaits on a speed grid, `schedule.json` and the C header `<model>_schedule.h`
//! (docs/controllers.md#speed-schedules).

use super::gait::{parse_range, target_of, BranchArg};
use super::model_args::{prepare, ModelArgs};
use super::progress::Step;
use super::reduce::{build_reduced, check_modes, log_grid, BasisArgs};
use super::CliError;
use clap::Args;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;
use wing_report::gait_out::{Target, DEFAULT_SEARCH_GRID};
use wing_report::schedule::{summary_table, write_schedule_dir, ScheduleFile};
use wing_runtime::gait::GaitSystem;
use wing_runtime::schedule::{solve_schedule, FrequencyMode, ScheduleOptions};

/// Default number of grid speeds.
pub const DEFAULT_SPEEDS: usize = 8;
/// Frequencies of the enrichment of a reduced model for a searched schedule: log-spaced.
const RANGE_BASIS_POINTS: usize = 5;

/// Arguments of `wingc gait schedule`.
#[derive(Debug, Args)]
pub struct ScheduleArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The commanded-speed range `LO..HI`, m/s (0 < LO < HI).
    #[arg(long, value_name = "LO..HI")]
    pub speeds: String,
    /// Number of evenly spaced grid speeds (at least 2).
    #[arg(long, default_value_t = DEFAULT_SPEEDS)]
    pub n: usize,
    /// One frequency for every speed, rad/s.
    #[arg(long, conflicts_with = "search")]
    pub omega: Option<f64>,
    /// Search the optimal frequency over `LO..HI` rad/s at every speed.
    #[arg(long, value_name = "LO..HI")]
    pub search: Option<String>,
    /// Log-spaced grid points of each frequency search.
    #[arg(long, default_value_t = DEFAULT_SEARCH_GRID)]
    pub grid: usize,
    /// Inputs to optimize over.
    #[arg(long, value_enum, default_value_t = BranchArg::Both)]
    pub branch: BranchArg,
    /// Solve the gaits on a reduced-order model of R basis vectors (docs/reduction.md); the
    /// inputs stay the full model's.
    #[arg(long, value_name = "R")]
    pub modes: Option<usize>,
    /// The reduced model's basis.
    #[command(flatten)]
    pub basis: BasisArgs,
    /// The floating-point type of the C header: float or double.
    #[arg(long, default_value = "double", value_name = "float|double")]
    pub real: wing_compiler::emit::Real,
    /// Write schedule.json and the C header into this directory.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Print schedule.json instead of the table.
    #[arg(long)]
    pub json: bool,
    /// No progress output and no "wrote N files" line.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `LO..HI` as a speed range, m/s (a bad range is a failed request: exit 1).
fn parse_speeds(text: &str) -> Result<(f64, f64), CliError> {
    let (a, b) = text
        .split_once("..")
        .ok_or_else(|| CliError::Failed(format!("--speeds: expected LO..HI in m/s, got `{text}`")))?;
    let num = |s: &str| {
        s.trim().parse::<f64>().map_err(|_| CliError::Failed(format!("--speeds: `{}` is not a number", s.trim())))
    };
    let (lo, hi) = (num(a)?, num(b)?);
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(CliError::Failed(format!(
            "--speeds: the range must satisfy 0 < LO < HI, got {lo}..{hi} m/s (an empty or inverted range has no grid)"
        )));
    }
    Ok((lo, hi))
}

/// Runs `wingc gait schedule`.
pub fn run(args: &ScheduleArgs, color: bool) -> Result<(), CliError> {
    let (lo, hi) = parse_speeds(&args.speeds)?;
    let search =
        args.search.as_deref().map(parse_range).transpose().map_err(|e| CliError::Failed(format!("--search: {e}")))?;
    if let Some(w) = args.omega.filter(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(CliError::Failed(format!("--omega must be a positive frequency in rad/s, got {w}")));
    }
    let prep = prepare(&args.model, color)?;
    let frequency = match target_of(args.omega, search, &prep.loaded)? {
        Target::At(w) => FrequencyMode::Fixed(w),
        Target::Search((lo, hi)) => FrequencyMode::Search { lo, hi, grid: args.grid },
    };
    let opts = ScheduleOptions { lo, hi, n: args.n, frequency, choice: args.branch.into() };
    opts.validate().map_err(|e| CliError::Failed(e.to_string()))?;
    let modes = args.modes.map(|r| check_modes(r, &prep.bilinear)).transpose()?;
    let show = !args.quiet && !args.json && std::io::stderr().is_terminal();
    let start = Instant::now();
    let sys = GaitSystem::new(&prep.bilinear).map_err(|e| CliError::Failed(e.to_string()))?;
    let n_inputs = sys.n_inputs;
    let reduced = match modes {
        None => None,
        Some(r) => {
            let omegas = match frequency {
                FrequencyMode::Fixed(w) => vec![w],
                FrequencyMode::Search { lo, hi, .. } => log_grid((lo, hi), RANGE_BASIS_POINTS),
            };
            Some(build_reduced(&prep.bilinear, &sys, r, &args.basis, &omegas, show)?)
        }
    };
    let schedule = {
        let _step = Step::start(&format!("solving {} grid gaits and {} midpoints", args.n, args.n - 1), show);
        solve_schedule(sys, reduced, &opts).map_err(|e| CliError::Failed(e.to_string()))?
    };
    let wall = start.elapsed().as_secs_f64();
    let file = ScheduleFile::new(schedule, prep.bilinear.model_hash, &prep.params, args.real, n_inputs, wall);
    let written = match &args.out {
        Some(dir) => write_schedule_dir(dir, &file, prep.bilinear.model_hash)?,
        None => Vec::new(),
    };
    if args.json {
        println!("{}", wing_report::output::json_string(&file)?.trim_end());
        return Ok(());
    }
    print!("{}", summary_table(&file));
    if let (Some(dir), false) = (&args.out, args.quiet) {
        println!("wrote {} files to {}", written.len(), dir.display());
    }
    Ok(())
}
