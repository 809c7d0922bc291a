//! The `build.rs` entry point, in the style of `prost-build` and `lalrpop`.
//!
//! ```no_run
//! // the `main` of build.rs in a crate with `.wing` models:
//! if let Err(e) = wing_compiler::build::Config::new().file("models/triangular.wing").compile() {
//!     eprintln!("{e}");
//!     std::process::exit(1);
//! }
//! // and in src/lib.rs:
//! // pub mod triangular { include!(concat!(env!("OUT_DIR"), "/triangular.rs")); }
//! ```
//!
//! Each `.wing` file is parsed, checked and compiled; the Rust module of the model
//! is written to `<out_dir>/<model name>.rs` (and, when asked, the C header to
//! `<model name>.h`). Every input, and every directory given to [`Config::dir`], gets
//! a `cargo:rerun-if-changed=` line (see [`Config::cargo_lines`]), so adding a file
//! to a watched directory reruns the build script. With [`Config::registry`], a
//! registry module ([`REGISTRY_FILE`]) lists every model. Errors are rendered like
//! rustc's (file:line:column, the source line, a caret).

mod plant;
mod registry;

pub use plant::{check_plant_for, read_plant};

pub use registry::REGISTRY_FILE;

use crate::emit::{self, DataLayout, Options, Real};
use std::fmt;
use std::path::{Path, PathBuf};
use wing_dsl::Diagnostics;

/// Why a build step failed; its `Display` is the readable message for the build log.
#[derive(Debug)]
pub enum BuildError {
    /// No output directory was set and `OUT_DIR` is not defined (not run by cargo).
    NoOutDir,
    /// A file or directory could not be read or written.
    Io {
        /// The path involved.
        path: PathBuf,
        /// The error.
        error: std::io::Error,
    },
    /// A `.wing` file has errors (already rendered diagnostics, one per file).
    Model(Vec<Diagnostics>),
    /// Two files declare the same model name (their outputs would overwrite each other).
    DuplicateModel {
        /// The model name.
        name: String,
        /// The files declaring it.
        files: [PathBuf; 2],
    },
    /// A reduced plant file that cannot be used (unreadable, inconsistent, or made for
    /// another model).
    Plant {
        /// The plant file.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// Two outputs of one build would be one file: two model names that differ only in
    /// case, or a model named like another's plant header. Nothing is written.
    OutputClash {
        /// The file both would be.
        file: PathBuf,
    },
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::NoOutDir => {
                write!(f, "error: no output directory: call `Config::out_dir` or run from a cargo build script")
            }
            BuildError::Io { path, error } => write!(f, "error: {}: {error}", path.display()),
            BuildError::Model(diags) => {
                for d in diags {
                    f.write_str(&d.render(false))?;
                }
                let n: usize = diags.iter().map(|d| d.items.len()).sum();
                write!(f, "error: could not compile the model{} ({n} error{})", plural(diags.len()), plural(n))
            }
            BuildError::DuplicateModel { name, files } => {
                write!(f, "error: model `{name}` is declared in both {} and {}", files[0].display(), files[1].display())
            }
            BuildError::Plant { path, why } => write!(f, "error: reduced plant {}: {why}", path.display()),
            BuildError::OutputClash { file } => write!(
                f,
                "error: two outputs of this build would both be {} (model names that differ only in \
                 case, or a model named like another's plant header `<model>_plant`): rename one model",
                file.display()
            ),
        }
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

impl std::error::Error for BuildError {}

/// One compiled model: its name and generated code.
#[derive(Clone, Debug, PartialEq)]
pub struct Emitted {
    /// The model's name (from `model NAME`): the file stem of the outputs.
    pub name: String,
    /// The `.wing` file it came from.
    pub source: PathBuf,
    /// The Rust module.
    pub rust: String,
    /// The Rust module's data file `(name, bytes)`, for a model large enough to need one
    /// (docs/generated-code.md#data-files); written beside the module.
    pub rust_data: Option<(String, Vec<u8>)>,
    /// The C header.
    pub c: Option<String>,
    /// The C header's data file `(name, bytes)`, for a model large enough to need one;
    /// written beside the header (the same bytes as [`Emitted::rust_data`]).
    pub c_data: Option<(String, Vec<u8>)>,
    /// The model hash (`<MODEL>_MODEL_HASH`).
    pub model_hash: u64,
    /// The tunable parameters: name and default value, declaration order (a build evaluates
    /// nothing at other values, so a reduced plant must have been made at these).
    pub tunables: Vec<(String, f64)>,
}

/// Compiles one `.wing` file to Rust (and C when `with_c`); the header names only the file name,
/// so the output does not depend on where the file lives.
pub fn emit_file(path: &Path, with_c: bool) -> Result<Emitted, BuildError> {
    emit_file_with(path, with_c, Real::Double)
}

/// [`emit_file`] with the C header in precision `real`.
pub fn emit_file_with(path: &Path, with_c: bool, real: Real) -> Result<Emitted, BuildError> {
    emit_file_layout(path, with_c, real, DataLayout::Auto)
}

/// [`emit_file_with`] with the Rust module's constants placed as `data` says.
pub fn emit_file_layout(path: &Path, with_c: bool, real: Real, data: DataLayout) -> Result<Emitted, BuildError> {
    let display = path.display().to_string();
    let text = wing_dsl::read_model_file(path).map_err(|e| match e {
        e @ wing_dsl::source_file::ReadError::NotUtf8 { .. } => {
            BuildError::Model(vec![wing_dsl::Diagnostics::read_error(&display, e)])
        }
        e => BuildError::Io { path: path.to_path_buf(), error: e.into() },
    })?;
    let model = wing_dsl::compile_source(&display, &text).map_err(|d| BuildError::Model(vec![d]))?;
    let symbolic = crate::compile(&model).map_err(|e| {
        let items = match e {
            crate::CompileError::Lattice(items) => items,
            crate::CompileError::Model(err) => {
                vec![wing_dsl::Diagnostic::new(err.to_string(), wing_dsl::model::Span::default(), "in this model")]
            }
        };
        BuildError::Model(vec![Diagnostics::from_items(&display, &text, items)])
    })?;
    let options = Options::for_source(path).with_real(real).with_data(data);
    let data_file = emit::rust::data_file_name(&format!("{}.rs", model.name));
    let rust = emit::rust::emit_files(&symbolic, &options, &data_file);
    let c = with_c
        .then(|| emit::c::emit_files(&symbolic, &options, &emit::c::data_file_name(&format!("{}.h", model.name))));
    let (c, c_data) = match c {
        Some(out) => (Some(out.code), out.data),
        None => (None, None),
    };
    Ok(Emitted {
        name: model.name.clone(),
        source: path.to_path_buf(),
        rust: rust.code,
        rust_data: rust.data,
        c,
        c_data,
        model_hash: symbolic.model_hash(),
        tunables: symbolic.tunables.iter().map(|t| (t.name.clone(), t.default)).collect(),
    })
}

/// The `.wing` files of a directory, sorted by name (deterministic order).
pub fn wing_files(dir: &Path) -> Result<Vec<PathBuf>, BuildError> {
    let io = |error| BuildError::Io { path: dir.to_path_buf(), error };
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        if path.extension().is_some_and(|e| e == "wing") && path.is_file() {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

/// Writes `<name>.rs` and `<name>.h` into `out_dir` for every `.wing` file of `models_dir`
/// (what the checked-in `generated/` holds); returns the paths written.
pub fn regenerate(models_dir: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, BuildError> {
    let files = wing_files(models_dir)?;
    let mut config = Config::new().out_dir(out_dir).c_header(true).quiet(true);
    for f in files {
        config = config.file(f);
    }
    config.compile_and_list()
}

/// What is out of date in a directory of generated files (such as the checked-in `generated/`)
/// compared with a fresh emission of every `.wing` file of `models_dir`: files whose text differs
/// or that are missing, then `.rs` / `.h` files no model produces. Empty when up to date.
pub fn stale_files(models_dir: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, BuildError> {
    let mut expected = Vec::new();
    let mut stale = Vec::new();
    for f in wing_files(models_dir)? {
        let emitted = emit_file(&f, true)?;
        let outputs = [
            ("rs", Some(emitted.rust.into_bytes())),
            ("h", emitted.c.map(String::into_bytes)),
            ("rs.data", emitted.rust_data.map(|(_, bytes)| bytes)),
            ("h.data", emitted.c_data.map(|(_, bytes)| bytes)),
        ];
        for (ext, bytes) in outputs {
            let path = out_dir.join(format!("{}.{ext}", emitted.name));
            if bytes.is_none() && ext.ends_with(".data") {
                continue;
            }
            if std::fs::read(&path).ok() != bytes {
                stale.push(path.clone());
            }
            expected.push(path);
        }
    }
    let io = |error| BuildError::Io { path: out_dir.to_path_buf(), error };
    let mut extra = Vec::new();
    for entry in std::fs::read_dir(out_dir).map_err(io)? {
        let p = entry.map_err(io)?.path();
        if p.extension().is_some_and(|e| e == "rs" || e == "h" || e == "data") && !expected.contains(&p) {
            extra.push(p);
        }
    }
    extra.sort();
    stale.extend(extra);
    Ok(stale)
}

/// The builder: add `.wing` files, set the output directory, compile.
#[derive(Clone, Debug, Default)]
pub struct Config {
    files: Vec<PathBuf>,
    dirs: Vec<PathBuf>,
    out_dir: Option<PathBuf>,
    c_header: bool,
    c_real: Real,
    registry: bool,
    quiet: bool,
    plants: Vec<PathBuf>,
    data: DataLayout,
}

impl Config {
    /// No files yet, output to `OUT_DIR`, Rust only.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a `.wing` file.
    pub fn file(mut self, path: impl AsRef<Path>) -> Self {
        self.files.push(path.as_ref().to_path_buf());
        self
    }

    /// Adds several `.wing` files.
    pub fn files<P: AsRef<Path>>(mut self, paths: impl IntoIterator<Item = P>) -> Self {
        self.files.extend(paths.into_iter().map(|p| p.as_ref().to_path_buf()));
        self
    }

    /// Adds every `.wing` file of a directory (sorted); the directory itself is watched
    /// too, so adding a file reruns the build script.
    pub fn dir(mut self, dir: impl AsRef<Path>) -> Result<Self, BuildError> {
        let dir = dir.as_ref();
        let files = wing_files(dir)?;
        self.dirs.push(dir.to_path_buf());
        Ok(self.files(files))
    }

    /// The `cargo:rerun-if-changed=` lines [`Config::compile`] prints: every watched
    /// directory (cargo then reruns the script when a file is added or removed there),
    /// then every `.wing` file, then every reduced plant file.
    pub fn cargo_lines(&self) -> Vec<String> {
        self.dirs
            .iter()
            .chain(&self.files)
            .chain(&self.plants)
            .map(|p| format!("cargo:rerun-if-changed={}", p.display()))
            .collect()
    }

    /// Also write the registry module [`REGISTRY_FILE`]: a `pub mod` per model and the
    /// functions `names`, `source`, `tunable_names`, `default_params` and `bilinear_at`.
    /// Include it with `include!(concat!(env!("OUT_DIR"), "/wing-registry.rs"));`.
    pub fn registry(mut self, yes: bool) -> Self {
        self.registry = yes;
        self
    }

    /// Where the outputs go (default: the `OUT_DIR` cargo gives build scripts).
    pub fn out_dir(mut self, path: impl AsRef<Path>) -> Self {
        self.out_dir = Some(path.as_ref().to_path_buf());
        self
    }

    /// Also write the C header `<name>.h` next to `<name>.rs`.
    pub fn c_header(mut self, yes: bool) -> Self {
        self.c_header = yes;
        self
    }

    /// The floating-point type of the C headers (default [`Real::Double`]).
    pub fn c_real(mut self, real: Real) -> Self {
        self.c_real = real;
        self
    }

    /// Also write the C header of a reduced plant (`<model>_plant.h`, precision of
    /// [`Config::c_real`]) from a plant file written by `wingc reduce MODEL --modes R --out DIR`
    /// (`DIR/plant.json`). The plant's model must be one of the files compiled, with the same
    /// model hash, and the plant must have been made at the model's default tunable values
    /// (its matrices are numbers at the values it records); otherwise the build fails with
    /// [`BuildError::Plant`] and writes nothing.
    pub fn reduced_plant(mut self, path: impl AsRef<Path>) -> Self {
        self.plants.push(path.as_ref().to_path_buf());
        self
    }

    /// Where the Rust modules and C headers keep their constant arrays (default
    /// [`DataLayout::Auto`]: in the code for models of the paper's size, in a data file
    /// `<name>.rs.data` / `<name>.h.data` beside the code for large ones, which rustc and
    /// gcc would otherwise spend minutes on).
    pub fn data_layout(mut self, data: DataLayout) -> Self {
        self.data = data;
        self
    }

    /// Do not print `cargo:` lines (when not run from a build script).
    pub fn quiet(mut self, yes: bool) -> Self {
        self.quiet = yes;
        self
    }

    /// Compiles every file and writes the outputs; all files are checked before anything is
    /// written, and the diagnostics of every failing file are reported together.
    pub fn compile(self) -> Result<(), BuildError> {
        self.compile_and_list().map(|_| ())
    }

    /// As [`Config::compile`], returning the paths written.
    pub fn compile_and_list(self) -> Result<Vec<PathBuf>, BuildError> {
        let out_dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR").map(PathBuf::from).ok_or(BuildError::NoOutDir)?,
        };
        if !self.quiet {
            for line in self.cargo_lines() {
                println!("{line}");
            }
        }
        let mut emitted: Vec<Emitted> = Vec::new();
        let mut failures = Vec::new();
        for f in &self.files {
            match emit_file_layout(f, self.c_header, self.c_real, self.data) {
                Ok(e) => {
                    if let Some(first) = emitted.iter().find(|o| o.name == e.name) {
                        return Err(BuildError::DuplicateModel {
                            name: e.name,
                            files: [first.source.clone(), f.clone()],
                        });
                    }
                    emitted.push(e)
                }
                Err(BuildError::Model(d)) => failures.extend(d),
                Err(other) => return Err(other),
            }
        }
        if !failures.is_empty() {
            return Err(BuildError::Model(failures));
        }
        let plants =
            self.plants.iter().map(|p| plant::plant_output(p, &emitted, self.c_real)).collect::<Result<Vec<_>, _>>()?;
        std::fs::create_dir_all(&out_dir).map_err(|error| BuildError::Io { path: out_dir.clone(), error })?;
        // every output first, so that two that would be one file are refused before any
        // is written
        let mut outputs: Vec<(PathBuf, Vec<u8>)> = Vec::new();
        if self.registry {
            outputs.push((out_dir.join(REGISTRY_FILE), registry::registry(&emitted, &out_dir).into_bytes()));
        }
        for e in emitted {
            outputs.push((out_dir.join(format!("{}.rs", e.name)), e.rust.into_bytes()));
            if let Some((name, bytes)) = e.rust_data {
                outputs.push((out_dir.join(name), bytes));
            }
            // a data file before the code that names it
            if let Some((name, bytes)) = e.c_data {
                outputs.push((out_dir.join(name), bytes));
            }
            if let Some(c) = e.c {
                outputs.push((out_dir.join(format!("{}.h", e.name)), c.into_bytes()));
            }
        }
        outputs.extend(plants.into_iter().map(|(name, text)| (out_dir.join(name), text.into_bytes())));
        // case-insensitively: on such a file system they are one file, and the C macros,
        // upper-cased names, would clash anyway
        let mut names: Vec<String> =
            outputs.iter().map(|(p, _)| p.file_name().unwrap_or_default().to_string_lossy().to_lowercase()).collect();
        names.sort_unstable();
        if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
            return Err(BuildError::OutputClash { file: out_dir.join(&w[0]) });
        }
        let mut written = Vec::new();
        for (path, bytes) in outputs {
            write_if_changed(&path, &bytes)?;
            written.push(path);
        }
        Ok(written)
    }
}

/// Writes a file unless it already holds exactly `bytes` (keeps mtimes, avoids needless rebuilds).
fn write_if_changed(path: &Path, bytes: &[u8]) -> Result<(), BuildError> {
    if std::fs::read(path).is_ok_and(|old| old == bytes) {
        return Ok(());
    }
    std::fs::write(path, bytes).map_err(|error| BuildError::Io { path: path.to_path_buf(), error })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("wingc-build-test-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("temp dir");
        dir
    }

    #[test]
    fn a_broken_model_fails_with_rendered_diagnostics_and_writes_nothing() {
        let dir = scratch("broken");
        let good = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/triangular.wing");
        let bad = dir.join("bad.wing");
        std::fs::write(&bad, "model bad\nparam d = 0.01 [m]\nbody { size = (d, d, dd) }\n").expect("write");
        let out = dir.join("out");
        let err = Config::new().out_dir(&out).quiet(true).file(&good).file(&bad).compile().expect_err("must fail");
        let text = err.to_string();
        assert!(matches!(err, BuildError::Model(_)));
        assert!(text.contains("bad.wing:3:"), "file:line:column in {text}");
        assert!(text.contains("dd"), "the source line in {text}");
        assert!(text.contains("could not compile"), "{text}");
        assert!(!out.exists(), "nothing written when a file fails");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn outputs_are_named_after_the_model_and_rewritten_only_on_change() {
        let dir = scratch("good");
        let good = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/triangular.wing");
        let written =
            Config::new().out_dir(&dir).quiet(true).c_header(true).file(&good).compile_and_list().expect("ok");
        assert_eq!(written, vec![dir.join("triangular.rs"), dir.join("triangular.h")]);
        let before = std::fs::metadata(&written[0]).and_then(|m| m.modified()).expect("mtime");
        std::thread::sleep(std::time::Duration::from_millis(20));
        Config::new().out_dir(&dir).quiet(true).file(&good).compile().expect("ok");
        let after = std::fs::metadata(&written[0]).and_then(|m| m.modified()).expect("mtime");
        assert_eq!(before, after, "an unchanged output is not rewritten");
        let dup = Config::new().out_dir(&dir).quiet(true).file(&good).file(&good).compile().expect_err("duplicate");
        assert!(matches!(dup, BuildError::DuplicateModel { .. }));
        // a name that differs only in case would be the same file on some file systems,
        // and its C macros are the same: refused, and nothing of it written
        let source = std::fs::read_to_string(&good).expect("source");
        assert!(source.contains("model triangular\n"), "the source's model line");
        let upper = dir.join("upper.wing");
        std::fs::write(&upper, source.replace("model triangular\n", "model Triangular\n")).expect("write");
        let clash = Config::new().out_dir(&dir).quiet(true).file(&good).file(&upper).compile().expect_err("clash");
        assert!(matches!(clash, BuildError::OutputClash { .. }), "{clash}");
        assert!(clash.to_string().contains("differ only in case"), "{clash}");
        assert!(!dir.join("Triangular.rs").exists(), "nothing written");
        let missing = Config::new().out_dir(&dir).quiet(true).file(dir.join("nope.wing")).compile().expect_err("io");
        assert!(missing.to_string().contains("nope.wing"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_watched_directory_and_each_file_get_rerun_lines_and_a_new_file_becomes_a_module() {
        let dir = scratch("watch");
        let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/triangular.wing"))
            .expect("read");
        let line = |p: &Path| format!("cargo:rerun-if-changed={}", p.display());
        std::fs::write(dir.join("a.wing"), &text).expect("write");
        std::fs::write(dir.join("notes.txt"), "not a model").expect("write");
        let lines = Config::new().dir(&dir).expect("reads").cargo_lines();
        assert_eq!(lines, vec![line(&dir), line(&dir.join("a.wing"))]);
        // a new file in the watched directory: picked up with no other change
        std::fs::write(dir.join("b.wing"), text.replacen("model triangular", "model second", 1)).expect("write");
        let config = Config::new().dir(&dir).expect("reads");
        assert_eq!(config.cargo_lines(), vec![line(&dir), line(&dir.join("a.wing")), line(&dir.join("b.wing"))]);
        let out = dir.join("out");
        let written = config.out_dir(&out).quiet(true).registry(true).compile_and_list().expect("compiles");
        assert_eq!(written[0], out.join(REGISTRY_FILE));
        assert!(written.contains(&out.join("second.rs")) && written.contains(&out.join("triangular.rs")));
        let registry = std::fs::read_to_string(&written[0]).expect("registry");
        assert!(registry.contains("pub mod second {") && registry.contains("pub mod triangular {"), "{registry}");
        assert!(registry.contains(r#"&["second", "triangular"]"#), "names sorted: {registry}");
        assert!(registry.contains(r#""second" => Some(second::Params::default()"#), "{registry}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
