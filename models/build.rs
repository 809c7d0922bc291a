//! Compiles every `models/*.wing` into `OUT_DIR/<model>.rs` (see `src/lib.rs`).
//!
//! A model that fails to parse, check or compile fails the build with the
//! rendered diagnostics (file:line:column, the source line, a caret).

use std::path::Path;
use wing_compiler::build::{wing_files, Config};

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let result = wing_files(dir).and_then(|files| Config::new().files(files).compile());
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
