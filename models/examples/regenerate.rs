//! Regenerates the checked-in `generated/<model>.rs` and `generated/<model>.h`
//! from every `models/*.wing`:
//!
//! ```text
//! cargo run --release -p wing-models --example regenerate             # write generated/
//! cargo run --release -p wing-models --example regenerate -- --check  # fail when stale
//! cargo run --release -p wing-models --example regenerate -- OUT_DIR [MODELS_DIR]
//! ```
//!
//! `tests/generated_fresh.rs` and `.ci/run` (`--check`) fail when the
//! checked-in files differ from what this writes.

use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage: regenerate [--check] [OUT_DIR [MODELS_DIR]]";

fn main() -> ExitCode {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let workspace = root.parent().map_or_else(|| root.join(".."), PathBuf::from);
    let mut check = false;
    let mut positional = Vec::new();
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--check" => check = true,
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            a if a.starts_with('-') => {
                eprintln!("unknown option `{a}`\n{USAGE}");
                return ExitCode::from(2);
            }
            a => positional.push(PathBuf::from(a)),
        }
    }
    if positional.len() > 2 {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    }
    let out = positional.first().cloned().unwrap_or_else(|| workspace.join("generated"));
    let models = positional.get(1).cloned().unwrap_or(root);
    if check {
        return match wing_compiler::build::stale_files(&models, &out) {
            Ok(stale) if stale.is_empty() => ExitCode::SUCCESS,
            Ok(stale) => {
                for p in stale {
                    eprintln!("stale: {}", p.display());
                }
                eprintln!("regenerate with `cargo run --release -p wing-models --example regenerate`");
                ExitCode::FAILURE
            }
            Err(e) => {
                eprintln!("{e}");
                ExitCode::FAILURE
            }
        };
    }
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
