//! Regenerates the checked-in `generated/<model>.rs` and `generated/<model>.h`
//! from every `models/*.wing`: `cargo run --release -p wing-models --example regenerate`.
//!
//! `tests/generated_fresh.rs` fails when the checked-in files differ from what
//! this writes. Optional arguments: another output directory, then another
//! directory of `.wing` files (e.g. refined models for size measurements).

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let workspace = root.parent().map_or_else(|| root.join(".."), PathBuf::from);
    let out = std::env::args().nth(1).map_or_else(|| workspace.join("generated"), PathBuf::from);
    let models = std::env::args().nth(2).map_or(root, PathBuf::from);
    match wing_compiler::build::regenerate(&models, &out) {
        Ok(written) => {
            for path in written {
                println!("wrote {}", path.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}
