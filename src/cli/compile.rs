//! `wingc compile MODEL --rust OUT.rs --c OUT.h [--real float|double]`: emit code
//! (docs/generated-code.md); with `--modes R [--basis ...]` or `--plant plant.json` the C
//! header is the reduced plant's instead (docs/generated-code.md#the-reduced-plant-header).

use super::load::load;
use super::model_args::{prepare, ModelArgs};
use super::reduce::{build_reduced, check_modes, default_frequencies, BasisArgs};
use super::CliError;
use clap::Args;
use std::path::{Path, PathBuf};
use wing_compiler::emit::{DataLayout, Options, Real};
use wing_runtime::gait::GaitSystem;

/// Arguments of `wingc compile`.
#[derive(Debug, Args)]
pub struct CompileArgs {
    /// The model (`--set` applies only with `--modes`).
    #[command(flatten)]
    pub model: ModelArgs,
    /// Write the Rust module here.
    #[arg(long, value_name = "OUT.rs")]
    pub rust: Option<PathBuf>,
    /// Write the C header here.
    #[arg(long, value_name = "OUT.h")]
    pub c: Option<PathBuf>,
    /// The C header's floating-point type: float or double.
    #[arg(long, default_value = "double", value_name = "float|double")]
    pub real: Real,
    /// Where the Rust module and the C header keep their constant arrays: `auto` (in the
    /// code for models of the paper's size, in `OUT.rs.data` / `OUT.h.data` beside the code
    /// for large ones), `inline`, `file`.
    #[arg(long, default_value = "auto", value_name = "auto|inline|file")]
    pub data: DataLayout,
    /// Emit the reduced plant on R basis vectors as the C header (needs --c; not with --rust).
    #[arg(long, value_name = "R", conflicts_with = "plant")]
    pub modes: Option<usize>,
    /// The basis of --modes.
    #[command(flatten)]
    pub basis: BasisArgs,
    /// Emit the C header of this plant file (written by `wingc reduce --out DIR`), checked
    /// against the model (needs --c; not with --rust).
    #[arg(long, value_name = "plant.json")]
    pub plant: Option<PathBuf>,
}

/// Runs `wingc compile`.
pub fn run(args: &CompileArgs, color: bool) -> Result<(), CliError> {
    let (rust, c) = (&args.rust, &args.c);
    if rust.is_none() && c.is_none() {
        return Err(CliError::Usage("give --rust OUT.rs, --c OUT.h, or both".into()));
    }
    let reduced = args.modes.is_some() || args.plant.is_some();
    if reduced && (rust.is_some() || c.is_none()) {
        return Err(CliError::Usage(
            "--modes and --plant emit the reduced plant's C header: give --c OUT.h only".into(),
        ));
    }
    if !reduced && !args.model.set.is_empty() {
        return Err(CliError::Usage(
            "--set needs --modes: the emitted code takes the tunables as parameters at run time".into(),
        ));
    }
    if reduced {
        let text = plant_text(args, color)?;
        return write(&[(c.clone(), Some(text.into_bytes()))]);
    }
    let loaded = load(&args.model.model, color)?;
    let options = Options::for_source(Path::new(&loaded.file_name)).with_real(args.real).with_data(args.data);
    // emit everything before writing anything, so a failure writes nothing
    let mut outputs = Vec::new();
    if let Some(path) = rust {
        let data_file = wing_compiler::emit::rust::data_file_name(&file_name(path));
        let out = wing_compiler::emit::rust::emit_files(&loaded.symbolic, &options, &data_file);
        queue(&mut outputs, path, out.code, out.data);
    }
    if let Some(path) = c {
        let data_file = wing_compiler::emit::c::data_file_name(&file_name(path));
        let out = wing_compiler::emit::c::emit_files(&loaded.symbolic, &options, &data_file);
        queue(&mut outputs, path, out.code, out.data);
    }
    write(&outputs)
}

/// The file name of `path` (the name its data file is derived from).
fn file_name(path: &Path) -> String {
    path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

/// Queues the code for `path` and, before it, its data file beside it: code is never left
/// naming a data file that is not there.
fn queue(
    outputs: &mut Vec<(Option<PathBuf>, Option<Vec<u8>>)>,
    path: &Path,
    code: String,
    data: Option<(String, Vec<u8>)>,
) {
    if let Some((name, bytes)) = data {
        outputs.push((Some(path.with_file_name(name)), Some(bytes)));
    }
    outputs.push((Some(path.to_path_buf()), Some(code.into_bytes())));
}

/// The reduced plant's header: from `--plant` (checked against the model) or built with `--modes`.
fn plant_text(args: &CompileArgs, color: bool) -> Result<String, CliError> {
    // a build error's text starts with `error: ` (cargo shows it as it is); the command line
    // adds its own
    let failed = |e: wing_compiler::build::BuildError| {
        let text = e.to_string();
        CliError::Failed(text.strip_prefix("error: ").map_or(text.clone(), str::to_string))
    };
    let version = env!("CARGO_PKG_VERSION");
    if let Some(path) = &args.plant {
        // the values --set asks for (else the defaults): the plant must have been made at them
        let prep = prepare(&args.model, color)?;
        let plant = wing_compiler::build::read_plant(path).map_err(failed)?;
        let sym = &prep.loaded.symbolic;
        wing_compiler::build::check_plant_for(path, &plant, &sym.model.name, sym.model_hash(), &prep.params)
            .map_err(failed)?;
        return Ok(wing_compiler::emit::c::plant_header(&plant, args.real, version));
    }
    let prep = prepare(&args.model, color)?;
    let r = check_modes(args.modes.unwrap_or_default(), &prep.bilinear)?;
    let sys = GaitSystem::new(&prep.bilinear).map_err(|e| CliError::Failed(e.to_string()))?;
    let show = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let omegas = default_frequencies(&sys, &prep.loaded.model.gait, show)?;
    let red = build_reduced(&prep.bilinear, &sys, r, &args.basis, &omegas, show)?;
    let plant = red.plant(&prep.bilinear, &prep.params);
    Ok(wing_compiler::emit::c::plant_header(&plant, args.real, version))
}

fn write(outputs: &[(Option<PathBuf>, Option<Vec<u8>>)]) -> Result<(), CliError> {
    for (path, bytes) in outputs {
        if let (Some(path), Some(bytes)) = (path, bytes) {
            wing_report::output::write_atomic(path, bytes)?;
            println!("wrote {} ({} bytes)", path.display(), bytes.len());
        }
    }
    Ok(())
}
