//! `wingc converge MODEL --levels L [--scaling paper|continuum] [--omega W ...] [--search LO..HI |
//! --no-search] [--spacing-param d] [--out DIR] [--json]`: the model at spacings
//! `d_0 / 2^k`, `k = 0..L-1`, with observed orders and Richardson estimates
//! (docs/convergence.md).

use super::gait::parse_range;
use super::model_args::{prepare, ModelArgs};
use super::CliError;
use clap::Args;
use std::path::PathBuf;
use wing_report::converge::{converge, table, write, ConvergeOptions, Scaling};

/// Frequencies of the fixed-frequency `gamma` when neither `--omega` nor the gait block gives one.
const DEFAULT_OMEGAS: [f64; 2] = [4.0, 8.0];

/// Arguments of `wingc converge`.
#[derive(Debug, Args)]
pub struct ConvergeArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Number of levels L: spacings d_0, d_0/2, ..., d_0/2^(L-1) (3 or more give observed orders).
    #[arg(long)]
    pub levels: usize,
    /// How the coefficients follow the spacing: `paper` (as the model file defines them) or
    /// `continuum` (each wing's root stiffness and c_t carried from the coarsest level as a
    /// spring per length and a drag per area).
    #[arg(long, default_value = "paper")]
    pub scaling: String,
    /// A frequency of the fixed-frequency gamma, rad/s (repeatable; default: the gait
    /// block's frequency, else 4 and 8).
    #[arg(long)]
    pub omega: Vec<f64>,
    /// The range of the optimum search, `LO..HI` rad/s (default: the gait block's `search`).
    #[arg(long, value_name = "LO..HI")]
    pub search: Option<String>,
    /// Skip the optimum search (the most expensive part of a level).
    #[arg(long, conflicts_with = "search")]
    pub no_search: bool,
    /// The parameter every wing's `spacing` is set from.
    #[arg(long, default_value = "d")]
    pub spacing_param: String,
    /// Write converge.json, convergence.csv and the figures into this directory.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Print converge.json instead of the table.
    #[arg(long)]
    pub json: bool,
    /// No progress lines.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `wingc converge`.
pub fn run(args: &ConvergeArgs, color: bool) -> Result<(), CliError> {
    let scaling = match args.scaling.as_str() {
        "paper" => Scaling::Paper,
        "continuum" => Scaling::Continuum,
        other => return Err(CliError::Usage(format!("unknown scaling `{other}` (expected paper or continuum)"))),
    };
    let prepared = prepare(&args.model, color)?;
    let gait = &prepared.loaded.model.gait;
    let omegas = if !args.omega.is_empty() {
        args.omega.clone()
    } else if let Some(w) = gait.omega {
        vec![w]
    } else {
        DEFAULT_OMEGAS.to_vec()
    };
    let search = if args.no_search {
        None
    } else if let Some(s) = &args.search {
        Some(parse_range(s).map_err(|e| CliError::Usage(format!("--search: {e}")))?)
    } else {
        gait.search
    };
    // only the tunables given with --set: the others keep the defaults each level's model
    // file defines (a default may depend on the spacing)
    let tunables: Vec<(String, f64)> = prepared
        .params
        .iter()
        .filter(|(name, _)| {
            args.model.set.iter().any(|item| item.split_once('=').is_some_and(|(n, _)| n.trim() == name))
        })
        .cloned()
        .collect();
    let opts = ConvergeOptions {
        levels: args.levels,
        spacing_param: args.spacing_param.clone(),
        omegas,
        search,
        tunables,
        scaling,
    };
    let quiet = args.quiet || args.json;
    let progress = |k: usize, d: f64, masses: usize| {
        if !quiet {
            eprintln!("level {k}: d = {d:e} m, {masses} masses");
        }
    };
    let loaded = &prepared.loaded;
    let study = converge(&loaded.file_name, &loaded.text, &opts, &progress)?;
    if let Some(dir) = &args.out {
        let files = write(dir, &study)?;
        if !quiet {
            eprintln!("wrote {} files to {}", files.len(), dir.display());
        }
    }
    if args.json {
        println!("{}", wing_report::output::json_string(&study)?);
    } else {
        print!("{}", table(&study));
    }
    Ok(())
}
