//! `wingc gait refine MODEL (--omega W | --search LO..HI) [--from gait.json] ...`: the gait
//! of least effort whose periodic state of the nonlinear equations (6) swims at v_y
//! (docs/refinement.md), and the nonlinear effort curve over frequency.

use super::model_args::{prepare, ModelArgs, Prepared};
use super::CliError;
use clap::Args;
use std::path::PathBuf;
use wing_report::refine_out::{self, SearchRow};
use wing_report::simulation::{check_gait_provenance, read_gait};
use wing_runtime::gait::{
    optimal_gait, search_curve, BranchChoice, Cost, GaitResult, GaitSystem, Method, SearchOptions,
};
use wing_runtime::periodic::PeriodicOptions;
use wing_runtime::refine::{refine, BasisSpec, RefineOptions, Refinement, SqpOptions, StartGait};

/// Arguments of `wingc gait refine`.
#[derive(Debug, Args)]
pub struct RefineArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The frequency, rad/s (default: the --from gait's).
    #[arg(long, conflicts_with = "search")]
    pub omega: Option<f64>,
    /// Refine at the local minima of the bilinear gamma(w) over `LO..HI` (rad/s) and at
    /// grid points between them; report the nonlinear effort curve beside gamma(w).
    #[arg(long, value_name = "LO..HI", value_parser = super::gait::parse_range, conflicts_with = "from")]
    pub search: Option<(f64, f64)>,
    /// Start from this gait.json (of the same model and tunables) instead of Theorem 1.
    #[arg(long, value_name = "gait.json")]
    pub from: Option<PathBuf>,
    /// Highest input harmonic H (1: the first harmonic only); odd orders 3, 5, .. <= H are
    /// added (even ones would make the free body pitch steadily: docs/refinement.md).
    #[arg(long, default_value_t = 1)]
    pub harmonics: usize,
    /// Generalized eigenvectors of the Theorem-1 problem beyond the start input in the first
    /// harmonic (each a complex coefficient).
    #[arg(long, default_value_t = 3, value_name = "K")]
    pub basis: usize,
    /// Eigenvectors of the Theorem-1 problem at h w per odd higher harmonic h = 3, 5, .. <= H.
    #[arg(long, default_value_t = 1, value_name = "M")]
    pub harmonic_basis: usize,
    /// Time steps per period of the periodic states.
    #[arg(long, default_value_t = 200)]
    pub steps_per_period: usize,
    /// The time-stepping rule of the periodic states: `sdirk2` (L-stable, which the
    /// paper-size models need for the speed gradient) or `midpoint` (docs/refinement.md).
    #[arg(long, default_value = "sdirk2", value_name = "sdirk2|midpoint")]
    pub scheme: wing_runtime::simulate::Scheme,
    /// Most SQP iterations.
    #[arg(long, default_value_t = 12)]
    pub max_iterations: usize,
    /// Effort levels (spheres of growing effort) the fastest-gait search tries when scaling
    /// does not reach v_y.
    #[arg(long, default_value_t = 4, value_name = "N")]
    pub effort_levels: usize,
    /// Grid points between consecutive bilinear minima of a --search (at most 1000).
    #[arg(long, default_value_t = 1)]
    pub between: usize,
    /// Write gait.json (with `harmonics` and `refinement`), its arrays and figures, or with
    /// --search the study (search.json, search.csv, the effort-curve figure and a gait
    /// directory per frequency), into this directory.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Print gait.json (search.json with --search) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The fewest time steps per period of the highest harmonic refined.
const STEPS_PER_HARMONIC_PERIOD: usize = 8;

fn options(args: &RefineArgs) -> Result<RefineOptions, CliError> {
    if args.harmonics == 0 || args.max_iterations == 0 || args.effort_levels == 0 {
        return Err(CliError::Usage("--harmonics, --max-iterations and --effort-levels must be at least 1".into()));
    }
    // each point is a whole nonlinear refinement: a thousand between two minima is already
    // days of work, and far larger counts would overflow
    if args.between > MAX_BETWEEN {
        return Err(CliError::Usage(format!("--between may be at most {MAX_BETWEEN}, got {}", args.between)));
    }
    let min_steps = wing_report::simulation::MIN_STEPS_PER_PERIOD;
    if args.steps_per_period < min_steps {
        return Err(CliError::Usage(format!(
            "--steps-per-period must be at least {min_steps}, got {}",
            args.steps_per_period
        )));
    }
    // the highest harmonic needs steps to resolve it (8 a period of it, a loose floor), and a
    // view shows harmonics up to its own limit
    let most = (args.steps_per_period / STEPS_PER_HARMONIC_PERIOD).min(wing_report::view::scene::MAX_VIEW_HARMONIC);
    if args.harmonics > most {
        return Err(CliError::Usage(format!(
            "--harmonics {} is more than {most}: at most --steps-per-period / {STEPS_PER_HARMONIC_PERIOD} \
             ({}) and at most {} (what a view draws)",
            args.harmonics,
            args.steps_per_period / STEPS_PER_HARMONIC_PERIOD,
            wing_report::view::scene::MAX_VIEW_HARMONIC
        )));
    }
    Ok(RefineOptions {
        basis: BasisSpec {
            first_harmonic: args.basis,
            harmonics: args.harmonics,
            per_higher_harmonic: args.harmonic_basis,
        },
        periodic: PeriodicOptions {
            steps_per_period: args.steps_per_period,
            scheme: args.scheme,
            ..PeriodicOptions::for_gradients()
        },
        sqp: SqpOptions { max_iterations: args.max_iterations, ..SqpOptions::default() },
        rings: args.effort_levels,
        ..RefineOptions::default()
    })
}

/// Theorem 1 at `w` with the model's provenance; an error when no gait reaches v_y there.
fn theorem1(sys: &GaitSystem, w: f64, prep: &Prepared) -> Result<GaitResult, CliError> {
    let g = optimal_gait(sys, w, &Cost::effort(), BranchChoice::Both, Method::Auto)
        .map_err(|e| CliError::Failed(e.to_string()))?;
    if g.gamma.is_none() {
        return Err(CliError::Failed(format!(
            "no gait of the bilinear model reaches v_y = {} m/s at w = {w} rad/s (Theorem 1: lambda_max(Y, X) <= 0), \
             so there is nothing to refine; choose another --omega",
            sys.v_y
        )));
    }
    Ok(g.with_provenance(prep.bilinear.model_hash, &prep.params))
}

fn start_of(g: &GaitResult, gamma: Option<f64>) -> StartGait {
    StartGait { omega: g.omega, z: g.z(), theta: g.theta.theta(), branch: g.branch, bilinear_gamma: gamma }
}

/// The start gait: `--from` (checked against the model) or Theorem 1 at `--omega`.
fn start_gait(args: &RefineArgs, sys: &GaitSystem, prep: &Prepared) -> Result<(StartGait, GaitResult), CliError> {
    let Some(path) = &args.from else {
        let w =
            args.omega.ok_or_else(|| CliError::Usage("give --omega W, --from gait.json or --search LO..HI".into()))?;
        let base = theorem1(sys, check_omega(w)?, prep)?;
        return Ok((start_of(&base, base.gamma), base));
    };
    let from = read_gait(path, &prep.bilinear)?;
    check_gait_provenance(
        &from,
        &prep.bilinear,
        &prep.params,
        "solve the gait again for this model, or leave out --from",
    )?;
    if let Some(w) = args.omega.filter(|w| (w - from.omega).abs() > 1e-12 * from.omega) {
        return Err(CliError::Usage(format!(
            "--omega {w} differs from the frequency {} of {}; leave --omega out to refine at the gait's",
            from.omega,
            path.display()
        )));
    }
    if from.harmonics.as_ref().is_some_and(|h| h.len() > 1) {
        return Err(CliError::Failed(format!(
            "{} is a multi-harmonic gait; --from takes a single-harmonic gait (the refinement adds harmonics itself)",
            path.display()
        )));
    }
    let base = theorem1(sys, from.omega, prep)?;
    Ok((start_of(&from, base.gamma), base))
}

fn check_omega(w: f64) -> Result<f64, CliError> {
    if w.is_finite() && w > 0.0 {
        Ok(w)
    } else {
        Err(CliError::Usage(format!("--omega must be a positive frequency in rad/s, got {w}")))
    }
}

/// Runs `wingc gait refine`.
pub fn run(args: &RefineArgs, color: bool) -> Result<(), CliError> {
    let opts = options(args)?;
    let prep = prepare(&args.model, color)?;
    let sys = GaitSystem::new(&prep.bilinear).map_err(|e| CliError::Failed(e.to_string()))?;
    if let Some((lo, hi)) = args.search {
        return run_search(args, &sys, &prep, &opts, (lo, hi));
    }
    let (start, base) = start_gait(args, &sys, &prep)?;
    let r = refine(&prep.bilinear, &sys, &start, &opts).map_err(|e| CliError::Failed(e.to_string()))?;
    let gait = refine_out::refined_gait(&sys, &base, &r)?;
    let written = match &args.out {
        Some(dir) => refine_out::write_refined(dir, &gait, &sys, &prep.params, &r)?,
        None => Vec::new(),
    };
    if args.json {
        let json = wing_report::gait_out::annotated_json(&gait, &refine_out::annotations(&r))?;
        println!("{}", wing_report::output::json_string(&json)?.trim_end());
    } else {
        print!("{}", refine_out::summary(&r));
        if let Some(dir) = &args.out {
            println!("wrote {} files to {}", written.len(), dir.display());
        }
    }
    verdict(&r, args.out.is_some())
}

/// Exit status 1 for a target out of reach or an optimizer that stopped short, saying what
/// was reached.
fn verdict(r: &Refinement, wrote: bool) -> Result<(), CliError> {
    let file = if wrote { "; gait.json records it" } else { "" };
    if !r.reached {
        return Err(CliError::Failed(format!(
            "v_y = {} m/s was not reached at w = {} rad/s on the nonlinear equations: the fastest gait found \
             swims at {:.6} m/s at effort {:.4e} N^2 m^2 (refinement.reached = false{file}); {}",
            r.target_velocity,
            r.omega,
            r.nonlinear_mean_velocity,
            r.effort,
            r.stop.as_deref().unwrap_or("see refinement.fastest_search")
        )));
    }
    if !r.converged {
        return Err(CliError::Failed(format!(
            "the refinement did not converge: it reaches v_y at effort {:.4e} N^2 m^2 (amplitude-only {}) with the \
             KKT residual {} after {} iterations{file}; {}",
            r.effort,
            r.amplitude_only.effort.map_or("-".into(), |e| format!("{e:.4e}")),
            r.kkt.map_or("-".into(), |k| format!("{k:.2e}")),
            r.iterations,
            r.stop.as_deref().unwrap_or("")
        )));
    }
    Ok(())
}

/// The most `--between` points a search refines between two minima.
const MAX_BETWEEN: usize = 1000;

/// The frequencies of a search: the bilinear local minima and `between` log-spaced points
/// between consecutive ones, ascending, each with whether it is a minimum.
fn search_frequencies(minima: &[f64], between: usize) -> Vec<(f64, bool)> {
    let mut m: Vec<f64> = minima.to_vec();
    m.sort_by(f64::total_cmp);
    m.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs());
    let mut out = Vec::new();
    for (i, &w) in m.iter().enumerate() {
        out.push((w, true));
        if let Some(&next) = m.get(i + 1) {
            for k in 1..=between {
                let t = k as f64 / (between + 1) as f64;
                out.push((w * (next / w).powf(t), false));
            }
        }
    }
    out
}

fn run_search(
    args: &RefineArgs,
    sys: &GaitSystem,
    prep: &Prepared,
    opts: &RefineOptions,
    (lo, hi): (f64, f64),
) -> Result<(), CliError> {
    let curve =
        search_curve(sys, &SearchOptions::new(sys, lo, hi), None).map_err(|e| CliError::Failed(e.to_string()))?;
    let minima: Vec<f64> = curve.local_minima.iter().map(|m| m.omega).collect();
    if minima.is_empty() {
        return Err(CliError::Failed(format!("gamma(w) has no feasible local minimum in {lo}..{hi} rad/s")));
    }
    let mut rows = Vec::new();
    let mut names = std::collections::HashSet::new();
    for (w, is_min) in search_frequencies(&minima, args.between) {
        // four decimals name a frequency's directory, more where two would share a name
        let short = format!("w_{w:.4}");
        let name = if names.contains(&short) { format!("w_{w}") } else { short };
        names.insert(name.clone());
        rows.push(search_row(args, sys, prep, opts, (w, &name), is_min)?);
        if !args.json {
            eprintln!("refined at w = {w:.4} rad/s");
        }
    }
    let gw: Vec<f64> = curve.points.iter().map(|p| p.omega).collect();
    let gg: Vec<f64> = curve.points.iter().map(|p| p.best().unwrap_or(f64::NAN)).collect();
    if let Some(dir) = &args.out {
        refine_out::write_search(dir, &rows, (&gw, &gg))?;
    }
    if args.json {
        let doc = serde_json::json!({"rows": rows, "verdict": refine_out::search_verdict(&rows)});
        println!("{}", wing_report::output::json_string(&doc)?.trim_end());
    } else {
        print!("{}", refine_out::search_summary(&rows));
    }
    if rows.iter().all(|r| r.nonlinear_effort.is_none()) {
        return Err(CliError::Failed(
            "no frequency of the search was refined to a gait that reaches the target speed (the rows above \
             say why)"
                .into(),
        ));
    }
    Ok(())
}

/// One frequency of a search: Theorem 1, the refinement, its gait directory under
/// `--out/w_<W>`; a failed refinement is a row with its error, not the end of the study.
fn search_row(
    args: &RefineArgs,
    sys: &GaitSystem,
    prep: &Prepared,
    opts: &RefineOptions,
    (w, name): (f64, &str),
    bilinear_minimum: bool,
) -> Result<SearchRow, CliError> {
    let base = match theorem1(sys, w, prep) {
        Ok(b) => b,
        Err(CliError::Failed(why)) => {
            let row = SearchRow {
                omega: w,
                bilinear_minimum,
                gamma: None,
                refinement: None,
                nonlinear_effort: None,
                error: Some(why),
            };
            return Ok(row);
        }
        Err(e) => return Err(e),
    };
    let mut row = SearchRow {
        omega: w,
        bilinear_minimum,
        gamma: base.gamma,
        refinement: None,
        nonlinear_effort: None,
        error: None,
    };
    match refine(&prep.bilinear, sys, &start_of(&base, base.gamma), opts) {
        Ok(r) => {
            if let Some(dir) = &args.out {
                let gait = refine_out::refined_gait(sys, &base, &r)?;
                refine_out::write_refined(&dir.join(name), &gait, sys, &prep.params, &r)?;
            }
            row.nonlinear_effort = r.reached.then_some(r.effort);
            row.refinement = Some(refine_out::refinement_json(&r));
        }
        Err(e) => row.error = Some(e.to_string()),
    }
    Ok(row)
}
