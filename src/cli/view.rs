//! `wingc view MODEL [--gait gait.json | --mode N] --out DIR`: the model in 3D as a glTF
//! binary and a self-contained HTML player, animated over one period of a gait or a
//! natural mode (docs/view.md).

use super::model_args::{prepare, ModelArgs};
use super::CliError;
use clap::Args;
use std::path::PathBuf;
use wing_report::output::OutputDir;
use wing_report::view::{harmonic_shapes, read_view_gait, write_view, Motion, ViewOptions, ViewScene};
use wing_runtime::gait::result::model_hash_text;
use wing_runtime::modes::natural_modes;

/// Arguments of `wingc view`.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Animate this gait (a gait.json of `wingc gait`, for the same model and tunables).
    #[arg(long, conflicts_with = "mode")]
    pub gait: Option<PathBuf>,
    /// Animate the N-th elastic natural mode (1 = the lowest, as numbered by `wingc modes`).
    #[arg(long, value_name = "N")]
    pub mode: Option<usize>,
    /// Scale every displacement and body angle by this factor (default: the factor that makes
    /// the largest displacement 15% of the longest span; 1 is true scale).
    #[arg(long, value_name = "FACTOR")]
    pub exaggerate: Option<f64>,
    /// Output directory: view.glb and view.html.
    #[arg(long, short)]
    pub out: PathBuf,
}

/// Writes the view.
pub fn run(args: &ViewArgs, color: bool) -> Result<(), CliError> {
    let prep = prepare(&args.model, color)?;
    let bil = &prep.bilinear;
    let g = &bil.parts.geometry;
    let tunables: serde_json::Map<String, serde_json::Value> =
        prep.params.iter().map(|(n, v)| (n.clone(), serde_json::Value::from(*v))).collect();
    let mut provenance = serde_json::json!({
        "model": bil.parts.name,
        "model_hash": model_hash_text(bil.model_hash),
        "tunables": tunables,
    });
    let gait;
    let higher;
    let modes;
    let motion = match (&args.gait, args.mode) {
        (Some(path), _) => {
            gait = read_view_gait(path, bil, &prep.params)?;
            provenance["gait"] = path.display().to_string().into();
            higher = harmonic_shapes(bil, &gait)?;
            Motion::Gait { gait: &gait, higher: &higher }
        }
        (None, Some(n)) => {
            modes = natural_modes(bil).map_err(|e| CliError::Failed(e.to_string()))?;
            let elastic: Vec<_> = modes.elastic().collect();
            let Some(mode) = n.checked_sub(1).and_then(|i| elastic.get(i).copied()) else {
                return Err(CliError::Usage(format!(
                    "--mode {n}: {} has elastic modes 1 to {} (see `wingc modes`)",
                    bil.parts.name,
                    elastic.len()
                )));
            };
            provenance["mode"] = n.into();
            Motion::Mode { mode, number: n }
        }
        (None, None) => Motion::Rest,
    };
    let opts = ViewOptions { exaggeration: args.exaggerate, ..ViewOptions::default() };
    let scene = ViewScene::build(g, &bil.parts.name, &motion, &opts)?;
    let mut dir = OutputDir::create(&args.out)?;
    let files = write_view(&mut dir, "view", &scene, &provenance)?;
    println!("{}", scene.title);
    if !matches!(motion, Motion::Rest) {
        println!("  period {} s, {}", wing_report::output::format_f64(scene.period), scene.exaggeration_note());
    }
    for f in files {
        println!("wrote {}", f.display());
    }
    Ok(())
}
