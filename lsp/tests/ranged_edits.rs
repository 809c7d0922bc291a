//! Ranged edits on a CRLF text with characters outside ASCII and outside the BMP land
//! where the protocol says: after a sequence of them the server's text is the client's,
//! which formatting shows (it answers with the canonical layout of the server's text).

mod support;

use serde_json::json;
use support::{model, Client};
use wing_testkit::Rng;

/// The byte offset of an LSP position by the protocol's own rules, written independently
/// of the server: lines end at `\n`, `\r\n` or `\r`; a character is a UTF-16 code unit;
/// past a line's end is its end; past the last line is the end of the text.
fn offset(text: &str, line: usize, character: usize) -> usize {
    let mut start = 0;
    for _ in 0..line {
        let Some(i) = text[start..].find(['\n', '\r']) else { return text.len() };
        let brk = start + i;
        start = if text[brk..].starts_with("\r\n") { brk + 2 } else { brk + 1 };
    }
    let end = text[start..].find(['\n', '\r']).map_or(text.len(), |i| start + i);
    let mut units = 0;
    for (i, c) in text[start..end].char_indices() {
        if units >= character {
            return start + i;
        }
        units += c.len_utf16();
    }
    end
}

/// The text of line `line` (without its break), by the same rules.
fn line_text(text: &str, line: usize) -> &str {
    let start = offset(text, line, 0);
    let end = text[start..].find(['\n', '\r']).map_or(text.len(), |i| start + i);
    &text[start..end]
}

#[test]
fn ranged_edits_on_crlf_and_non_ascii_text_keep_the_client_and_server_texts_equal() {
    let mut text = model("triangular").replace('\n', "\r\n");
    let lines = text.lines().count();
    let mut rng = Rng::new(5);
    let mut c = Client::start();
    c.open("e.wing", &text);
    let uri = support::uri("e.wing");
    for step in 0..120u32 {
        let line = (rng.next_u64() % lines as u64) as usize;
        let visible: usize = line_text(&text, line).chars().map(char::len_utf16).sum();
        let (range, insert) = match step % 3 {
            // a comment past the line's end (the client asks for character 999)
            0 => (((line, 999), (line, 999)), " # é😀 note".to_string()),
            // a comment line of its own before the line
            1 => (((line, 0), (line, 0)), "# 😀 é\r\n".to_string()),
            // a trailing comment removed again, counted in UTF-16 units
            _ => match line_text(&text, line).find(" # é😀 note") {
                Some(at) => {
                    let from = line_text(&text, line)[..at].chars().map(char::len_utf16).sum();
                    (((line, from), (line, visible)), String::new())
                }
                None => (((line, visible), (line, visible)), " # é".to_string()),
            },
        };
        let ((l0, c0), (l1, c1)) = range;
        let (start, end) = (offset(&text, l0, c0), offset(&text, l1, c1));
        text.replace_range(start..end, &insert);
        let change = json!({
            "range": { "start": { "line": l0, "character": c0 }, "end": { "line": l1, "character": c1 } },
            "text": insert
        });
        c.notify(
            "textDocument/didChange",
            json!({ "textDocument": { "uri": uri, "version": step + 2 }, "contentChanges": [change] }),
        );
    }
    assert!(!text.contains("\r ") && !text.replace("\r\n", "").contains('\r'), "the edits keep every CRLF whole");
    let expected = wing_dsl::format::format_source("e.wing", &text).expect("the edited text still parses");
    assert_ne!(expected, text, "the canonical layout uses LF, so formatting has an edit to give");
    let p = json!({ "textDocument": { "uri": uri }, "options": { "tabSize": 2, "insertSpaces": true } });
    let edits = c.request("textDocument/formatting", p);
    let edits = edits.as_array().expect("a list of edits");
    assert_eq!(edits.len(), 1, "{edits:?}");
    assert_eq!(edits[0]["newText"].as_str(), Some(expected.as_str()), "the server's text is not the client's");
    c.shutdown();
}
