//! `wingc reduce MODEL --modes R`: a reduced-order model (the bilinear model (7) projected
//! on R basis vectors, docs/reduction.md) and its accuracy against the full model; and the
//! `--modes R --basis KIND` flags `wingc gait optimal` shares.

use super::model_args::{prepare, ModelArgs};
use super::progress::Step;
use super::CliError;
use clap::{Args, ValueEnum};
use std::io::IsTerminal;
use std::path::PathBuf;
use wing_report::gait_out::{solve_optimal, SolveOptions, Target};
use wing_report::plant::plant_files;
use wing_report::reduce::{summary_table, write_reduce_dir, ReduceReport};
use wing_runtime::gait::{search_curve, GaitSystem, SearchOptions};
use wing_runtime::reduce::{accuracy_at, lift_gait, state_space, BasisFamily, LiftedGait, ReducedModel};
use wing_runtime::BilinearModel;

/// The two slow gait frequencies of the default accuracy check, rad/s.
const SLOW_OMEGAS: [f64; 2] = [4.0, 8.0];
/// The range searched for the full model's global optimum when the model has no search range
/// of its own, rad/s.
const DEFAULT_SEARCH: (f64, f64) = (0.2, 50.0);
/// Frequencies of the enrichment of a reduced model for a search range: log-spaced over it.
const RANGE_BASIS_POINTS: usize = 5;

/// The basis kinds of `--basis` (docs/reduction.md#bases).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BasisArg {
    /// The lowest natural modes only (plain modal truncation).
    Modal,
    /// Modes and static-correction shapes (K + sigma J0)^-1 B.
    Static,
    /// Modes and block rational Krylov vectors A(w)^-1 B at the frequencies.
    Krylov,
    /// Modes and the full model's optimal gait shapes and their adjoints at the frequencies
    /// (the most accurate for a given R).
    Gait,
}

impl From<BasisArg> for BasisFamily {
    fn from(b: BasisArg) -> Self {
        match b {
            BasisArg::Modal => BasisFamily::Modal,
            BasisArg::Static => BasisFamily::Static,
            BasisArg::Krylov => BasisFamily::Krylov,
            BasisArg::Gait => BasisFamily::Gait,
        }
    }
}

/// The basis options beside `--modes R`.
#[derive(Debug, Args)]
pub struct BasisArgs {
    /// Basis kind of the reduced model [default: gait].
    #[arg(long, value_enum, requires = "modes")]
    pub basis: Option<BasisArg>,
    /// Enrichment (non-modal) vectors among the R (default: 14 for the gait basis from R = 24,
    /// in proportion below; R/4 static; R/2 Krylov).
    #[arg(long, value_name = "N", requires = "modes")]
    pub extra: Option<usize>,
}

impl BasisArgs {
    /// The basis family asked for (the gait basis unless `--basis` says otherwise).
    pub fn family(&self) -> BasisFamily {
        self.basis.unwrap_or(BasisArg::Gait).into()
    }
}

/// Arguments of `wingc reduce`.
#[derive(Debug, Args)]
pub struct ReduceArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Number of basis vectors R (1 ..= the number of coordinates).
    #[arg(long, value_name = "R")]
    pub modes: usize,
    /// The basis kind and its enrichment.
    #[command(flatten)]
    pub basis: BasisArgs,
    /// Frequencies to compare at (and to enrich the basis at), rad/s; repeat or separate by
    /// commas (default: 4, 8 and the full model's global optimum over the model's search
    /// range, else 0.2..50; or the model's own gait frequency).
    #[arg(long, value_name = "W", num_args = 1.., value_delimiter = ',')]
    pub omega: Vec<f64>,
    /// Write accuracy.json/.csv, reduced.json, basis.npy and the projected matrices here, with
    /// plant.json and `<model>_plant.h` (and the state-space files with --state-space).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Print the accuracy as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Also write the linearized plant as a discrete-time (A, B, C, D) for this sample time,
    /// s (zero-order hold; needs --out).
    #[arg(long, value_name = "DT", requires = "out")]
    pub state_space: Option<f64>,
    /// The floating-point type of the C headers written with --out: float or double.
    #[arg(long, default_value = "double", value_name = "float|double")]
    pub real: wing_compiler::emit::Real,
    /// No progress output and no "wrote N files" line.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `r` checked against the model's coordinates before anything is computed or written.
pub fn check_modes(r: usize, model: &BilinearModel) -> Result<usize, CliError> {
    let n = model.n_theta();
    if r == 0 || r > n {
        return Err(CliError::Failed(format!(
            "--modes must be between 1 and the number of shape and orientation coordinates of {} ({n}), got {r}",
            model.parts.name
        )));
    }
    Ok(r)
}

/// Builds the reduced model of `r` vectors of `family` (enriched at `omegas`).
pub fn build_reduced(
    model: &BilinearModel,
    sys: &GaitSystem,
    r: usize,
    basis: &BasisArgs,
    omegas: &[f64],
    show: bool,
) -> Result<ReducedModel, CliError> {
    let family = basis.family();
    if matches!(family, BasisFamily::Modal) && basis.extra.is_some() {
        return Err(CliError::Usage(
            "--extra applies to the gait, static and krylov bases: a modal basis is R natural modes \
             (leave out --extra, or choose another --basis)"
                .into(),
        ));
    }
    let kind = family.kind(r, basis.extra, omegas);
    let _step = Step::start(&format!("building the {family} basis of R = {r}"), show);
    ReducedModel::new(model, sys, r, &kind).map_err(|e| CliError::Failed(e.to_string()))
}

/// Local minima of a first reduced search that enrich the basis of the second one.
const REFINE_MINIMA: usize = 3;

/// Solves Theorem 1 on a reduced model of `r` vectors at `target` and lifts the gait to the
/// full model. For a search with an enriched basis the reduced model is built twice: first
/// enriched over a log grid of the range, then at the lowest local minima that search found
/// (a basis enriched at the optimum is accurate there, one over a coarse grid is not).
pub fn solve_reduced(
    model: &BilinearModel,
    sys: &GaitSystem,
    r: usize,
    basis: &BasisArgs,
    target: Target,
    opts: &SolveOptions,
) -> Result<LiftedGait, CliError> {
    let omegas = match target {
        Target::At(w) => vec![w],
        Target::Search(range) => range_frequencies(range),
    };
    let mut red = build_reduced(model, sys, r, basis, &omegas, opts.show_bar)?;
    let mut reduced = solve_optimal(&red.system, target, opts)?;
    if let (Target::Search(_), true) = (target, basis.family().uses_frequencies()) {
        let mut minima: Vec<(f64, f64)> =
            reduced.curve.iter().flat_map(|c| c.local_minima.iter().map(|m| (m.gamma, m.omega))).collect();
        minima.sort_by(|a, b| a.0.total_cmp(&b.0));
        let refined: Vec<f64> = minima.iter().take(REFINE_MINIMA).map(|m| m.1).collect();
        if !refined.is_empty() {
            red = build_reduced(model, sys, r, basis, &refined, opts.show_bar)?;
            reduced = solve_optimal(&red.system, target, opts)?;
        }
    }
    lift_gait(sys, &red, &reduced).map_err(|e| CliError::Failed(e.to_string()))
}

/// `n` log-spaced frequencies over `[lo, hi]` (both ends included).
pub fn log_grid((lo, hi): (f64, f64), n: usize) -> Vec<f64> {
    let steps = n.saturating_sub(1).max(1) as f64;
    (0..n).map(|k| lo * (hi / lo).powf(k as f64 / steps)).collect()
}

/// The enrichment frequencies of a basis for a search over `range`.
fn range_frequencies(range: (f64, f64)) -> Vec<f64> {
    log_grid(range, RANGE_BASIS_POINTS)
}

fn check_frequencies(omegas: &[f64]) -> Result<(), CliError> {
    match omegas.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
        Some(w) => Err(CliError::Usage(format!("--omega must be positive frequencies in rad/s, got {w}"))),
        None => Ok(()),
    }
}

/// The default frequencies: the model's own fixed gait frequency, else 4, 8 and the full
/// model's global optimum over its search range (or 0.2..50 rad/s).
pub fn default_frequencies(
    sys: &GaitSystem,
    gait: &wing_dsl::model::GaitSpec,
    show: bool,
) -> Result<Vec<f64>, CliError> {
    if let Some(w) = gait.omega {
        return Ok(vec![w]);
    }
    let (lo, hi) = gait.search.unwrap_or(DEFAULT_SEARCH);
    let opts = SearchOptions::new(sys, lo, hi);
    let curve = {
        let _step = Step::start(&format!("searching the full model's optimum over [{lo}, {hi}] rad/s"), show);
        search_curve(sys, &opts, None).map_err(|e| CliError::Failed(e.to_string()))?
    };
    let mut omegas = SLOW_OMEGAS.to_vec();
    omegas.extend(curve.optimum_omega);
    Ok(omegas)
}

/// Runs `wingc reduce`.
pub fn run(args: &ReduceArgs, color: bool) -> Result<(), CliError> {
    check_frequencies(&args.omega)?;
    if let Some(dt) = args.state_space.filter(|dt| !(dt.is_finite() && *dt > 0.0)) {
        return Err(CliError::Failed(format!("--state-space needs a positive sample time in seconds, got {dt}")));
    }
    let prep = prepare(&args.model, color)?;
    let r = check_modes(args.modes, &prep.bilinear)?;
    let show = !args.quiet && !args.json && std::io::stderr().is_terminal();
    let sys = GaitSystem::new(&prep.bilinear).map_err(|e| CliError::Failed(e.to_string()))?;
    let omegas = if args.omega.is_empty() {
        default_frequencies(&sys, &prep.loaded.model.gait, show)?
    } else {
        args.omega.clone()
    };
    let red = build_reduced(&prep.bilinear, &sys, r, &args.basis, &omegas, show)?;
    let accuracy = {
        let _step = Step::start("comparing the reduced gaits with the full ones", show);
        accuracy_at(&sys, &red, &omegas).map_err(|e| CliError::Failed(e.to_string()))?
    };
    let report = ReduceReport { model: sys.name.clone(), v_y: sys.v_y, reduction: red.reduction(), accuracy };
    let written = match &args.out {
        Some(dir) => {
            let plant = red.plant(&prep.bilinear, &prep.params);
            let ss = match args.state_space {
                Some(dt) => {
                    Some(state_space(&red, &prep.bilinear, prep.bilinear.parts.v_y, dt).map_err(CliError::Failed)?)
                }
                None => None,
            };
            let files = plant_files(&plant, &prep.bilinear, args.real, ss.as_ref())?;
            write_reduce_dir(dir, &report, &red, &files)?
        }
        None => Vec::new(),
    };
    if args.json {
        println!("{}", wing_report::output::json_string(&report)?.trim_end());
        return Ok(());
    }
    print!("{}", summary_table(&report));
    if let (Some(dir), false) = (&args.out, args.quiet) {
        println!("wrote {} files to {}", written.len(), dir.display());
    }
    Ok(())
}
