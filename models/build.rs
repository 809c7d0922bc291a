//! Compiles every `models/*.wing` into `OUT_DIR/<model>.rs` and writes the registry
//! (`OUT_DIR/wing-registry.rs`: one module per model, lookup by name) that
//! `src/lib.rs` includes; a new `.wing` file here needs no hand edit. The designs of
//! `models/designs/` get their own registry in `OUT_DIR/designs/` (`wing_models::designs`).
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
    // the design models (wings whose properties vary over the planform) in a registry of
    // their own, `wing_models::designs`, so that their generated code is tested too
    let Some(out) = std::env::var_os("OUT_DIR") else {
        eprintln!("OUT_DIR is not set");
        std::process::exit(1);
    };
    let designs_out = Path::new(&out).join("designs");
    let result = std::fs::create_dir_all(&designs_out)
        .map_err(|e| e.to_string())
        .and_then(|()| Config::new().dir(dir.join("designs")).map_err(|e| e.to_string()))
        .and_then(|c| c.registry(true).out_dir(&designs_out).compile().map_err(|e| e.to_string()));
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
