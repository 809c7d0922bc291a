//! Subcommands of `wingc`, one module each; [`run`] dispatches.

mod calibrate;
mod check;
mod compile;
mod converge;
mod error;
mod export;
mod fmt;
mod fmu;
mod gait;
mod load;
mod lsp;
mod model_args;
mod modes;
mod place;
mod progress;
mod reduce;
mod refine;
mod reproduce;
mod schedule;
mod simulate;
mod sweep;
mod view;
mod watch;

pub use error::CliError;

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// Compile flapping-wing rectifier models (.wing) and find their optimal gaits.
///
/// MODEL is a path to a .wing file or the name of a model compiled into wingc
/// (high_aspect_single, low_aspect_single, high_aspect_pair, low_aspect_pair, triangular).
#[derive(Debug, Parser)]
#[command(name = "wingc", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// Never colour the diagnostics.
    #[arg(long, global = true)]
    pub no_color: bool,
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Check a model and print a summary (masses, joints, coordinates, parameters).
    Check {
        /// The .wing file or compiled-in model name.
        model: String,
        /// Print the summary, or the diagnostics, as JSON on stdout (docs/language.md).
        #[arg(long)]
        json: bool,
    },
    /// Write the bilinear model's matrices as .npy and model.json for Python/MATLAB.
    Export {
        /// The .wing file or compiled-in model name.
        model: String,
        /// Output directory.
        #[arg(long, short)]
        out: PathBuf,
    },
    /// Undamped natural frequencies from (K - w^2 J0) x = 0.
    Modes {
        /// The .wing file or compiled-in model name.
        model: String,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
        /// How many elastic modes to list in the table.
        #[arg(long, default_value_t = 12)]
        count: usize,
    },
    /// Emit the model as a Rust module and/or a header-only C99 file.
    Compile(compile::CompileArgs),
    /// Calibrate a tunable stiffness so the lowest elastic mode sits at a frequency
    /// (docs/model.md#paper-targets-and-calibration).
    Calibrate {
        /// The .wing file or compiled-in model name.
        model: String,
        /// The tunable parameter every joint stiffness is proportional to.
        #[arg(long, default_value = "k")]
        param: String,
        /// Target frequency of the lowest elastic mode, rad/s.
        #[arg(long, default_value_t = 4.0)]
        omega: f64,
    },
    /// Mesh convergence: the model at spacings d_0 / 2^k with observed orders and
    /// Richardson estimates (docs/convergence.md).
    Converge(converge::ConvergeArgs),
    /// Gaits: the basic gait (8) and the optimal gait of Theorem 1 (docs/solver.md).
    #[command(subcommand)]
    Gait(gait::GaitCommand),
    /// A reduced-order model on R basis vectors and its accuracy against the full model
    /// (docs/reduction.md).
    Reduce(reduce::ReduceArgs),
    /// Which joints to actuate: the cheapest optimal gait with M = 1..count actuators among
    /// candidate joints, beside the fully actuated bound (docs/placement.md).
    Place(place::PlaceArgs),
    /// Simulate a gait with the reduced (10), bilinear (7) or nonlinear (6) equations.
    Simulate(simulate::SimulateArgs),
    /// The reduced plant as an FMU (FMI 3.0 or 2.0) for Simulink, OpenModelica, FMPy
    /// (docs/fmi.md).
    Fmu(fmu::FmuArgs),
    /// A design sweep: every point of a TOML sweep file, in parallel, resuming finished
    /// points; a table (CSV, NPY) and heat maps at the end (docs/sweeps.md).
    Sweep {
        /// The sweep file (TOML).
        file: PathBuf,
        /// Output directory (reused: finished points are kept).
        #[arg(long, short)]
        out: PathBuf,
        /// Worker threads (0: one per core).
        #[arg(long, short, default_value_t = 0)]
        jobs: usize,
        /// No progress bar and no summary line.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Format .wing files in the canonical layout, in place (docs/editor.md).
    Fmt {
        /// The .wing files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Only report files whose layout differs (exit status 1); change nothing.
        #[arg(long)]
        check: bool,
    },
    /// The language server of .wing files, over stdio, for editors (docs/editor.md).
    Lsp,
    /// Re-check a model on every save (debounced), or rerun a wingc subcommand; keeps
    /// watching after errors (docs/editor.md).
    Watch {
        /// The .wing file.
        model: PathBuf,
        /// A wingc subcommand to rerun instead of `check`, e.g. `-- gait optimal MODEL`.
        #[arg(last = true)]
        command: Vec<String>,
    },
    /// The model in 3D, animated over a period of a gait or a natural mode: view.glb (glTF 2.0)
    /// and view.html, a player that works offline (docs/view.md).
    View(view::ViewArgs),
    /// The paper's study from the compiled-in models: figures, results.json, report.md/html.
    Reproduce {
        /// Output directory.
        #[arg(long, short, default_value = "out/paper")]
        out: PathBuf,
        /// Add the mesh convergence of the triangular model (400 to 25,600 masses) and the
        /// nonlinear refinement of three of its gaits: about 7 minutes in all
        /// (docs/reproduce.md).
        #[arg(long)]
        deep: bool,
    },
}

/// Runs one parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    let color = !cli.no_color && std::io::IsTerminal::is_terminal(&std::io::stderr());
    match cli.command {
        Command::Check { model, json } => check::run(&model, json, color),
        Command::Export { model, out } => export::run(&model, &out, color),
        Command::Modes { model, json, count } => modes::run(&model, json, count, color),
        Command::Compile(args) => compile::run(&args, color),
        Command::Calibrate { model, param, omega } => calibrate::run(&model, &param, omega, color),
        Command::Converge(args) => converge::run(&args, color),
        Command::Gait(cmd) => gait::run(cmd, color),
        Command::Reduce(args) => reduce::run(&args, color),
        Command::Place(args) => place::run(&args, color),
        Command::Simulate(args) => simulate::run(&args, color),
        Command::Fmu(args) => fmu::run(&args, color),
        Command::Reproduce { out, deep } => reproduce::run(&out, deep),
        Command::Sweep { file, out, jobs, quiet } => sweep::run(&file, &out, jobs, quiet),
        Command::Fmt { files, check } => fmt::run(&files, check, color),
        Command::Lsp => lsp::run(),
        Command::View(args) => view::run(&args, color),
        Command::Watch { model, command } => watch::run(&model, &command, color),
    }
}
