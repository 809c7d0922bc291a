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

/// Writes `bytes` to `path` atomically: to a temporary file in the same
/// directory, then renamed over `path`. Creates missing parent directories.
/// On failure the temporary file is removed and `path` is left as it was.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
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
    let result = (|| {
        let mut f = fs::File::create(&tmp).map_err(io_err(&tmp))?;
        f.write_all(bytes).map_err(io_err(&tmp))?;
        f.flush().map_err(io_err(&tmp))?;
        drop(f);
        fs::rename(&tmp, path).map_err(io_err(path))
    })();
    if result.is_err() {
        // Best effort: the error that matters is the one being returned.
        let _ = fs::remove_file(&tmp);
    }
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
mod tests {
    use super::*;
    use std::process::Command;

    fn header_text(bytes: &[u8]) -> String {
        let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        String::from_utf8(bytes[10..10 + len].to_vec()).unwrap()
    }

    #[test]
    fn npy_header_is_format_1_0_aligned() {
        for shape in [vec![], vec![5], vec![3, 4], vec![2, 3, 4], vec![1, 0]] {
            let n: usize = shape.iter().product();
            let data: Vec<f64> = (0..n).map(|i| i as f64).collect();
            let b = npy_f64_bytes(&shape, &data).unwrap();
            assert_eq!(&b[..8], b"\x93NUMPY\x01\x00");
            let h = header_text(&b);
            assert_eq!((10 + h.len()) % 64, 0, "{h:?}");
            assert!(h.ends_with('\n'));
            assert!(h.starts_with("{'descr': '<f8', 'fortran_order': False, 'shape': ("), "{h:?}");
            assert_eq!(b.len(), 10 + h.len() + 8 * n);
        }
        assert!(header_text(&npy_f64_bytes(&[7], &[0.0; 7]).unwrap()).contains("'shape': (7,)"));
        assert!(header_text(&npy_f64_bytes(&[], &[1.5]).unwrap()).contains("'shape': ()"));
        assert!(header_text(&npy_f64_bytes(&[2, 3], &[0.0; 6]).unwrap()).contains("'shape': (2, 3)"));
    }

    #[test]
    fn npy_round_trips_values_and_shape() {
        let data: Vec<f64> = (0..24).map(|i| (i as f64 - 7.3).powi(3) * 1e-7 + f64::EPSILON * i as f64).collect();
        let b = npy_f64_bytes(&[2, 3, 4], &data).unwrap();
        let a = parse_npy(&b).unwrap();
        assert_eq!(a.shape, vec![2, 3, 4]);
        assert_eq!(a.data, NpyData::F64(data.clone()));
        // Little-endian float64 right after the header, in C order.
        let first = 10 + header_text(&b).len();
        assert_eq!(&b[first..first + 8], &data[0].to_le_bytes());
        assert_eq!(&b[first + 8 * 5..first + 8 * 6], &data[5].to_le_bytes());

        let c: Vec<Complex64> = (0..6).map(|i| Complex64::new(i as f64, -0.5 * i as f64)).collect();
        let b = npy_c128_bytes(&[3, 2], &c).unwrap();
        assert!(header_text(&b).contains("'<c16'"));
        let a = parse_npy(&b).unwrap();
        assert_eq!(a.shape, vec![3, 2]);
        assert_eq!(a.data, NpyData::C128(c));
    }

    #[test]
    fn npy_rejects_shape_mismatch_and_garbage() {
        assert!(matches!(npy_f64_bytes(&[2, 3], &[0.0; 5]), Err(OutputError::Data(_))));
        assert!(matches!(npy_f64_bytes(&[usize::MAX, 3], &[0.0; 5]), Err(OutputError::Data(_))));
        assert!(parse_npy(b"not an npy file").is_err());
        let mut b = npy_f64_bytes(&[4], &[1.0, 2.0, 3.0, 4.0]).unwrap();
        b.pop();
        assert!(parse_npy(&b).is_err(), "truncated data must be rejected");
    }

    #[test]
    fn numpy_reads_what_we_write() {
        let has_numpy =
            Command::new("python3").args(["-c", "import numpy"]).output().map(|o| o.status.success()).unwrap_or(false);
        if !has_numpy {
            eprintln!("python3 with numpy not available: skipping the cross-check with numpy.load");
            return;
        }
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("a.npy");
        let c = dir.path().join("c.npy");
        let data: Vec<f64> = (0..12).map(|i| i as f64 * 0.25 - 1.0).collect();
        write_npy_f64(&f, &[3, 4], &data).unwrap();
        let cdata: Vec<Complex64> = (0..4).map(|i| Complex64::new(i as f64, 1.0 - i as f64)).collect();
        write_npy_c128(&c, &[4], &cdata).unwrap();
        let script = format!(
            "import numpy as np\n\
             a = np.load({f:?}); c = np.load({c:?})\n\
             assert a.shape == (3, 4) and a.dtype == np.float64, (a.shape, a.dtype)\n\
             assert (a == np.arange(12).reshape(3, 4) * 0.25 - 1.0).all()\n\
             assert c.dtype == np.complex128 and (c == np.arange(4) + 1j * (1 - np.arange(4))).all()\n\
             np.save({g:?}, np.arange(6.0).reshape(2, 3) / 3)\n",
            f = f.to_string_lossy(),
            c = c.to_string_lossy(),
            g = dir.path().join("g.npy").to_string_lossy(),
        );
        let out = Command::new("python3").args(["-c", &script]).output().unwrap();
        assert!(out.status.success(), "numpy check failed: {}", String::from_utf8_lossy(&out.stderr));
        let g = parse_npy(&fs::read(dir.path().join("g.npy")).unwrap()).unwrap();
        assert_eq!(g.shape, vec![2, 3]);
        assert_eq!(g.data, NpyData::F64((0..6).map(|i| i as f64 / 3.0).collect()));
    }

    #[test]
    fn csv_has_header_and_round_trips() {
        let t = Table::new()
            .column("omega [rad/s]", vec![0.2, 1.0, 1e-7])
            .column("gamma", vec![1.0 / 3.0, f64::NAN, f64::INFINITY])
            .column("a,b", vec![-2.5e20, 0.0, -0.0]);
        let s = t.to_csv().unwrap();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines[0], "omega [rad/s],gamma,\"a,b\"");
        assert_eq!(lines.len(), 4);
        assert_eq!(lines[2], "1,NaN,0");
        for (r, line) in lines[1..].iter().enumerate() {
            for (c, field) in line.split(',').enumerate() {
                let v: f64 = match field {
                    "NaN" => f64::NAN,
                    "Inf" => f64::INFINITY,
                    "-Inf" => f64::NEG_INFINITY,
                    f => f.parse().unwrap(),
                };
                let want = t.columns()[c].1[r];
                assert!(v == want || (v.is_nan() && want.is_nan()), "{field} vs {want}");
            }
        }
        let bad = Table::new().column("a", vec![1.0]).column("b", vec![1.0, 2.0]);
        assert!(matches!(bad.to_csv(), Err(OutputError::Data(m)) if m.contains("'b'")));
    }

    #[test]
    fn format_f64_round_trips() {
        for v in [0.1, 1.0 / 3.0, 1e-300, 123456.789, 9.99e14, 1e15, -4.2e-5, 5e-324, f64::MAX] {
            assert_eq!(format_f64(v).parse::<f64>().unwrap(), v, "{}", format_f64(v));
        }
        assert_eq!(format_f64(1e20), "1e20");
    }

    #[test]
    fn output_dir_writes_atomically_and_records() {
        let tmp = tempfile::tempdir().unwrap();
        let mut out = OutputDir::create(tmp.path().join("run/one")).unwrap();
        let j = out.write_json("sub/result.json", &serde_json::json!({"gamma": 1.5, "w": [4.0, 8.0]})).unwrap();
        out.write_csv("curve.csv", &Table::new().column("x", vec![1.0, 2.0])).unwrap();
        out.write_npy("a.npy", &[2], &[1.0, 2.0]).unwrap();
        out.write_text("report.md", "# hi\n").unwrap();
        out.write_text("report.md", "# hello\n").unwrap();
        let text = fs::read_to_string(&j).unwrap();
        assert!(text.ends_with("}\n") && text.contains("\"gamma\": 1.5"));
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["w"][1], 8.0);
        assert_eq!(fs::read_to_string(out.path("report.md")).unwrap(), "# hello\n");
        let rel: Vec<String> = out.relative_files().iter().map(|p| p.to_string_lossy().into_owned()).collect();
        assert_eq!(rel, ["sub/result.json", "curve.csv", "a.npy", "report.md"]);
        // No temporary files are left behind.
        let names: Vec<String> =
            fs::read_dir(out.root()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
    }

    #[test]
    fn failed_write_leaves_old_file_intact() {
        let tmp = tempfile::tempdir().unwrap();
        let mut out = OutputDir::create(tmp.path()).unwrap();
        out.write_npy("a.npy", &[2], &[1.0, 2.0]).unwrap();
        let before = fs::read(out.path("a.npy")).unwrap();
        // A shape error is found before anything touches the disk.
        assert!(out.write_npy("a.npy", &[3], &[1.0, 2.0]).is_err());
        // A rename onto a directory fails after the temporary file was written.
        fs::create_dir(out.path("dir.json")).unwrap();
        assert!(matches!(out.write_json("dir.json", &1.0), Err(OutputError::Io { .. })));
        assert_eq!(fs::read(out.path("a.npy")).unwrap(), before);
        let leftovers: Vec<_> = fs::read_dir(out.root())
            .unwrap()
            .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
        assert_eq!(out.files().len(), 1);
    }
}
