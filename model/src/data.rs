//! The constant-data file of a large generated module (docs/generated-code.md#data-files).
//!
//! Compilers are slow on big array initializers: rustc takes minutes and gcc tens of
//! seconds for the millions of numbers of a refined model, all of it constant. Above a
//! size, the emitters therefore write those numbers into a little-endian binary file
//! beside the code, which the code embeds (`include_bytes!` in Rust) and decodes once on
//! first use. This module is both ends of that format, so the writer (the compiler) and
//! the reader (the generated code) cannot disagree.
//!
//! Layout: the 8-byte magic [`MAGIC`], the payload length in bytes (u64), the FNV-1a 64
//! hash of the payload (u64), then the payload: sections of 8-byte little-endian words,
//! `f64` or `u64`, addressed by `(first word, word count)`. An absent optional index is
//! [`NONE`].

/// First bytes of every data file (the digit is the layout version).
pub const MAGIC: [u8; 8] = *b"WINGDAT1";

/// Bytes before the payload: magic, payload length, payload hash.
pub const HEADER_LEN: usize = 24;

/// The word that stands for `None` in a section of optional indices.
pub const NONE: u64 = u64::MAX;

/// Why a data file cannot be used with the code that embeds it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DataError(pub String);

impl std::fmt::Display for DataError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for DataError {}

/// Where a section sits in the payload, in 8-byte words.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Section {
    /// Index of its first word.
    pub start: usize,
    /// Number of words.
    pub len: usize,
}

/// FNV-1a 64 of `bytes` (the hash the file's header records).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Collects sections and writes the file.
#[derive(Clone, Debug, Default)]
pub struct DataBuilder {
    payload: Vec<u8>,
}

impl DataBuilder {
    /// An empty file.
    pub fn new() -> Self {
        DataBuilder::default()
    }

    fn next_word(&self) -> usize {
        self.payload.len() / 8
    }

    /// Appends `values` as `f64` words.
    pub fn f64s(&mut self, values: &[f64]) -> Section {
        let start = self.next_word();
        for v in values {
            self.payload.extend_from_slice(&v.to_le_bytes());
        }
        Section { start, len: values.len() }
    }

    /// Appends `values` as `u64` words.
    pub fn usizes(&mut self, values: &[usize]) -> Section {
        let start = self.next_word();
        for &v in values {
            self.payload.extend_from_slice(&(v as u64).to_le_bytes());
        }
        Section { start, len: values.len() }
    }

    /// Appends optional indices, `None` as [`NONE`].
    pub fn options(&mut self, values: &[Option<usize>]) -> Section {
        let start = self.next_word();
        for v in values {
            let w = v.map_or(NONE, |i| i as u64);
            self.payload.extend_from_slice(&w.to_le_bytes());
        }
        Section { start, len: values.len() }
    }

    /// The hash of the payload so far (what [`DataBuilder::finish`] records).
    pub fn hash(&self) -> u64 {
        fnv1a(&self.payload)
    }

    /// The whole file: header and payload.
    pub fn finish(self) -> Vec<u8> {
        let mut out = Vec::with_capacity(HEADER_LEN + self.payload.len());
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&(self.payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&fnv1a(&self.payload).to_le_bytes());
        out.extend_from_slice(&self.payload);
        out
    }
}

fn header_u64(bytes: &[u8], at: usize) -> u64 {
    let mut w = [0u8; 8];
    w.copy_from_slice(&bytes[at..at + 8]);
    u64::from_le_bytes(w)
}

/// Checks that `bytes` is a whole data file whose payload hashes to `expected`.
pub fn verify(bytes: &[u8], expected: u64) -> Result<(), DataError> {
    if bytes.len() < HEADER_LEN || bytes[..8] != MAGIC {
        return Err(DataError("the embedded data file is not a wingc data file (bad magic)".into()));
    }
    let len = header_u64(bytes, 8);
    if len != (bytes.len() - HEADER_LEN) as u64 {
        return Err(DataError(format!(
            "the embedded data file is truncated or padded: its header says {len} payload bytes, it has {}",
            bytes.len() - HEADER_LEN
        )));
    }
    let recorded = header_u64(bytes, 16);
    let actual = fnv1a(&bytes[HEADER_LEN..]);
    if recorded != actual || actual != expected {
        return Err(DataError(format!(
            "the embedded data file does not belong to this generated module (hash {actual:016x}, expected \
             {expected:016x}): regenerate the module and its data file together from the .wing source"
        )));
    }
    Ok(())
}

fn words(bytes: &[u8], s: Section) -> impl Iterator<Item = [u8; 8]> + '_ {
    let from = HEADER_LEN + 8 * s.start;
    let to = from + 8 * s.len;
    // the generated code checks the file's length at compile time and its hash before
    // any read, so a section out of range is a corrupted build, not an input error
    let slice = bytes.get(from..to).unwrap_or_else(|| panic!("wingc data section {s:?} is out of range"));
    slice.chunks_exact(8).map(|c| {
        let mut w = [0u8; 8];
        w.copy_from_slice(c);
        w
    })
}

/// The `f64` section `s` of the file `bytes`.
pub fn f64s(bytes: &[u8], s: Section) -> Vec<f64> {
    words(bytes, s).map(f64::from_le_bytes).collect()
}

/// The `u64` section `s` of the file `bytes`, as indices.
pub fn usizes(bytes: &[u8], s: Section) -> Vec<usize> {
    words(bytes, s).map(|w| u64::from_le_bytes(w) as usize).collect()
}

/// The optional-index section `s` of the file `bytes`.
pub fn options(bytes: &[u8], s: Section) -> Vec<Option<usize>> {
    words(bytes, s)
        .map(|w| match u64::from_le_bytes(w) {
            NONE => None,
            i => Some(i as usize),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sections_read_back_exactly() {
        let mut b = DataBuilder::new();
        let x = [1.5, -0.0, f64::MIN_POSITIVE, 1e300, f64::NAN];
        let sx = b.f64s(&x);
        let si = b.usizes(&[0, 7, usize::MAX >> 1]);
        let so = b.options(&[None, Some(3)]);
        let hash = b.hash();
        let file = b.finish();
        verify(&file, hash).expect("a fresh file verifies");
        let back = f64s(&file, sx);
        assert_eq!(
            back.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            x.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        assert_eq!(usizes(&file, si), vec![0, 7, usize::MAX >> 1]);
        assert_eq!(options(&file, so), vec![None, Some(3)]);
    }

    #[test]
    fn a_changed_truncated_or_foreign_file_is_refused() {
        let mut b = DataBuilder::new();
        b.f64s(&[1.0, 2.0]);
        let hash = b.hash();
        let file = b.finish();
        let mut flipped = file.clone();
        flipped[HEADER_LEN + 3] ^= 1;
        assert!(verify(&flipped, hash).unwrap_err().0.contains("does not belong"));
        assert!(verify(&file[..file.len() - 1], hash).unwrap_err().0.contains("truncated"));
        assert!(verify(&file, hash ^ 1).is_err());
        assert!(verify(b"not a file at all, longer than a header", hash).unwrap_err().0.contains("magic"));
        assert!(verify(b"", hash).is_err());
    }
}
