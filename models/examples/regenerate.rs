//! Regenerates the checked-in `generated/<model>.rs` and `generated/<model>.h`
//! from every `models/*.wing`: `cargo run --release -p wing-models --example regenerate`.
//!
//! `tests/generated_fresh.rs` fails when the checked-in files differ from what
//! this writes. An optional argument names another output directory.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::args().nth(1).map_or_else(|| root.join("../generated"), PathBuf::from);
    match wing_compiler::build::regenerate(&root, &out) {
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
