//! Reading a text file that wingc takes as input (a model, a sweep file, a gait): at most a
//! bounded number of bytes, so that a device such as `/dev/zero` or a huge file is refused
//! before it fills memory, and UTF-8 checked with the place of the first bad byte.

use std::io::Read;
use std::path::Path;

/// The most bytes of a result file wingc reads back (gait.json, schedule.json, plant.json):
/// far above any model's (a gait of 10^5 masses is some tens of MB).
pub const MAX_RESULT_BYTES: usize = 1 << 30;

/// Why a text file could not be taken.
#[derive(Debug)]
pub enum ReadError {
    /// The file could not be opened or read.
    Io(std::io::Error),
    /// It holds more than `limit` bytes.
    TooLarge {
        /// The most bytes taken.
        limit: usize,
    },
    /// It is not UTF-8: `text` is its content with the bad bytes replaced, `at` the byte
    /// offset of the first bad one (the same in `text`).
    NotUtf8 {
        /// The content, with U+FFFD for each bad sequence.
        text: String,
        /// Byte offset of the first bad byte.
        at: usize,
    },
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadError::Io(e) => write!(f, "{e}"),
            ReadError::TooLarge { limit } => {
                write!(f, "it holds more than {limit} bytes, the most taken (is it the right file?)")
            }
            ReadError::NotUtf8 { text, at } => {
                let (line, column) = line_column(text, *at);
                write!(
                    f,
                    "it is not UTF-8 text: the byte at line {line}, column {column} is not valid (save it as UTF-8)"
                )
            }
        }
    }
}

impl std::error::Error for ReadError {}

impl From<ReadError> for std::io::Error {
    fn from(e: ReadError) -> Self {
        match e {
            ReadError::Io(e) => e,
            other => std::io::Error::new(std::io::ErrorKind::InvalidData, other.to_string()),
        }
    }
}

/// The 1-based line and column (in characters) of byte offset `at` of `text`.
pub fn line_column(text: &str, at: usize) -> (usize, usize) {
    let mut end = at.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The bytes of `path`, at most `limit` of them.
pub fn read_bounded(path: &Path, limit: usize) -> Result<Vec<u8>, ReadError> {
    let file = std::fs::File::open(path).map_err(ReadError::Io)?;
    let mut bytes = Vec::new();
    file.take(limit as u64 + 1).read_to_end(&mut bytes).map_err(ReadError::Io)?;
    if bytes.len() > limit {
        return Err(ReadError::TooLarge { limit });
    }
    Ok(bytes)
}

/// The UTF-8 text of `path`, at most `limit` bytes of it.
pub fn read_text(path: &Path, limit: usize) -> Result<String, ReadError> {
    let bytes = read_bounded(path, limit)?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        ReadError::NotUtf8 { text: String::from_utf8_lossy(e.as_bytes()).into_owned(), at }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_past_the_limit_and_a_bad_byte_are_refused_with_their_place() {
        let dir = std::env::temp_dir().join(format!("wing-dsl-read-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let big = dir.join("big.wing");
        std::fs::write(&big, vec![b' '; 101]).expect("write");
        assert!(matches!(read_text(&big, 100), Err(ReadError::TooLarge { limit: 100 })));
        assert_eq!(read_text(&big, 101).expect("fits").len(), 101);
        let bad = dir.join("bad.wing");
        std::fs::write(&bad, b"model m\nparam a = 1\xff\n").expect("write");
        let e = read_text(&bad, 100).expect_err("not UTF-8");
        assert!(e.to_string().contains("line 2, column 12"), "{e}");
        assert!(matches!(read_text(&dir.join("none.wing"), 100), Err(ReadError::Io(_))));
        // a device that never ends is cut at the limit
        if Path::new("/dev/zero").exists() {
            assert!(matches!(read_bounded(Path::new("/dev/zero"), 1 << 20), Err(ReadError::TooLarge { .. })));
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
