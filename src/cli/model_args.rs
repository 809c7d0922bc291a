//! The model argument and its `--set` overrides, shared by the gait and simulate commands.

use super::load::{load, Loaded};
use super::progress::{shown, Step};
use super::CliError;
use clap::Args;
use wing_runtime::BilinearModel;

/// The model and its tunable overrides.
#[derive(Debug, Args)]
pub struct ModelArgs {
    /// The .wing file or compiled-in model name.
    pub model: String,
    /// Override a tunable parameter, e.g. `--set k=5.69e-3` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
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

/// The error for a name that is not a tunable of `loaded`, listing the tunables.
pub fn not_a_tunable(name: &str, loaded: &Loaded) -> CliError {
    let names: Vec<&str> = loaded.symbolic.tunables.iter().map(|t| t.name.as_str()).collect();
    CliError::Failed(format!(
        "`{name}` is not a tunable parameter of {} (tunables: {})",
        loaded.model.name,
        if names.is_empty() { "none".to_string() } else { names.join(", ") }
    ))
}

/// Loads `args.model` and evaluates it with the overrides of `args.set`.
pub fn prepare(args: &ModelArgs, color: bool) -> Result<Prepared, CliError> {
    // a refined model takes seconds to compile; the spinner goes to stderr only
    let _step = Step::start(&format!("compiling {}", args.model), shown(false));
    let loaded = load(&args.model, color)?;
    let sym = &loaded.symbolic;
    let mut values = sym.default_params();
    let mut set = Vec::new();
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
        let i = sym.tunables.iter().position(|t| t.name == name).ok_or_else(|| not_a_tunable(name, &loaded))?;
        values[i] = v;
        set.push((name.to_string(), v));
    }
    let bilinear = sym
        .evaluate(&values)
        .map_err(|e| CliError::Failed(wing_report::load::evaluation_error(e, &set).to_string()))?;
    let params = sym.tunables.iter().map(|t| t.name.clone()).zip(values).collect();
    Ok(Prepared { loaded, bilinear, params })
}
