//! `wingc compile MODEL --rust OUT.rs --c OUT.h [--real float|double]`: emit code
//! (docs/generated-code.md).

use super::load::load;
use super::CliError;
use std::path::{Path, PathBuf};
use wing_compiler::emit::{Options, Real};

/// Emits the Rust module and/or the C header of a model (the header in precision `real`).
///
/// The output is the same as the build's (`wing_compiler::build::Config`) for the same
/// file: both name the source by its file name through [`Options::for_source`] (a
/// built-in model is `<name>.wing`).
pub fn run(spec: &str, rust: Option<PathBuf>, c: Option<PathBuf>, real: Real, color: bool) -> Result<(), CliError> {
    if rust.is_none() && c.is_none() {
        return Err(CliError::Usage("give --rust OUT.rs, --c OUT.h, or both".into()));
    }
    let loaded = load(spec, color)?;
    let options = Options::for_source(Path::new(&loaded.file_name)).with_real(real);
    // emit both before writing either, so a failure writes nothing
    let rust_text = rust.as_ref().map(|_| wing_compiler::emit::rust::emit_with(&loaded.symbolic, &options));
    let c_text = c.as_ref().map(|_| wing_compiler::emit::c::emit_with(&loaded.symbolic, &options));
    for (path, text) in [(rust, rust_text), (c, c_text)] {
        if let (Some(path), Some(text)) = (path, text) {
            wing_report::output::write_atomic(&path, text.as_bytes())?;
            println!("wrote {} ({} bytes)", path.display(), text.len());
        }
    }
    Ok(())
}
