//! `wingc fmu MODEL --modes R [--schedule schedule.json] [--fmi 3|2] --out NAME.fmu` (the
//! reduced plant) or `wingc fmu MODEL --plant bilinear|nonlinear [--fmi 3|2] --out NAME.fmu`
//! (the bilinear model (7) or the nonlinear equations (6) of the whole lattice) as a
//! Functional Mock-up Unit for Simulink, OpenModelica, FMPy and other importers (docs/fmi.md).

use super::model_args::{prepare, ModelArgs};
use super::reduce::{build_reduced, check_modes, BasisArgs};
use super::CliError;
use clap::{Args, ValueEnum};
use std::io::IsTerminal;
use std::path::PathBuf;
use wing_compiler::emit::fmi::{
    EmbeddedSchedule, FmiVersion, FmuSpec, LatticeFmuSpec, LatticePlant, MAX_LATTICE_COORDINATES,
};
use wing_report::fmu::{deflections, input_descriptions, output_rows, read_schedule, write_fmu};
use wing_runtime::gait::GaitSystem;

/// The equations an FMU integrates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PlantArg {
    /// The reduced model (10) on R basis vectors (`--modes R`), the forward speed a state.
    Reduced,
    /// The bilinear model (7) over the whole lattice, every free translation a state.
    Bilinear,
    /// The nonlinear equations (6) over the whole lattice, evaluated at any configuration.
    Nonlinear,
}

/// The FMI version.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FmiArg {
    /// FMI 3.0: Co-Simulation and Model Exchange in one FMU.
    #[value(name = "3")]
    V3,
    /// FMI 2.0: Co-Simulation.
    #[value(name = "2")]
    V2,
}

/// Arguments of `wingc fmu`.
#[derive(Debug, Args)]
pub struct FmuArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The equations of the FMU.
    #[arg(long, value_enum, default_value_t = PlantArg::Reduced)]
    pub plant: PlantArg,
    /// Number of basis vectors R of the reduced plant (1 ..= the number of coordinates).
    #[arg(long, value_name = "R")]
    pub modes: Option<usize>,
    /// The basis of --modes.
    #[command(flatten)]
    pub basis: BasisArgs,
    /// Frequencies the basis is enriched at, rad/s (default: 4 and 8); repeat or separate by
    /// commas. `wingc simulate --modes R` enriches at its gait's frequency.
    #[arg(long, value_name = "W", num_args = 1.., value_delimiter = ',')]
    pub omega: Vec<f64>,
    /// A schedule.json of `wingc gait schedule`: the FMU's input is then the commanded speed
    /// and the schedule's gait drives the actuators (Co-Simulation only).
    #[arg(long, value_name = "FILE")]
    pub schedule: Option<PathBuf>,
    /// The FMI version: 3 (Co-Simulation and Model Exchange) or 2 (Co-Simulation).
    #[arg(long, value_enum, default_value_t = FmiArg::V3)]
    pub fmi: FmiArg,
    /// Write the sources only, without the Linux binary (no C compiler needed; the importer
    /// compiles the FMU).
    #[arg(long)]
    pub source_only: bool,
    /// Stop time of the FMU's default experiment, s.
    #[arg(long, default_value_t = 10.0)]
    pub stop_time: f64,
    /// Step size of the FMU's default experiment, s.
    #[arg(long, default_value_t = 1e-3)]
    pub step: f64,
    /// The FMU file to write (NAME.fmu).
    #[arg(long, short)]
    pub out: PathBuf,
}

/// Enrichment frequencies when none are given, rad/s.
const DEFAULT_OMEGAS: [f64; 2] = [4.0, 8.0];

/// Runs `wingc fmu`.
pub fn run(args: &FmuArgs, color: bool) -> Result<(), CliError> {
    if !(args.stop_time.is_finite() && args.stop_time > 0.0 && args.step.is_finite() && args.step > 0.0) {
        return Err(CliError::Usage("--stop-time and --step must be positive numbers of seconds".into()));
    }
    if args.out.extension().and_then(|e| e.to_str()) != Some("fmu") {
        return Err(CliError::Usage(format!("--out {}: an FMU's file name ends in .fmu", args.out.display())));
    }
    if args.plant != PlantArg::Reduced {
        return run_lattice(args, color);
    }
    let Some(modes) = args.modes else {
        return Err(CliError::Usage(
            "--modes R is required: the FMU integrates the reduced plant on R basis vectors".into(),
        ));
    };
    if let Some(w) = args.omega.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
        return Err(CliError::Usage(format!("--omega must be positive frequencies in rad/s, got {w}")));
    }
    let prep = prepare(&args.model, color)?;
    check_model_name(&prep.loaded.model.name)?;
    let r = check_modes(modes, &prep.bilinear)?;
    let schedule = args.schedule.as_ref().map(|path| embedded_schedule(path, &prep)).transpose()?;
    let show = std::io::stderr().is_terminal();
    let sys = GaitSystem::new(&prep.bilinear).map_err(|e| CliError::Failed(e.to_string()))?;
    let omegas = if args.omega.is_empty() { DEFAULT_OMEGAS.to_vec() } else { args.omega.clone() };
    let red = build_reduced(&prep.bilinear, &sys, r, &args.basis, &omegas, show)?;
    let plant = red.plant(&prep.bilinear, &prep.params);
    let lift = red.plant_lift(&prep.bilinear, None).map_err(|e| CliError::Failed(e.to_string()))?;
    let version = version(args);
    let spec = FmuSpec {
        plant: &plant,
        rows: output_rows(&lift, &prep.bilinear),
        input_descriptions: input_descriptions(&prep.bilinear.parts.geometry),
        schedule,
        default_experiment: (args.stop_time, args.step),
        wingc_version: env!("CARGO_PKG_VERSION"),
    };
    let files = write_fmu(&spec, version, args.source_only, &args.out)?;
    let what = format!("reduced plant, R = {r} {} basis", plant.basis);
    report(args, version, (&plant.model, &what), spec.schedule.is_some(), (spec.variables(version).len(), files.len()));
    Ok(())
}

/// Refuses a model whose C names would be the FMU glue's own: the glue names its macros
/// and functions `WF_*` and `wf_*`, and the model header those of model `wf` the same; its
/// headers' guards are `WINGC_FMU_*_H` (a model `fmu_core` has the guard
/// `WINGC_FMU_CORE_H`), and its files `wingc_fmu_*` and `fmi2*` / `fmi3*` (the model header
/// `<model>.h` would be one of them).
fn check_model_name(name: &str) -> Result<(), CliError> {
    let lower = name.to_ascii_lowercase();
    let clash = if lower == "wf" || lower.starts_with("wf_") {
        Some(
            "an FMU's C sources name their own code wf_* and WF_*, which a model named `wf` or `wf_...` would redefine",
        )
    } else if lower.starts_with("fmu_") || lower.starts_with("wingc_fmu") {
        Some(
            "an FMU's C sources have the headers wingc_fmu_*.h, guarded by WINGC_FMU_*_H, which the header of a model \
              named `fmu_...` or `wingc_fmu...` would share",
        )
    } else if lower.starts_with("fmi2") || lower.starts_with("fmi3") {
        Some(
            "an FMU's sources hold the standard's fmi2*.h and fmi3*.h, which the header of a model named `fmi2...` \
              or `fmi3...` could replace",
        )
    } else {
        None
    };
    match clash {
        Some(why) => {
            Err(CliError::Failed(format!("model `{name}`: {why}; rename the model (its `model` line) to make an FMU")))
        }
        None => Ok(()),
    }
}

/// The FMI version of the arguments.
fn version(args: &FmuArgs) -> FmiVersion {
    match args.fmi {
        FmiArg::V3 => FmiVersion::Fmi3,
        FmiArg::V2 => FmiVersion::Fmi2,
    }
}

/// `wingc fmu MODEL --plant bilinear|nonlinear`: the bilinear model (7) or the nonlinear
/// equations (6) of the whole lattice, from the model's own C header evaluated at the FMU's
/// tunable parameters.
fn run_lattice(args: &FmuArgs, color: bool) -> Result<(), CliError> {
    let reduced_only = [(args.modes.is_some(), "--modes"), (!args.omega.is_empty(), "--omega")];
    if let Some((_, flag)) = reduced_only.iter().find(|(given, _)| *given) {
        return Err(CliError::Usage(format!(
            "{flag} belongs to the reduced plant: the {} plant integrates every coordinate \
             (leave out {flag}, or use --plant reduced)",
            plant_name(args.plant)
        )));
    }
    let prep = prepare(&args.model, color)?;
    check_model_name(&prep.loaded.model.name)?;
    let bil = &prep.bilinear;
    let geometry = &bil.parts.geometry;
    let n_theta = bil.n_theta();
    if n_theta > MAX_LATTICE_COORDINATES {
        return Err(CliError::Failed(format!(
            "{} has {n_theta} coordinates; a {} FMU takes at most {MAX_LATTICE_COORDINATES} (its step \
             factors a dense matrix of (n + 3)^2 numbers, {:.0} MB here): export the reduced plant \
             (--plant reduced --modes R) instead",
            prep.loaded.model.name,
            plant_name(args.plant),
            8e-6 * ((n_theta + 3) as f64).powi(2)
        )));
    }
    // negative stiffnesses, masses and drags at the --set values were refused by prepare
    let options = wing_compiler::emit::Options::for_source(std::path::Path::new(&prep.loaded.file_name));
    let header = wing_compiler::emit::c::emit_with(&prep.loaded.symbolic, &options);
    let plant = if args.plant == PlantArg::Bilinear { LatticePlant::Bilinear } else { LatticePlant::Nonlinear };
    let schedule = args.schedule.as_ref().map(|path| embedded_schedule(path, &prep)).transpose()?;
    let spec = LatticeFmuSpec {
        model: &prep.loaded.model.name,
        model_hash: wing_runtime::gait::result::model_hash_text(bil.model_hash),
        plant,
        header: &header,
        n_theta,
        n_masses: geometry.n_masses(),
        n_inputs: bil.n_inputs(),
        free_axes: geometry.free_axis_list(),
        rotation_free: geometry.rotation_free,
        tunables: prep.params.clone(),
        deflections: deflections(geometry),
        input_descriptions: input_descriptions(geometry),
        schedule,
        default_experiment: (args.stop_time, args.step),
        wingc_version: env!("CARGO_PKG_VERSION"),
    };
    let version = version(args);
    let files = write_fmu(&spec, version, args.source_only, &args.out)?;
    let n_free = spec.free_axes.len();
    let what = format!(
        "{} plant, {n_theta} coordinates, {n_free} free translation{}",
        spec.plant_name(),
        if n_free == 1 { "" } else { "s" }
    );
    report(args, version, (spec.model, &what), spec.schedule.is_some(), (spec.variables(version).len(), files.len()));
    Ok(())
}

/// The name of a lattice plant in messages.
fn plant_name(plant: PlantArg) -> &'static str {
    match plant {
        PlantArg::Reduced => "reduced",
        PlantArg::Bilinear => "bilinear",
        PlantArg::Nonlinear => "nonlinear",
    }
}

/// A schedule.json made for this model and these tunables, with its C header in double.
fn embedded_schedule(path: &std::path::Path, prep: &super::model_args::Prepared) -> Result<EmbeddedSchedule, CliError> {
    let (file, header) = read_schedule(path, &prep.bilinear, &prep.params)?;
    let speeds = file.schedule.speeds();
    let v_range = (speeds.first().copied().unwrap_or(0.0), speeds.last().copied().unwrap_or(0.0));
    Ok(EmbeddedSchedule { file_name: file.header.clone(), header, v_range })
}

/// What an FMU offers, in words.
fn kind(version: FmiVersion, scheduled: bool) -> &'static str {
    match (version, scheduled) {
        (FmiVersion::Fmi3, false) => "FMI 3.0 Co-Simulation and Model Exchange",
        (FmiVersion::Fmi3, true) => "FMI 3.0 Co-Simulation",
        (FmiVersion::Fmi2, _) => "FMI 2.0 Co-Simulation",
    }
}

/// Prints what was written: the FMU kind, the model and its plant `what`, the counts of
/// variables and files.
fn report(args: &FmuArgs, version: FmiVersion, (model, what): (&str, &str), scheduled: bool, counts: (usize, usize)) {
    println!(
        "{} FMU of {model} ({what}{}): {} variables, {} files{}",
        kind(version, scheduled),
        if scheduled { ", driven by its speed schedule" } else { "" },
        counts.0,
        counts.1,
        if args.source_only { ", sources only" } else { "" }
    );
    println!("wrote {}", args.out.display());
}
