//! Byte offsets <-> LSP positions (0-based line, UTF-16 code units, the protocol's default).
//!
//! The protocol breaks lines at `\n`, `\r\n` and a lone `\r`; none of them is a
//! character of the line it ends.

use lsp_types::{Position, Range};
use wing_dsl::model::Span;

/// Where each line of a text starts.
#[derive(Clone, Debug)]
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    /// The index of `text`.
    pub fn new(text: &str) -> Self {
        let bytes = text.as_bytes();
        let mut starts = vec![0];
        for (i, &b) in bytes.iter().enumerate() {
            // a `\r` before a `\n` is half of a CRLF: the `\n` ends that line
            let breaks = b == b'\n' || (b == b'\r' && bytes.get(i + 1) != Some(&b'\n'));
            if breaks {
                starts.push(i + 1);
            }
        }
        LineIndex { starts }
    }

    /// The position of byte `offset` (clamped to the text and to a character boundary).
    pub fn position(&self, text: &str, offset: usize) -> Position {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.starts.partition_point(|&s| s <= offset) - 1;
        // an offset at a line break (either byte of a CRLF) is the end of its line
        let offset = offset.min(self.line_end(text, line));
        let col: usize = text[self.starts[line]..offset].chars().map(char::len_utf16).sum();
        Position { line: line as u32, character: col as u32 }
    }

    /// The byte offset of a position (clamped to its line, and to the text).
    pub fn offset(&self, text: &str, pos: Position) -> usize {
        let Some(&start) = self.starts.get(pos.line as usize) else { return text.len() };
        let end = self.line_end(text, pos.line as usize);
        let mut units = 0usize;
        for (i, c) in text[start..end].char_indices() {
            if units >= pos.character as usize {
                return start + i;
            }
            units += c.len_utf16();
        }
        end
    }

    /// Where line `line` (which exists) ends: before its line break (`\n`, `\r\n` or
    /// `\r`), which the protocol does not count as a character of the line.
    fn line_end(&self, text: &str, line: usize) -> usize {
        let Some(&next) = self.starts.get(line + 1) else { return text.len() };
        let bytes = text.as_bytes();
        // `next` follows a break byte; a `\n` may have a `\r` before it on the same line
        let end = next - 1;
        let crlf = bytes[end] == b'\n' && end > self.starts[line] && bytes[end - 1] == b'\r';
        if crlf {
            end - 1
        } else {
            end
        }
    }

    /// The range of a span.
    pub fn range(&self, text: &str, span: Span) -> Range {
        Range { start: self.position(text, span.start), end: self.position(text, span.end.max(span.start)) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_and_positions_round_trip_with_utf16() {
        let text = "ab\n# é😀x\nlast";
        let idx = LineIndex::new(text);
        for off in [0, 1, 2, 3, 5, text.find('x').unwrap_or(0), text.len()] {
            let p = idx.position(text, off);
            assert_eq!(idx.offset(text, p), off, "{off} -> {p:?}");
        }
        let x = idx.position(text, text.find('x').unwrap_or(0));
        assert_eq!(x, Position { line: 1, character: 5 }, "é is one unit, 😀 two");
        assert_eq!(idx.offset(text, Position { line: 9, character: 0 }), text.len());
        assert_eq!(idx.offset(text, Position { line: 0, character: 99 }), 2);
    }

    #[test]
    fn a_crlf_line_ends_before_its_carriage_return() {
        let text = "ab\r\ncd\r\n";
        let idx = LineIndex::new(text);
        // past the end of a line is its end, before the `\r`: an insert there keeps the CRLF
        assert_eq!(idx.offset(text, Position { line: 0, character: 99 }), 2);
        assert_eq!(idx.offset(text, Position { line: 1, character: 2 }), 6);
        // a span ending at the `\r` or at the `\n` ends at the line's last character
        for off in [2, 3] {
            assert_eq!(idx.position(text, off), Position { line: 0, character: 2 }, "{off}");
        }
        assert_eq!(idx.position(text, 4), Position { line: 1, character: 0 });
        assert_eq!(idx.position(text, text.len()), Position { line: 2, character: 0 });
        // a lone `\r` breaks the line too
        let lone = "a\rb\n\r\rc";
        let idx = LineIndex::new(lone);
        assert_eq!(idx.position(lone, 1), Position { line: 0, character: 1 });
        assert_eq!(idx.position(lone, 2), Position { line: 1, character: 0 });
        assert_eq!(idx.position(lone, 3), Position { line: 1, character: 1 });
        assert_eq!(idx.position(lone, 5), Position { line: 3, character: 0 });
        assert_eq!(idx.position(lone, 6), Position { line: 4, character: 0 });
        assert_eq!(idx.offset(lone, Position { line: 0, character: 9 }), 1);
        assert_eq!(idx.offset(lone, Position { line: 2, character: 9 }), 4);
        assert_eq!(idx.offset(lone, Position { line: 4, character: 1 }), 7);
    }
}
