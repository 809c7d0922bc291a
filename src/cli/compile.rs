//! `wingc compile MODEL --rust OUT.rs --c OUT.h`: emit code (docs/generated-code.md).

use super::load::load;
use super::CliError;
use std::path::PathBuf;

/// Emits the Rust module and/or the C header of a model.
pub fn run(spec: &str, rust: Option<PathBuf>, c: Option<PathBuf>, color: bool) -> Result<(), CliError> {
    if rust.is_none() && c.is_none() {
        return Err(CliError::Usage("give --rust OUT.rs, --c OUT.h, or both".into()));
    }
    let loaded = load(spec, color)?;
    // emit both before writing either, so a failure writes nothing
    let rust_text = rust.as_ref().map(|_| wing_compiler::emit::rust::emit(&loaded.symbolic));
    let c_text = c.as_ref().map(|_| wing_compiler::emit::c::emit(&loaded.symbolic));
    for (path, text) in [(rust, rust_text), (c, c_text)] {
        if let (Some(path), Some(text)) = (path, text) {
            wing_report::output::write_atomic(&path, text.as_bytes())?;
            println!("wrote {} ({} bytes)", path.display(), text.len());
        }
    }
    Ok(())
}
