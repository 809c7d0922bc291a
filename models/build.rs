//! Compiles every `models/*.wing` into `OUT_DIR/<model>.rs` and writes the registry
//! (`OUT_DIR/wing-registry.rs`: one module per model, lookup by name) that
//! `src/lib.rs` includes; a new `.wing` file here needs no hand edit.
//!
//! The models directory itself is watched, so adding or removing a `.wing` file
//! reruns this script. A model that fails to parse, check or compile fails the
//! build with the rendered diagnostics (file:line:column, the source line, a caret).

use std::path::Path;
use wing_compiler::build::Config;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let result = Config::new().dir(dir).and_then(|c| c.registry(true).compile());
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
