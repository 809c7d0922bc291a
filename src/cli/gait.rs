//! `wingc gait basic|optimal MODEL`: the basic gait (8) and the optimal gait of Theorem 1
//! (MODEL.md section 6), as a table, JSON, and a result directory (docs/gait-json.md).

use super::load::{load, Loaded};
use super::CliError;
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use wing_report::output::{format_f64, OutputDir, Table};
use wing_runtime::gait::{
    basic_gait, basic_result, optimal_gait, optimal_search, BranchChoice, Cost, GaitResult, GaitSystem, Method,
    SearchOptions,
};
use wing_runtime::BilinearModel;

/// The two gait computations.
#[derive(Debug, Subcommand)]
pub enum GaitCommand {
    /// The basic gait (8): the shape of largest thrust-to-curvature ratio, scaled to swim at v_y.
    Basic(BasicArgs),
    /// The optimal gait of Theorem 1 at one frequency, or the global optimum over a range.
    Optimal(OptimalArgs),
}

/// The model and its tunable overrides, shared by the gait and simulate commands.
#[derive(Debug, Args)]
pub struct ModelArgs {
    /// The .wing file or compiled-in model name.
    pub model: String,
    /// Override a tunable parameter, e.g. `--set k=5.69e-3` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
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
    /// Write gait.json, CSV and NPY files into this directory.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Print the result as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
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
    #[arg(long)]
    pub cost: Option<String>,
    /// Inputs to optimize over: sym, anti, both (mirror-symmetric models) or full.
    #[arg(long, default_value = "both")]
    pub branch: String,
    /// Number of log-spaced grid points of a search.
    #[arg(long, default_value_t = 96)]
    pub grid: usize,
    /// Write gait.json, CSV, NPY files and gait_table.h into this directory.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Print the result as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// A loaded model evaluated at its parameters (defaults with the `--set` overrides).
pub struct Prepared {
    /// The source, checked model and symbolic model.
    pub loaded: Loaded,
    /// The numeric bilinear model (7).
    pub bilinear: BilinearModel,
    /// Every tunable with the value used, declaration order.
    pub params: Vec<(String, f64)>,
}

/// Loads `args.model` and evaluates it with the overrides of `args.set`.
pub fn prepare(args: &ModelArgs, color: bool) -> Result<Prepared, CliError> {
    let loaded = load(&args.model, color)?;
    let sym = &loaded.symbolic;
    let mut values = sym.default_params();
    for item in &args.set {
        let Some((name, value)) = item.split_once('=') else {
            return Err(CliError::Usage(format!("--set expects NAME=VALUE, got `{item}`")));
        };
        let (name, value) = (name.trim(), value.trim());
        let v: f64 = value
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| CliError::Usage(format!("--set {name}: `{value}` is not a finite number")))?;
        let Some(i) = sym.tunables.iter().position(|t| t.name == name) else {
            let names: Vec<&str> = sym.tunables.iter().map(|t| t.name.as_str()).collect();
            return Err(CliError::Failed(format!(
                "`{name}` is not a tunable parameter of {} (tunables: {})",
                loaded.model.name,
                if names.is_empty() { "none".to_string() } else { names.join(", ") }
            )));
        };
        values[i] = v;
    }
    let bilinear = sym.evaluate(&values).map_err(|e| CliError::Failed(e.to_string()))?;
    let params = sym.tunables.iter().map(|t| t.name.clone()).zip(values).collect();
    Ok(Prepared { loaded, bilinear, params })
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
pub fn parse_cost(s: &str) -> Result<Cost, CliError> {
    let mut c = Cost { effort: 0.0, curvature: 0.0, power: 0.0 };
    let bad = |why: String| CliError::Usage(format!("bad --cost `{s}`: {why}"));
    for term in s.split(['+', ',']).map(str::trim).filter(|t| !t.is_empty()) {
        let (name, weight) = if let Some((a, b)) = term.split_once('*').or_else(|| term.split_once('=')) {
            let (a, b) = (a.trim(), b.trim());
            // either side may hold the weight
            match (a.parse::<f64>(), b.parse::<f64>()) {
                (Ok(w), Err(_)) => (b, w),
                (Err(_), Ok(w)) => (a, w),
                _ => return Err(bad(format!("`{term}` is not a weight times a criterion"))),
            }
        } else {
            (term, 1.0)
        };
        match name {
            "effort" => c.effort += weight,
            "curvature" => c.curvature += weight,
            "power" => c.power += weight,
            other => {
                return Err(bad(format!("unknown criterion `{other}` (expected effort, curvature or power)")));
            }
        }
    }
    c.validate().map_err(bad)?;
    Ok(c)
}

fn gait_err(e: wing_runtime::gait::GaitError) -> CliError {
    CliError::Failed(e.to_string())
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
    }
}

fn run_basic(args: &BasicArgs, color: bool) -> Result<(), CliError> {
    let omega = args.omega.map(check_omega).transpose()?;
    let prep = prepare(&args.model, color)?;
    let omega = omega.or(prep.loaded.model.gait.omega);
    let sys = GaitSystem::new(&prep.bilinear).map_err(gait_err)?;
    let basic = basic_gait(&sys).map_err(gait_err)?;
    if let Some(w) = omega {
        if basic.scale_at(&sys, w).is_none() {
            return Err(CliError::Failed(format!(
                "no amplitude of the basic gait of {} reaches v_y = {} m/s at w = {w} rad/s: \
                 th_o^H (S(w) - v_y Q_y) th_o <= 0 at and below w = {:.6} rad/s",
                sys.name,
                format_f64(sys.v_y),
                basic.min_omega
            )));
        }
    }
    let result = basic_result(&sys, &basic, omega);
    finish(&result, &sys, args.out.as_deref(), args.json, &prep)
}

/// The cost criterion of a command: `--cost`, else the model's gait block, else effort.
pub fn cost_of(flag: Option<&str>, loaded: &Loaded) -> Result<Cost, CliError> {
    if let Some(s) = flag {
        return parse_cost(s);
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

fn run_optimal(args: &OptimalArgs, color: bool) -> Result<(), CliError> {
    let omega = args.omega.map(check_omega).transpose()?;
    let choice: BranchChoice = args.branch.parse().map_err(CliError::Usage)?;
    if args.grid < 3 {
        return Err(CliError::Usage(format!("--grid needs at least 3 points, got {}", args.grid)));
    }
    let flag_cost = args.cost.as_deref().map(parse_cost).transpose()?;
    let prep = prepare(&args.model, color)?;
    let cost = match flag_cost {
        Some(c) => c,
        None => cost_of(None, &prep.loaded)?,
    };
    let gait = &prep.loaded.model.gait;
    // flags first, then the gait block (a fixed frequency before a range)
    let target = match (omega, args.search) {
        (Some(w), _) => Target::At(w),
        (None, Some(r)) => Target::Search(r),
        (None, None) => match (gait.omega, gait.search) {
            (Some(w), _) => Target::At(check_omega(w)?),
            (None, Some((lo, hi))) => Target::Search(parse_range(&format!("{lo}..{hi}")).map_err(CliError::Failed)?),
            (None, None) => {
                return Err(CliError::Usage(format!(
                    "give --omega W or --search LO..HI ({} has no frequency in a gait block)",
                    prep.loaded.model.name
                )))
            }
        },
    };
    let sys = GaitSystem::new(&prep.bilinear).map_err(gait_err)?;
    let show_bar = !args.quiet && !args.json && std::io::stdout().is_terminal();
    let result = solve_optimal(&sys, target, &cost, choice, args.grid, show_bar)?;
    finish(&result, &sys, args.out.as_deref(), args.json, &prep)
}

/// Where to solve Theorem 1.
#[derive(Clone, Copy, Debug)]
pub enum Target {
    /// One frequency, rad/s.
    At(f64),
    /// The global optimum over `[lo, hi]`.
    Search((f64, f64)),
}

/// Solves Theorem 1 at `target`; a progress bar on stderr for searches when `show_bar`.
/// No feasible gait (nothing reaches v_y) is an error naming the frequency or range.
pub fn solve_optimal(
    sys: &GaitSystem,
    target: Target,
    cost: &Cost,
    choice: BranchChoice,
    grid: usize,
    show_bar: bool,
) -> Result<GaitResult, CliError> {
    let result = match target {
        Target::At(w) => optimal_gait(sys, w, cost, choice, Method::Auto).map_err(gait_err)?,
        Target::Search((lo, hi)) => {
            let mut opts = SearchOptions::new(sys, lo, hi);
            opts.grid = grid;
            opts.cost = *cost;
            opts.branches = choice.branches(sys).map_err(gait_err)?;
            let target = if show_bar { ProgressDrawTarget::stderr() } else { ProgressDrawTarget::hidden() };
            let bar = ProgressBar::with_draw_target(Some(grid as u64), target);
            if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} frequencies ({elapsed})") {
                bar.set_style(style.progress_chars("=> "));
            }
            bar.set_message(format!("gamma(w) on [{lo}, {hi}] rad/s"));
            let tick = |_done: usize, _total: usize| bar.inc(1);
            let r = optimal_search(sys, &opts, Some(&tick));
            bar.finish_and_clear();
            r.map_err(gait_err)?
        }
    };
    if result.gamma.is_none() {
        let where_ = match target {
            Target::At(w) => format!("at w = {w} rad/s"),
            Target::Search((lo, hi)) => format!("at any frequency of [{lo}, {hi}] rad/s"),
        };
        return Err(CliError::Failed(format!(
            "infeasible: no gait of {} reaches v_y = {} m/s {where_} (lambda_max(Y, X) <= 0 for the {} inputs)",
            sys.name,
            format_f64(sys.v_y),
            result.branch
        )));
    }
    Ok(result)
}

fn finish(
    result: &GaitResult,
    sys: &GaitSystem,
    out: Option<&Path>,
    json: bool,
    prep: &Prepared,
) -> Result<(), CliError> {
    let written = match out {
        Some(dir) => write_outputs(dir, result, sys, &prep.params)?,
        None => Vec::new(),
    };
    if json {
        println!("{}", wing_report::output::json_string(result)?.trim_end());
    } else {
        print!("{}", table(result, sys, &prep.params));
        if let Some(dir) = out {
            println!("wrote {} files to {}", written.len(), dir.display());
        }
    }
    Ok(())
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.6e}")).unwrap_or_else(|| "infeasible".into())
}

/// The human-readable summary of a gait printed by default.
pub fn table(r: &GaitResult, sys: &GaitSystem, params: &[(String, f64)]) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let g = &sys.geometry;
    let params: Vec<String> = params.iter().map(|(n, v)| format!("{n} = {}", format_f64(*v))).collect();
    if r.kind == "basic" {
        let _ = writeln!(s, "basic gait (8) of {} ({})", r.model, params.join(", "));
    } else {
        let _ = writeln!(
            s,
            "optimal gait (Theorem 1) of {}, cost {}, inputs {} ({})",
            r.model,
            r.cost_criterion.as_deref().unwrap_or("-"),
            r.branch,
            params.join(", ")
        );
    }
    let row = |s: &mut String, k: &str, v: String| {
        let _ = writeln!(s, "  {k:<22} {v}");
    };
    if r.omega > 0.0 {
        row(&mut s, "w", format!("{} rad/s (period {:.6} s)", format_f64(r.omega), r.period));
    } else {
        row(&mut s, "w", "- (unit shape, no frequency given)".into());
    }
    row(&mut s, "v_y", format!("{} m/s", format_f64(r.v_y)));
    if let Some(gamma) = r.gamma {
        row(&mut s, "gamma", format!("{gamma:.6e}  (mean cost to swim at v_y)"));
    }
    if let Some(b) = &r.basic {
        row(&mut s, "lambda_o", format!("{:.6e}  (thrust/curvature ratio = w lambda_o)", b.lambda_o));
        row(&mut s, "min frequency", format!("{:.6} rad/s  (no amplitude reaches v_y at or below)", b.min_omega));
        match b.scale {
            Some(sc) => row(&mut s, "scale s", format!("{sc:.6e} m  (largest |z_i|)")),
            None => row(&mut s, "scale s", "- (unit shape)".into()),
        }
        if let Some(v) = b.speed {
            row(&mut s, "speed check", format!("{} m/s from the averaged equation (10)", format_f64(v)));
        }
        row(&mut s, "eigen-residual", format!("{:.3e}", b.eigen_residual));
    }
    if let Some(bv) = &r.branches {
        row(
            &mut s,
            "branches at w",
            format!(
                "sym {}   anti {}   full {}   (optimal: {})",
                fmt_opt(bv.gamma_sym),
                fmt_opt(bv.gamma_anti),
                fmt_opt(bv.gamma_full),
                bv.optimal.map(|b| b.to_string()).unwrap_or_else(|| "-".into())
            ),
        );
    }
    let t = &r.theta;
    if let (Some(a), Some(b)) = (t.symmetric_fraction, t.antisymmetric_fraction) {
        row(&mut s, "sym / anti fraction", format!("{a:.6} / {b:.6}  (of sum |z_i|^2)"));
    }
    if t.roll.is_some() || t.pitch.is_some() {
        row(
            &mut s,
            "body amplitudes",
            format!(
                "roll {:.6e} rad   pitch {:.6e} rad   yaw {:.6e} rad",
                t.roll.unwrap_or(0.0),
                t.pitch.unwrap_or(0.0),
                t.yaw.unwrap_or(0.0)
            ),
        );
    }
    let zmax = t.masses.iter().map(|m| m.value.amplitude).fold(0.0, f64::max);
    row(&mut s, "largest |z_i|", format!("{zmax:.6e} m"));
    let waves: Vec<String> = t
        .wave_counts
        .iter()
        .map(|w| {
            let name = g.wings.get(w.wing).map(|x| x.name.as_str()).unwrap_or("?");
            format!("{name} {} {:+.3}", w.station, w.waves)
        })
        .collect();
    if !waves.is_empty() {
        row(&mut s, "chordwise waves", format!("{}  (+: head to tail)", waves.join(", ")));
    }
    if let Some(c) = &r.checks {
        row(&mut s, "check z^H Y z", format!("{:.12}  (1)", c.z_y_z));
        if let Some(gamma) = r.gamma {
            row(
                &mut s,
                "check cost",
                format!(
                    "z^H X z = {:.6e} (rel. err {:.1e}); mean u^T u = {:.6e}",
                    c.cost,
                    rel(c.cost, gamma),
                    c.mean_u_u
                ),
            );
        }
        row(&mut s, "check eigen-residual", format!("{:.3e}", c.eigen_residual));
        row(&mut s, "check speed", format!("{} m/s (rel. err {:.1e})", format_f64(c.speed), rel(c.speed, r.v_y)));
    }
    if let Some(curve) = &r.curve {
        let feasible = curve.points.iter().filter(|p| p.best().is_some()).count();
        row(
            &mut s,
            "search",
            format!(
                "[{}, {}] rad/s, {} grid points ({feasible} feasible), {} evaluations",
                format_f64(curve.lo),
                format_f64(curve.hi),
                curve.points.len(),
                curve.evaluations
            ),
        );
        for m in curve.local_minima.iter().take(6) {
            row(
                &mut s,
                "  local minimum",
                format!(
                    "{} w = {:.6} rad/s gamma = {:.6e}{}",
                    m.branch,
                    m.omega,
                    m.gamma,
                    if m.at_boundary { " (range end)" } else { "" }
                ),
            );
        }
        if !curve.crossings.is_empty() {
            let c: Vec<String> = curve.crossings.iter().map(|w| format!("{w:.6}")).collect();
            row(&mut s, "  branch crossings", format!("w = {} rad/s", c.join(", ")));
        }
    }
    s
}

fn rel(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        a.abs()
    } else {
        ((a - b) / b).abs()
    }
}

/// Writes DIR/gait.json and its arrays (docs/gait-json.md): theta.csv/.npy, angles.csv,
/// inputs.csv/.npy and gait_table.h (optimal gaits), curve.csv/.npy (searches),
/// snapshots.npy. Returns the files written.
pub fn write_outputs(
    dir: &Path,
    r: &GaitResult,
    sys: &GaitSystem,
    params: &[(String, f64)],
) -> Result<Vec<PathBuf>, CliError> {
    let mut out = OutputDir::create(dir)?;
    out.write_json("gait.json", r)?;
    let t = &r.theta;
    let n = t.masses.len();
    let col =
        |f: &dyn Fn(&wing_runtime::gait::result::MassEntry) -> f64| -> Vec<f64> { t.masses.iter().map(f).collect() };
    let theta = Table::new()
        .column("index", col(&|m| m.index as f64))
        .column("wing", col(&|m| m.wing as f64))
        .column("row", col(&|m| m.row as f64))
        .column("span_index", col(&|m| m.span_index as f64))
        .column("x", col(&|m| m.position[0]))
        .column("y", col(&|m| m.position[1]))
        .column("z", col(&|m| m.position[2]))
        .column("amplitude", col(&|m| m.value.amplitude))
        .column("phase", col(&|m| m.value.phase))
        .column("re", col(&|m| m.value.re))
        .column("im", col(&|m| m.value.im));
    out.write_csv("theta.csv", &theta)?;
    // one row per mass: index, wing, row, span_index, x, y, z, amplitude, phase, re, im
    let cols = theta.columns();
    let mut flat = Vec::with_capacity(n * cols.len());
    for i in 0..n {
        flat.extend(cols.iter().map(|c| c.1[i]));
    }
    out.write_npy("theta.npy", &[n, cols.len()], &flat)?;
    out.write_npy("theta_amplitude.npy", &[r.theta_amplitudes().len()], &r.theta_amplitudes())?;
    out.write_npy("theta_phase.npy", &[r.theta_phases().len()], &r.theta_phases())?;
    let mut angles = String::from("name,amplitude,phase,re,im\n");
    for a in &t.angles {
        let v = &a.value;
        angles.push_str(&format!(
            "{},{},{},{},{}\n",
            a.name,
            format_f64(v.amplitude),
            format_f64(v.phase),
            format_f64(v.re),
            format_f64(v.im)
        ));
    }
    if !t.angles.is_empty() {
        out.write_text("angles.csv", &angles)?;
    }
    if !t.snapshots.is_empty() {
        let len = t.snapshots[0].theta.len();
        let flat: Vec<f64> = t.snapshots.iter().flat_map(|s| s.theta.iter().copied()).collect();
        out.write_npy("snapshots.npy", &[t.snapshots.len(), len], &flat)?;
    }
    if !r.inputs.is_empty() {
        let inputs = &r.inputs;
        let c =
            |f: &dyn Fn(&wing_runtime::gait::result::InputEntry) -> f64| -> Vec<f64> { inputs.iter().map(f).collect() };
        let table = Table::new()
            .column("index", c(&|e| e.index as f64))
            .column("joint", c(&|e| e.joint as f64))
            .column("mass", c(&|e| e.mass as f64))
            .column("wing", c(&|e| e.wing as f64))
            .column("amplitude", c(&|e| e.value.amplitude))
            .column("phase", c(&|e| e.value.phase))
            .column("re", c(&|e| e.value.re))
            .column("im", c(&|e| e.value.im));
        out.write_csv("inputs.csv", &table)?;
        let cols = table.columns();
        let m = inputs.len();
        let mut flat = Vec::with_capacity(m * cols.len());
        for i in 0..m {
            flat.extend(cols.iter().map(|c| c.1[i]));
        }
        out.write_npy("inputs.npy", &[m, cols.len()], &flat)?;
        out.write_npy("z_amplitude.npy", &[m], &r.input_amplitudes())?;
        out.write_npy("z_phase.npy", &[m], &r.input_phases())?;
        out.write_text("gait_table.h", &gait_table_header(r, sys, params))?;
    }
    if let Some(curve) = &r.curve {
        let nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
        let table = Table::new()
            .column("omega", curve.points.iter().map(|p| p.omega).collect::<Vec<_>>())
            .column("gamma", curve.points.iter().map(|p| nan(p.gamma)).collect::<Vec<_>>())
            .column("gamma_sym", curve.points.iter().map(|p| nan(p.gamma_sym)).collect::<Vec<_>>())
            .column("gamma_anti", curve.points.iter().map(|p| nan(p.gamma_anti)).collect::<Vec<_>>());
        out.write_csv("curve.csv", &table)?;
        let flat: Vec<f64> =
            curve.points.iter().flat_map(|p| [p.omega, nan(p.gamma), nan(p.gamma_sym), nan(p.gamma_anti)]).collect();
        out.write_npy("curve.npy", &[curve.points.len(), 4], &flat)?;
    }
    Ok(out.files().to_vec())
}

/// `gait_table.h`: the gait as a C99 table for examples/c-controller, one entry per actuator
/// in input order: `u_j(t) = gait_amplitude[j] cos(GAIT_OMEGA t + 2 pi gait_phase[j])`.
pub fn gait_table_header(r: &GaitResult, sys: &GaitSystem, params: &[(String, f64)]) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let params: Vec<String> = params.iter().map(|(n, v)| format!("{n}={}", format_f64(*v))).collect();
    let _ = writeln!(
        s,
        "/* Gait table of model `{}` written by wingc {}. Do not edit. */",
        r.model,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        s,
        "/* {} gait, cost {}, inputs {}, v_y = {} m/s, parameters {}. */",
        r.kind,
        r.cost_criterion.as_deref().unwrap_or("-"),
        r.branch,
        format_f64(r.v_y),
        params.join(" ")
    );
    let _ = writeln!(s, "/* u_j(t) = gait_amplitude[j] * cos(GAIT_OMEGA * t + 2 pi gait_phase[j]), N m; j in the");
    let _ = writeln!(s, "   order of the model's actuated joints (docs/gait-json.md). */");
    let _ = writeln!(s, "#ifndef GAIT_TABLE_H\n#define GAIT_TABLE_H\n");
    // model names are identifiers, safe inside a C string literal
    let _ = writeln!(s, "#define GAIT_MODEL \"{}\"", r.model.replace(['"', '\\'], "_"));
    let _ = writeln!(s, "#define GAIT_OMEGA {:?} /* rad/s */", r.omega);
    let _ = writeln!(s, "#define GAIT_N {} /* actuators (model: {}) */", r.inputs.len(), sys.n_inputs);
    let _ = writeln!(s, "#define GAIT_V_Y {:?} /* target forward speed, m/s */", r.v_y);
    if let Some(gamma) = r.gamma {
        let _ = writeln!(s, "#define GAIT_GAMMA {gamma:?} /* mean cost of the gait */");
    }
    let _ = writeln!(s);
    for (name, vals, unit) in
        [("gait_amplitude", r.input_amplitudes(), "N m"), ("gait_phase", r.input_phases(), "units of 2 pi, in [0, 1)")]
    {
        let _ = writeln!(s, "/* {unit} */\nstatic const double {name}[GAIT_N] = {{");
        for chunk in vals.chunks(4) {
            let items: Vec<String> = chunk.iter().map(|v| format!("{v:.17e}")).collect();
            let _ = writeln!(s, "    {},", items.join(", "));
        }
        let _ = writeln!(s, "}};\n");
    }
    let _ = writeln!(s, "#endif /* GAIT_TABLE_H */");
    s
}
