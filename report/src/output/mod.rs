//! Result files: NPY arrays, CSV tables, pretty JSON, all written atomically.
//!
//! Every writer renders the whole file in memory, writes it to a temporary file
//! in the destination directory and renames it into place, so that a run that
//! fails half-way never leaves a half-written file behind (a reader sees the old
//! file or the new one, nothing in between). [`OutputDir`] creates a result
//! directory and records every file written into it, for reports.
//!
//! Formats (the interchange formats for Python and MATLAB users):
//! - NPY format version 1.0, little-endian `float64` (`<f8`) or `complex128`
//!   (`<c16`), C order, any shape, as `numpy.load` reads it;
//! - CSV: a header row of column names, then one row per entry, numbers in the
//!   shortest form that reads back to the same `f64` (`NaN`, `Inf`, `-Inf` for
//!   non-finite values, which numpy, pandas and MATLAB all parse);
//! - JSON: `serde_json` pretty printing with a final newline.

use num_complex::Complex64;
use serde::Serialize;
use std::fmt;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// Why writing (or reading back) a result file failed.
#[derive(Debug)]
pub enum OutputError {
    /// An I/O error on `path`.
    Io {
        /// The file or directory concerned.
        path: PathBuf,
        /// The operating system's error.
        source: io::Error,
    },
    /// The data does not fit the format: a shape that does not match the number
    /// of values, columns of different lengths, a malformed NPY header, ...
    Data(String),
    /// A value could not be serialized to JSON.
    Json(serde_json::Error),
    /// A figure could not be drawn.
    Plot {
        /// The figure's file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OutputError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            OutputError::Data(message) => write!(f, "{message}"),
            OutputError::Json(e) => write!(f, "JSON serialization failed: {e}"),
            OutputError::Plot { path, message } => write!(f, "cannot draw {}: {message}", path.display()),
        }
    }
}

impl std::error::Error for OutputError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            OutputError::Io { source, .. } => Some(source),
            OutputError::Json(e) => Some(e),
            _ => None,
        }
    }
}

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io { path: path.to_path_buf(), source }
}

/// Distinguishes temporary files of concurrent writers in one process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// The temporary files and directories in use now, for [`remove_temporaries`].
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Records a temporary file or directory in use (until [`forget_temporary`]), so that an
/// interrupted process can remove it.
pub fn register_temporary(path: &Path) {
    TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner()).push(path.to_path_buf());
}

/// The temporary `path` is renamed into place or removed: no longer [`remove_temporaries`]'.
pub fn forget_temporary(path: &Path) {
    let mut t = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(i) = t.iter().position(|p| p == path) {
        t.swap_remove(i);
    }
}

/// Removes every temporary file and directory in use. The command line calls it from its
/// Ctrl-C handler just before it exits, so an interrupted run leaves no temporaries behind
/// (result files are written to a temporary name and renamed, so none is half-written).
pub fn remove_temporaries() {
    let paths = std::mem::take(&mut *TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner()));
    for p in paths {
        // best effort: the process is ending, and a path already renamed is gone anyway
        if p.is_dir() {
            let _ = fs::remove_dir_all(&p);
        } else {
            let _ = fs::remove_file(&p);
        }
    }
}

/// Writes `bytes` to `path` atomically: to a temporary file in the same
/// directory, then renamed over `path`. Creates missing parent directories.
/// On failure the temporary file is removed and `path` is left as it was. A symbolic
/// link is followed, and a replaced file keeps its permissions.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    // a symbolic link is followed (the file it names is replaced, the link kept), and the
    // replaced file's permissions are kept
    let resolved = fs::canonicalize(path).ok().filter(|_| fs::symlink_metadata(path).is_ok_and(|m| m.is_symlink()));
    let path = resolved.as_deref().unwrap_or(path);
    let permissions = fs::metadata(path).ok().map(|m| m.permissions());
    let file_name = path
        .file_name()
        .ok_or_else(|| OutputError::Data(format!("{}: not a file name", path.display())))?
        .to_string_lossy()
        .into_owned();
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&dir).map_err(io_err(&dir))?;
    // Same directory as the target, so that the rename stays on one file system
    // (a rename across file systems is a copy, not atomic).
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{file_name}.{}.{n}.tmp", std::process::id()));
    register_temporary(&tmp);
    let result = (|| {
        let mut f = fs::File::create(&tmp).map_err(io_err(&tmp))?;
        f.write_all(bytes).map_err(io_err(&tmp))?;
        f.flush().map_err(io_err(&tmp))?;
        drop(f);
        if let Some(p) = &permissions {
            fs::set_permissions(&tmp, p.clone()).map_err(io_err(&tmp))?;
        }
        fs::rename(&tmp, path).map_err(io_err(path))
    })();
    if result.is_err() {
        // Best effort: the error that matters is the one being returned.
        let _ = fs::remove_file(&tmp);
    }
    forget_temporary(&tmp);
    result
}

// ---------------------------------------------------------------------------
// NPY

const NPY_MAGIC: &[u8] = b"\x93NUMPY";

/// The NPY 1.0 header for `descr` and `shape`, padded so that the data starts at
/// a multiple of 64 bytes (what numpy itself writes).
fn npy_header(descr: &str, shape: &[usize]) -> Result<Vec<u8>, OutputError> {
    let dims = match shape.len() {
        0 => String::new(),
        1 => format!("{},", shape[0]),
        _ => shape.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", "),
    };
    let mut dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': ({dims}), }}");
    // 10 = magic (6) + version (2) + header length (2); the dict ends with '\n'.
    let unpadded = 10 + dict.len() + 1;
    dict.push_str(&" ".repeat((64 - unpadded % 64) % 64));
    dict.push('\n');
    let len = u16::try_from(dict.len())
        .map_err(|_| OutputError::Data(format!("NPY header too long for format 1.0 (shape {shape:?})")))?;
    let mut out = Vec::with_capacity(10 + dict.len());
    out.extend_from_slice(NPY_MAGIC);
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    Ok(out)
}

fn check_shape(shape: &[usize], len: usize) -> Result<(), OutputError> {
    let count = shape.iter().try_fold(1usize, |acc, &d| acc.checked_mul(d));
    if count != Some(len) {
        return Err(OutputError::Data(format!("NPY shape {shape:?} does not hold {len} values")));
    }
    Ok(())
}

/// The bytes of an NPY 1.0 file holding `data` as a `float64` array of the given
/// `shape`, C order (last index fastest). `shape = []` is a scalar.
pub fn npy_f64_bytes(shape: &[usize], data: &[f64]) -> Result<Vec<u8>, OutputError> {
    check_shape(shape, data.len())?;
    let mut out = npy_header("<f8", shape)?;
    out.reserve(8 * data.len());
    for v in data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    Ok(out)
}

/// The bytes of an NPY 1.0 file holding `data` as a `complex128` array (real
/// and imaginary part of each entry in turn), C order.
pub fn npy_c128_bytes(shape: &[usize], data: &[Complex64]) -> Result<Vec<u8>, OutputError> {
    check_shape(shape, data.len())?;
    let mut out = npy_header("<c16", shape)?;
    out.reserve(16 * data.len());
    for v in data {
        out.extend_from_slice(&v.re.to_le_bytes());
        out.extend_from_slice(&v.im.to_le_bytes());
    }
    Ok(out)
}

/// Writes a `float64` NPY file atomically; see [`npy_f64_bytes`].
pub fn write_npy_f64(path: &Path, shape: &[usize], data: &[f64]) -> Result<(), OutputError> {
    write_atomic(path, &npy_f64_bytes(shape, data)?)
}

/// Writes a `complex128` NPY file atomically; see [`npy_c128_bytes`].
pub fn write_npy_c128(path: &Path, shape: &[usize], data: &[Complex64]) -> Result<(), OutputError> {
    write_atomic(path, &npy_c128_bytes(shape, data)?)
}

/// The element type of an NPY array read by [`parse_npy`].
#[derive(Clone, Debug, PartialEq)]
pub enum NpyData {
    /// `<f8`.
    F64(Vec<f64>),
    /// `<c16`.
    C128(Vec<Complex64>),
}

/// An NPY array read back: its shape and its values in C order.
#[derive(Clone, Debug, PartialEq)]
pub struct NpyArray {
    /// The shape; empty for a scalar.
    pub shape: Vec<usize>,
    /// The values, last index fastest.
    pub data: NpyData,
}

fn npy_bad(msg: &str) -> OutputError {
    OutputError::Data(format!("not an NPY file this reader supports: {msg}"))
}

/// The value of `'key': ...` in an NPY header dictionary, up to the next top-level comma or brace.
fn header_field<'a>(header: &'a str, key: &str) -> Result<&'a str, OutputError> {
    let pat = format!("'{key}':");
    let start = header.find(&pat).ok_or_else(|| npy_bad(&format!("no '{key}' in header")))? + pat.len();
    let rest = header[start..].trim_start();
    let end = if rest.starts_with('(') { rest.find(')').map(|i| i + 1) } else { rest.find([',', '}']) }
        .ok_or_else(|| npy_bad(&format!("unterminated '{key}'")))?;
    Ok(rest[..end].trim())
}

/// Parses an NPY file (format 1.0 or 2.0) of little-endian `float64` or
/// `complex128` in C order: the reader matching [`npy_f64_bytes`] and
/// [`npy_c128_bytes`], for tests and for loading arrays written by numpy.
pub fn parse_npy(bytes: &[u8]) -> Result<NpyArray, OutputError> {
    if bytes.len() < 10 || &bytes[..6] != NPY_MAGIC {
        return Err(npy_bad("bad magic"));
    }
    let (header_len, header_start) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        2 | 3 if bytes.len() >= 12 => (u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize, 12),
        v => return Err(npy_bad(&format!("version {v}"))),
    };
    let data_start = header_start + header_len;
    let header = bytes.get(header_start..data_start).ok_or_else(|| npy_bad("truncated header"))?;
    let header = std::str::from_utf8(header).map_err(|_| npy_bad("header is not text"))?;
    let descr = header_field(header, "descr")?.trim_matches(|c| c == '\'' || c == '"');
    if header_field(header, "fortran_order")? != "False" {
        return Err(npy_bad("Fortran order"));
    }
    let shape_text = header_field(header, "shape")?;
    let shape = shape_text
        .trim_start_matches('(')
        .trim_end_matches(')')
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.trim_end_matches('L').parse::<usize>().map_err(|_| npy_bad(&format!("shape {shape_text}"))))
        .collect::<Result<Vec<_>, _>>()?;
    let count =
        shape.iter().try_fold(1usize, |acc, &d| acc.checked_mul(d)).ok_or_else(|| npy_bad("shape overflows"))?;
    let body = &bytes[data_start..];
    let f64_at = |i: usize| {
        let mut b = [0u8; 8];
        b.copy_from_slice(&body[8 * i..8 * i + 8]);
        f64::from_le_bytes(b)
    };
    let data = match descr {
        "<f8" => {
            if body.len() != 8 * count {
                return Err(npy_bad(&format!("{} data bytes for {count} float64", body.len())));
            }
            NpyData::F64((0..count).map(f64_at).collect())
        }
        "<c16" => {
            if body.len() != 16 * count {
                return Err(npy_bad(&format!("{} data bytes for {count} complex128", body.len())));
            }
            NpyData::C128((0..count).map(|i| Complex64::new(f64_at(2 * i), f64_at(2 * i + 1))).collect())
        }
        other => return Err(npy_bad(&format!("dtype {other}"))),
    };
    Ok(NpyArray { shape, data })
}

// ---------------------------------------------------------------------------
// CSV

/// Formats `v` so that it reads back to the same `f64`: plain decimal for
/// moderate magnitudes, exponent form otherwise; `NaN`, `Inf`, `-Inf`.
pub fn format_f64(v: f64) -> String {
    if v.is_nan() {
        "NaN".into()
    } else if v.is_infinite() {
        if v > 0.0 { "Inf" } else { "-Inf" }.into()
    } else if v == 0.0 || (1e-4..1e15).contains(&v.abs()) {
        // Rust's Display is the shortest representation that round-trips.
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn csv_field(name: &str) -> String {
    if name.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", name.replace('"', "\"\""))
    } else {
        name.to_string()
    }
}

/// A table of named `f64` columns of equal length, written as CSV with a header row.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    columns: Vec<(String, Vec<f64>)>,
}

impl Table {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a column (builder form).
    pub fn column(mut self, name: impl Into<String>, values: impl Into<Vec<f64>>) -> Self {
        self.push(name, values);
        self
    }

    /// Appends a column.
    pub fn push(&mut self, name: impl Into<String>, values: impl Into<Vec<f64>>) {
        self.columns.push((name.into(), values.into()));
    }

    /// The columns, in order, as (name, values).
    pub fn columns(&self) -> &[(String, Vec<f64>)] {
        &self.columns
    }

    /// Number of rows (the length of the first column; 0 without columns).
    pub fn n_rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.1.len())
    }

    /// The CSV text: a header row, then one line per row, `\n` line ends.
    /// Fails when the columns have different lengths.
    pub fn to_csv(&self) -> Result<String, OutputError> {
        let n = self.n_rows();
        if let Some((name, v)) = self.columns.iter().find(|c| c.1.len() != n) {
            return Err(OutputError::Data(format!(
                "CSV column '{name}' has {} rows, column '{}' has {n}",
                v.len(),
                self.columns[0].0
            )));
        }
        let mut out = self.columns.iter().map(|c| csv_field(&c.0)).collect::<Vec<_>>().join(",");
        out.push('\n');
        for r in 0..n {
            let row: Vec<String> = self.columns.iter().map(|c| format_f64(c.1[r])).collect();
            out.push_str(&row.join(","));
            out.push('\n');
        }
        Ok(out)
    }
}

/// Writes `table` as CSV atomically; see [`Table::to_csv`].
pub fn write_csv(path: &Path, table: &Table) -> Result<(), OutputError> {
    write_atomic(path, table.to_csv()?.as_bytes())
}

// ---------------------------------------------------------------------------
// JSON

/// The pretty-printed JSON text of `value`, with a final newline. serde_json
/// writes non-finite floats as `null`.
pub fn json_string<T: Serialize + ?Sized>(value: &T) -> Result<String, OutputError> {
    let mut s = serde_json::to_string_pretty(value).map_err(OutputError::Json)?;
    s.push('\n');
    Ok(s)
}

/// Writes `value` as pretty JSON atomically.
pub fn write_json<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<(), OutputError> {
    write_atomic(path, json_string(value)?.as_bytes())
}

// ---------------------------------------------------------------------------
// Result directory

/// A result directory: creates it, writes files into it atomically and keeps
/// the list of files written (in order, each once), for reports and summaries.
///
/// File names are relative to the directory and may contain subdirectories
/// (`"w4/gait.json"`), which are created as needed.
#[derive(Clone, Debug)]
pub struct OutputDir {
    root: PathBuf,
    written: Vec<PathBuf>,
}

impl OutputDir {
    /// Creates the directory `root` (and its parents) if missing.
    pub fn create(root: impl Into<PathBuf>) -> Result<Self, OutputError> {
        let root = root.into();
        // the common mistake, named: an output directory given as an existing file
        if root.exists() && !root.is_dir() {
            return Err(OutputError::Data(format!(
                "`{}` is a file, not a directory: an output is a directory of files (choose another path)",
                root.display()
            )));
        }
        fs::create_dir_all(&root).map_err(io_err(&root))?;
        Ok(Self { root, written: Vec::new() })
    }

    /// The directory.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The path of `name` inside the directory (nothing is written). Pass it
    /// (without extension) as the stem of a [`crate::plot`] figure, then
    /// [`OutputDir::record`] the files the figure returns.
    pub fn path(&self, name: &str) -> PathBuf {
        self.root.join(name)
    }

    /// Removes `name` if an earlier run left it (nothing when it is absent). A run that
    /// rewrites a directory removes its manifest first and writes it last, so a run cut
    /// short leaves no manifest beside a mix of old and new files.
    pub fn remove_earlier(&self, name: &str) -> Result<(), OutputError> {
        let path = self.path(name);
        match fs::remove_file(&path) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => Err(OutputError::Io { path, source: e }),
            _ => Ok(()),
        }
    }

    /// Removes each of `owned` (names a run of this kind may write) that this run has not
    /// written or recorded, so a file an earlier run left (a figure this run does not draw)
    /// is not taken for part of this result. Call it just before the manifest.
    pub fn remove_unwritten(&self, owned: &[&str]) -> Result<(), OutputError> {
        for name in owned {
            if !self.written.contains(&self.path(name)) {
                self.remove_earlier(name)?;
            }
        }
        Ok(())
    }

    /// Removes every file this run has written or recorded (after a failure, so that no
    /// part of an unfinished result stays); a file already gone is no error.
    pub fn remove_written(&mut self) {
        for path in self.written.drain(..) {
            let _ = fs::remove_file(path);
        }
    }

    /// Records a file written by other means (a figure), once.
    pub fn record(&mut self, path: impl Into<PathBuf>) {
        let path = path.into();
        if !self.written.contains(&path) {
            self.written.push(path);
        }
    }

    /// Records several files; see [`OutputDir::record`].
    pub fn record_all<I: IntoIterator<Item = PathBuf>>(&mut self, paths: I) {
        for p in paths {
            self.record(p);
        }
    }

    /// Every file written or recorded so far, in order, as full paths.
    pub fn files(&self) -> &[PathBuf] {
        &self.written
    }

    /// The same list relative to the directory (for links in a report).
    pub fn relative_files(&self) -> Vec<PathBuf> {
        self.written.iter().map(|p| p.strip_prefix(&self.root).map_or_else(|_| p.clone(), Path::to_path_buf)).collect()
    }

    /// Writes raw bytes to `name`; returns the full path.
    pub fn write_bytes(&mut self, name: &str, bytes: &[u8]) -> Result<PathBuf, OutputError> {
        let path = self.path(name);
        write_atomic(&path, bytes)?;
        self.record(path.clone());
        Ok(path)
    }

    /// Writes text (Markdown, HTML, ...) to `name`.
    pub fn write_text(&mut self, name: &str, text: &str) -> Result<PathBuf, OutputError> {
        self.write_bytes(name, text.as_bytes())
    }

    /// Writes `value` as pretty JSON to `name`.
    pub fn write_json<T: Serialize + ?Sized>(&mut self, name: &str, value: &T) -> Result<PathBuf, OutputError> {
        self.write_bytes(name, json_string(value)?.as_bytes())
    }

    /// Writes `table` as CSV to `name`.
    pub fn write_csv(&mut self, name: &str, table: &Table) -> Result<PathBuf, OutputError> {
        self.write_bytes(name, table.to_csv()?.as_bytes())
    }

    /// Writes a `float64` NPY array of the given shape (C order) to `name`.
    pub fn write_npy(&mut self, name: &str, shape: &[usize], data: &[f64]) -> Result<PathBuf, OutputError> {
        self.write_bytes(name, &npy_f64_bytes(shape, data)?)
    }

    /// Writes a `complex128` NPY array of the given shape (C order) to `name`.
    pub fn write_npy_complex(
        &mut self,
        name: &str,
        shape: &[usize],
        data: &[Complex64],
    ) -> Result<PathBuf, OutputError> {
        self.write_bytes(name, &npy_c128_bytes(shape, data)?)
    }
}

#[cfg(test)]
mod tests;
