//! `wingc gait basic|optimal MODEL`: the basic gait (8) and the optimal gait of Theorem 1
//! (docs/model.md#the-basic-gait, docs/model.md#the-optimal-gait-theorem-1), printed as a
//! table or JSON and written as a result directory with figures (docs/gait-json.md).

use super::load::Loaded;
use super::model_args::{prepare, ModelArgs, Prepared};
use super::progress::{self, Step};
use super::reduce::{build_reduced, check_modes, default_frequencies, solve_reduced, BasisArgs};
use super::CliError;
use clap::{Args, Subcommand, ValueEnum};
use std::io::IsTerminal;
use std::path::PathBuf;
use wing_report::gait_out::{
    self, scaled_basic, solve_optimal, Annotations, SolveOptions, Target, DEFAULT_SEARCH_GRID,
};
use wing_runtime::gait::{basic_gait, BranchChoice, Cost, GaitResult, GaitSystem, SurrogateOptions};
use wing_runtime::reduce::{reduced_basic_gait, Reduction};

/// The two gait computations.
#[derive(Debug, Subcommand)]
pub enum GaitCommand {
    /// The basic gait (8): the shape of largest thrust-to-curvature ratio, scaled to swim at v_y.
    Basic(BasicArgs),
    /// The optimal gait of Theorem 1 at one frequency, or the global optimum over a range.
    Optimal(OptimalArgs),
    /// Optimal gaits on a grid of target speeds, with a C header that interpolates them for
    /// a controller (docs/controllers.md#speed-schedules).
    Schedule(super::schedule::ScheduleArgs),
    /// The gait of least effort whose nonlinear periodic state swims at v_y (docs/refinement.md).
    Refine(super::refine::RefineArgs),
}

/// Where and how a gait is reported, the same for both gait commands.
#[derive(Debug, Args)]
pub struct OutputArgs {
    /// Write gait.json, CSV and NPY files, gait_table.h (optimal gaits) and the figures
    /// (SVG and PNG) into this directory.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Print the result as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// No progress bar and no "wrote N files" line.
    #[arg(long, short)]
    pub quiet: bool,
    /// The floating-point type of gait_table.h: float or double.
    #[arg(long, default_value = "double", value_name = "float|double")]
    pub real: wing_compiler::emit::Real,
}

/// Arguments of `wingc gait basic`.
#[derive(Debug, Args)]
pub struct BasicArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Frequency to scale the shape at so that it swims at v_y, rad/s (default: the model's
    /// gait block; without one the unit shape, largest entry 1, is reported).
    #[arg(long)]
    pub omega: Option<f64>,
    /// Solve on a reduced-order model of R basis vectors (over its combinations with the body
    /// angles at zero) and lift the shape back to the full coordinates, where it is scaled to
    /// swim at v_y (docs/reduction.md#the-basic-gait-on-a-reduced-model).
    #[arg(long, value_name = "R")]
    pub modes: Option<usize>,
    /// The reduced model's basis.
    #[command(flatten)]
    pub basis: BasisArgs,
    /// Output options.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The inputs Theorem 1 optimizes over.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BranchArg {
    /// Both mirror branches solved separately, the cheaper is the gait (mirror-symmetric
    /// models); all inputs otherwise.
    Both,
    /// Symmetric inputs only.
    #[value(alias = "symmetric")]
    Sym,
    /// Antisymmetric inputs only.
    #[value(alias = "antisymmetric")]
    Anti,
    /// All inputs, no branch split.
    Full,
}

impl From<BranchArg> for BranchChoice {
    fn from(b: BranchArg) -> Self {
        match b {
            BranchArg::Both => BranchChoice::Both,
            BranchArg::Sym => BranchChoice::Sym,
            BranchArg::Anti => BranchChoice::Anti,
            BranchArg::Full => BranchChoice::Full,
        }
    }
}

/// Arguments of `wingc gait optimal`.
#[derive(Debug, Args)]
pub struct OptimalArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// A fixed frequency, rad/s.
    #[arg(long, conflicts_with = "search")]
    pub omega: Option<f64>,
    /// Search the global optimum over a frequency range `LO..HI`, rad/s (both > 0).
    #[arg(long, value_name = "LO..HI", value_parser = parse_range)]
    pub search: Option<(f64, f64)>,
    /// Cost criterion: effort, curvature, power, or a weighted sum such as `1*effort+0.1*power`.
    #[arg(long, value_parser = parse_cost)]
    pub cost: Option<Cost>,
    /// Inputs to optimize over.
    #[arg(long, value_enum, default_value_t = BranchArg::Both)]
    pub branch: BranchArg,
    /// Number of log-spaced grid points of a search.
    #[arg(long, default_value_t = DEFAULT_SEARCH_GRID, conflicts_with = "surrogate")]
    pub grid: usize,
    /// Search with the surrogate: a coarse grid and adaptive samples locate the minima, and
    /// only those near the best are refined exactly. The same optimum from about a quarter
    /// of the evaluations; the curve is sampled unevenly (docs/scale.md#the-surrogate-search).
    #[arg(long)]
    pub surrogate: bool,
    /// Solve on a reduced-order model of R basis vectors and lift the gait back to the full
    /// coordinates (docs/reduction.md).
    #[arg(long, value_name = "R")]
    pub modes: Option<usize>,
    /// The reduced model's basis.
    #[command(flatten)]
    pub basis: BasisArgs,
    /// Output options.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Parses `LO..HI` (also `LO:HI`) into a positive, increasing frequency range.
pub fn parse_range(s: &str) -> Result<(f64, f64), String> {
    let (a, b) =
        s.split_once("..").or_else(|| s.split_once(':')).ok_or_else(|| format!("expected LO..HI, got `{s}`"))?;
    let lo: f64 = a.trim().parse().map_err(|_| format!("`{}` is not a number", a.trim()))?;
    let hi: f64 = b.trim().parse().map_err(|_| format!("`{}` is not a number", b.trim()))?;
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(format!("the range must satisfy 0 < LO < HI, got {lo}..{hi} (P(w) is undefined at w = 0)"));
    }
    Ok((lo, hi))
}

/// Parses a cost criterion: `effort`, `curvature`, `power`, or a weighted sum of them with
/// terms `W*name`, `name*W`, `name=W` or `name`, joined by `+` or `,`.
pub fn parse_cost(s: &str) -> Result<Cost, String> {
    let mut c = Cost { effort: 0.0, curvature: 0.0, power: 0.0 };
    for term in s.split(['+', ',']).map(str::trim).filter(|t| !t.is_empty()) {
        let (name, weight) = match term.split_once('*').or_else(|| term.split_once('=')) {
            // either side may hold the weight
            Some((a, b)) => match (a.trim().parse::<f64>(), b.trim().parse::<f64>()) {
                (Ok(w), Err(_)) => (b.trim(), w),
                (Err(_), Ok(w)) => (a.trim(), w),
                _ => return Err(format!("`{term}` is not a weight times a criterion")),
            },
            None => (term, 1.0),
        };
        match name {
            "effort" => c.effort += weight,
            "curvature" => c.curvature += weight,
            "power" => c.power += weight,
            other => return Err(format!("unknown criterion `{other}` (expected effort, curvature or power)")),
        }
    }
    c.validate()?;
    Ok(c)
}

fn check_omega(w: f64) -> Result<f64, CliError> {
    if w.is_finite() && w > 0.0 {
        Ok(w)
    } else {
        Err(CliError::Usage(format!("--omega must be a positive frequency in rad/s, got {w}")))
    }
}

/// Runs `wingc gait ...`.
pub fn run(cmd: GaitCommand, color: bool) -> Result<(), CliError> {
    match cmd {
        GaitCommand::Basic(a) => run_basic(&a, color),
        GaitCommand::Optimal(a) => run_optimal(&a, color),
        GaitCommand::Schedule(a) => super::schedule::run(&a, color),
        GaitCommand::Refine(a) => super::refine::run(&a, color),
    }
}

fn run_basic(args: &BasicArgs, color: bool) -> Result<(), CliError> {
    let omega = args.omega.map(check_omega).transpose()?;
    let prep = prepare(&args.model, color)?;
    let omega = omega.or(prep.loaded.model.gait.omega);
    let modes = args.modes.map(|r| check_modes(r, &prep.bilinear)).transpose()?;
    let step = Step::start(&setting_up(&prep), progress::shown(args.output.quiet || args.output.json));
    let sys = GaitSystem::new(&prep.bilinear).map_err(|e| CliError::Failed(e.to_string()))?;
    let failed = |e: &dyn std::fmt::Display| CliError::Failed(e.to_string());
    let (basic, reduction) = match modes {
        None => {
            step.say(&format!("solving the basic gait on {} coordinates", prep.bilinear.n_theta()));
            (basic_gait(&sys).map_err(|e| failed(&e))?, None)
        }
        Some(r) => {
            let show = !args.output.quiet && !args.output.json && std::io::stdout().is_terminal();
            // the basic shape has no frequency of its own: an enriched basis is built at the
            // frequency it is scaled at, else at the frequencies `wingc reduce` compares at
            let omegas = match omega {
                Some(w) => vec![w],
                None if args.basis.family().uses_frequencies() => {
                    default_frequencies(&sys, &prep.loaded.model.gait, show)?
                }
                None => Vec::new(),
            };
            drop(step);
            let red = build_reduced(&prep.bilinear, &sys, r, &args.basis, &omegas, show)?;
            (reduced_basic_gait(&sys, &red).map_err(|e| failed(&e))?, Some(red.reduction()))
        }
    };
    let result = scaled_basic(&sys, &basic, omega)?;
    match reduction {
        None => finish(&result, &sys, &args.output, &prep),
        Some(mut reduction) => {
            // the lifted shape is scaled on the full model, so the full model swims at v_y
            reduction.speed_full = result.basic.as_ref().and_then(|b| b.speed);
            reduction.speed_error = reduction.speed_full.map(|v| v / sys.v_y - 1.0);
            finish_reduced(&result, &reduction, &sys, &args.output, &prep)
        }
    }
}

/// The cost criterion of a command: `--cost`, else the model's gait block, else effort.
pub fn cost_of(flag: Option<Cost>, loaded: &Loaded) -> Result<Cost, CliError> {
    if let Some(c) = flag {
        return Ok(c);
    }
    match &loaded.model.gait.cost {
        Some(c) => {
            let cost = Cost { effort: c.effort, curvature: c.curvature, power: c.power };
            cost.validate().map_err(|e| CliError::Failed(format!("the model's gait block: {e}")))?;
            Ok(cost)
        }
        None => Ok(Cost::effort()),
    }
}

/// Flags first, then the model's gait block (a fixed frequency before a range).
pub(super) fn target_of(omega: Option<f64>, search: Option<(f64, f64)>, loaded: &Loaded) -> Result<Target, CliError> {
    let gait = &loaded.model.gait;
    Ok(match (omega, search, gait.omega, gait.search) {
        (Some(w), _, _, _) => Target::At(w),
        (None, Some(r), _, _) => Target::Search(r),
        (None, None, Some(w), _) => Target::At(check_omega(w)?),
        (None, None, None, Some((lo, hi))) => {
            Target::Search(parse_range(&format!("{lo}..{hi}")).map_err(CliError::Failed)?)
        }
        (None, None, None, None) => {
            return Err(CliError::Usage(format!(
                "give --omega W or --search LO..HI ({} has no frequency in a gait block)",
                loaded.model.name
            )))
        }
    })
}

fn run_optimal(args: &OptimalArgs, color: bool) -> Result<(), CliError> {
    let omega = args.omega.map(check_omega).transpose()?;
    let prep = prepare(&args.model, color)?;
    let opts = SolveOptions {
        cost: cost_of(args.cost, &prep.loaded)?,
        choice: args.branch.into(),
        grid: args.grid,
        surrogate: args.surrogate.then(SurrogateOptions::default),
        show_bar: !args.output.quiet && !args.output.json && std::io::stdout().is_terminal(),
    };
    let target = target_of(omega, args.search, &prep.loaded)?;
    if args.surrogate && matches!(target, Target::At(_)) {
        return Err(CliError::Usage(
            "--surrogate applies to a frequency search: give --search LO..HI instead of --omega".into(),
        ));
    }
    let modes = args.modes.map(|r| check_modes(r, &prep.bilinear)).transpose()?;
    let step = Step::start(&setting_up(&prep), progress::shown(args.output.quiet || args.output.json));
    let sys = GaitSystem::new(&prep.bilinear).map_err(|e| CliError::Failed(e.to_string()))?;
    let Some(r) = modes else {
        let result = match target {
            Target::At(w) => {
                step.say(&format!("solving Theorem 1 at w = {w} rad/s on {} coordinates", prep.bilinear.n_theta()));
                solve_optimal(&sys, target, &opts)
            }
            // a search draws its own progress bar
            Target::Search(_) => {
                drop(step);
                solve_optimal(&sys, target, &opts)
            }
        }?;
        return finish(&result, &sys, &args.output, &prep);
    };
    drop(step);
    let lifted = solve_reduced(&prep.bilinear, &sys, r, &args.basis, target, &opts)?;
    finish_reduced(&lifted.result, &lifted.reduction, &sys, &args.output, &prep)
}

/// [`finish`] for a gait solved on a reduced model: gait.json and the JSON output carry a
/// `reduction` object, the table a line naming the basis.
fn finish_reduced(
    result: &GaitResult,
    reduction: &Reduction,
    sys: &GaitSystem,
    output: &OutputArgs,
    prep: &Prepared,
) -> Result<(), CliError> {
    // the lifted gait drives the full model: it records the full model's hash and tunables
    let result = &result.clone().with_provenance(prep.bilinear.model_hash, &prep.params);
    let value = serde_json::to_value(reduction).map_err(|e| CliError::Failed(e.to_string()))?;
    let extra = Annotations::from_iter([("reduction".to_string(), value)]);
    let written = match &output.out {
        Some(dir) => gait_out::write_gait_dir_annotated(dir, result, sys, &prep.params, output.real, &extra)?,
        None => Vec::new(),
    };
    if output.json {
        let json = gait_out::annotated_json(result, &gait_out::with_limits(result, sys, &extra)?)?;
        println!("{}", wing_report::output::json_string(&json)?.trim_end());
        return Ok(());
    }
    print!("{}", gait_out::summary_table(result, sys, &prep.params));
    print!("{}", wing_report::reduce::reduction_rows(reduction));
    if let (Some(dir), false) = (&output.out, output.quiet) {
        println!("wrote {} files to {}", written.len(), dir.display());
    }
    Ok(())
}

/// Writes the result directory (data and figures) and prints the table or JSON.
fn finish(result: &GaitResult, sys: &GaitSystem, output: &OutputArgs, prep: &Prepared) -> Result<(), CliError> {
    // gait.json records the model hash and the tunable values the gait was solved with
    let result = &result.clone().with_provenance(prep.bilinear.model_hash, &prep.params);
    let written = match &output.out {
        Some(dir) => gait_out::write_gait_dir(dir, result, sys, &prep.params, output.real)?,
        None => Vec::new(),
    };
    if output.json {
        // the same object as gait.json, the torque limits included
        let json = gait_out::annotated_json(result, &gait_out::with_limits(result, sys, &Annotations::new())?)?;
        println!("{}", wing_report::output::json_string(&json)?.trim_end());
        return Ok(());
    }
    print!("{}", gait_out::summary_table(result, sys, &prep.params));
    if let (Some(dir), false) = (&output.out, output.quiet) {
        println!("wrote {} files to {}", written.len(), dir.display());
    }
    Ok(())
}

/// What a spinner says while the gait system of `prep` is made.
fn setting_up(prep: &Prepared) -> String {
    format!("setting up the gait system of {} ({} coordinates)", prep.loaded.model.name, prep.bilinear.n_theta())
}
