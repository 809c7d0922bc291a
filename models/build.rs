//! Compiles every `models/*.wing` into `OUT_DIR/<model>.rs` and writes the registry
//! (`OUT_DIR/wing-registry.rs`: one module per model, lookup by name) that
//! `src/lib.rs` includes; a new `.wing` file here needs no hand edit.
//!
//! The models directory itself is watched, so adding or removing a `.wing` file
//! reruns this script. A model that fails to parse, check or compile fails the
//! build with the rendered diagnostics (file:line:column, the source line, a caret).
//!
//! The triangular model is also compiled once more with its constants in a data file
//! (`OUT_DIR/data-file/`), the form large models get, so that form is built by rustc and
//! held equal to the plain one in the tests (`data_file_form`).

use std::path::Path;
use wing_compiler::build::Config;
use wing_compiler::emit::DataLayout;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out_dir = std::env::var_os("OUT_DIR").map(std::path::PathBuf::from).unwrap_or_default();
    let result = Config::new().dir(dir).and_then(|c| c.registry(true).compile()).and_then(|()| {
        Config::new()
            .file(dir.join("triangular.wing"))
            .out_dir(out_dir.join("data-file"))
            .data_layout(DataLayout::File)
            .quiet(true)
            .compile()
    });
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
