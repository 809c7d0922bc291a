//! `wingc export MODEL --out DIR`: the interchange format (docs/export.md).

use super::load::{bilinear_of, load};
use super::CliError;
use std::path::Path;
use wing_report::export::{export_arrays, export_json};
use wing_report::output::OutputDir;

/// Writes DIR/{J0,K,D,Lambda,Q_y,B}.npy and DIR/model.json.
pub fn run(spec: &str, out: &Path, color: bool) -> Result<(), CliError> {
    let loaded = load(spec, color)?;
    let bil = bilinear_of(&loaded)?;
    // compute everything before touching the disk, so a failure writes nothing
    let files = export_arrays(&bil)?;
    let json_text = wing_report::output::json_string(&export_json(&loaded, &bil))?;
    let mut dir = OutputDir::create(out)?;
    // model.json names the model the arrays belong to: an earlier one goes first and this
    // one comes last, so a run that fails half-way leaves no manifest beside mixed arrays
    dir.remove_earlier("model.json")?;
    for (name, bytes) in &files {
        dir.write_bytes(name, bytes)?;
    }
    dir.write_text("model.json", &json_text)?;
    println!("wrote {} files to {}", dir.files().len(), out.display());
    Ok(())
}
