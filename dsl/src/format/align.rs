//! Aligns the trailing comments of consecutive lines, as gofmt does.

/// Spaces at least between code and its trailing comment.
const GAP: usize = 2;

/// Where a line's trailing comment starts (`#` only ever starts a comment), if it has code before it.
fn split(line: &str) -> Option<(&str, &str)> {
    let hash = line.find('#')?;
    let code = line[..hash].trim_end();
    (!code.trim_start().is_empty()).then(|| (code, &line[hash..]))
}

fn indent_of(line: &str) -> usize {
    line.len() - line.trim_start().len()
}

/// Pads the code of each run of consecutive lines with trailing comments (at the
/// same indentation) so that their comments start in one column.
pub(crate) fn trailing_comments(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = String::with_capacity(text.len() + 64);
    let mut i = 0;
    while i < lines.len() {
        let Some((code, _)) = split(lines[i]) else {
            out.push_str(lines[i]);
            out.push('\n');
            i += 1;
            continue;
        };
        let indent = indent_of(lines[i]);
        let mut end = i + 1;
        let mut width = code.chars().count();
        while end < lines.len() && indent_of(lines[end]) == indent {
            let Some((c, _)) = split(lines[end]) else { break };
            width = width.max(c.chars().count());
            end += 1;
        }
        for line in &lines[i..end] {
            if let Some((c, comment)) = split(line) {
                out.push_str(c);
                out.push_str(&" ".repeat(width + GAP - c.chars().count()));
                out.push_str(comment);
            }
            out.push('\n');
        }
        i = end;
    }
    out
}
