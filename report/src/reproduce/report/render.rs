//! The report's blocks and their two renderings, Markdown and self-contained HTML (PNG
//! figures inlined as base64).

use crate::error::ReportError;
use crate::output::OutputDir;

/// A piece of the report.
pub(super) enum Block {
    /// A heading of level 1..3.
    Heading(u8, String),
    /// A paragraph (inline `code` spans allowed).
    Para(String),
    /// A table: header and rows.
    Table(Vec<String>, Vec<Vec<String>>),
    /// A figure: PNG path relative to the report, caption.
    Figure(String, String),
    /// An animated view: GIF, glTF binary and HTML player paths relative to the report,
    /// caption.
    Animation(String, String, String, String),
    /// A block of commands.
    Code(String),
}

fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

pub(super) fn to_markdown(blocks: &[Block]) -> String {
    let mut s = String::new();
    let mut fig = 0;
    let mut anim = 0;
    for b in blocks {
        match b {
            Block::Heading(l, t) => s.push_str(&format!("{} {t}\n\n", "#".repeat(*l as usize))),
            Block::Para(t) => s.push_str(&format!("{t}\n\n")),
            Block::Table(h, rows) => {
                s.push_str(&format!("| {} |\n", h.iter().map(|c| md_cell(c)).collect::<Vec<_>>().join(" | ")));
                s.push_str(&format!("|{}\n", "---|".repeat(h.len())));
                for r in rows {
                    s.push_str(&format!("| {} |\n", r.iter().map(|c| md_cell(c)).collect::<Vec<_>>().join(" | ")));
                }
                s.push('\n');
            }
            Block::Figure(png, caption) => {
                fig += 1;
                s.push_str(&format!("![Figure {fig}]({png})\n\n*Figure {fig}.* {caption}\n\n"));
            }
            Block::Animation(gif, glb, html, caption) => {
                anim += 1;
                s.push_str(&format!(
                    "![Animation {anim}]({gif})\n\n*Animation {anim}.* {caption} Files: [{html}]({html}), \
                     [{glb}]({glb}).\n\n"
                ));
            }
            Block::Code(t) => s.push_str(&format!("```sh\n{t}\n```\n\n")),
        }
    }
    s
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Escapes `s` and turns `code` spans into <code> elements.
fn inline(s: &str) -> String {
    let mut out = String::new();
    for (i, part) in s.split('`').enumerate() {
        if i % 2 == 1 {
            out.push_str(&format!("<code>{}</code>", esc(part)));
        } else {
            out.push_str(&esc(part).replace("**", ""));
        }
    }
    out
}

/// Standard base64 (RFC 4648) of `bytes`.
pub(super) fn base64(bytes: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        s.push(T[(n >> 18) as usize & 63] as char);
        s.push(T[(n >> 12) as usize & 63] as char);
        s.push(if c.len() > 1 { T[(n >> 6) as usize & 63] as char } else { '=' });
        s.push(if c.len() > 2 { T[n as usize & 63] as char } else { '=' });
    }
    s
}

pub(super) fn to_html(blocks: &[Block], dir: &OutputDir) -> Result<String, ReportError> {
    let mut s = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>wingc reproduce: flapping-wing rectifier study</title>\n<style>\n\
         body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.45;color:#222}\n\
         table{border-collapse:collapse;margin:1em 0;font-size:0.92em}\n\
         th,td{border:1px solid #bbb;padding:0.3em 0.5em;vertical-align:top;text-align:left}\n\
         th{background:#eee} figure{margin:1.5em 0} figure img{max-width:100%;border:1px solid #ddd}\n\
         figcaption{font-size:0.92em;color:#333} pre{background:#f4f4f4;padding:0.8em;overflow-x:auto}\n\
         td.holds{background:#e3f4e3} td.differs{background:#fbe3e3} td.cannot{background:#f3f0dc}\n\
         </style>\n</head>\n<body>\n",
    );
    let mut fig = 0;
    let mut anim = 0;
    for b in blocks {
        match b {
            Block::Heading(l, t) => s.push_str(&format!("<h{l}>{}</h{l}>\n", inline(t))),
            Block::Para(t) => s.push_str(&format!("<p>{}</p>\n", inline(t))),
            Block::Table(h, rows) => {
                s.push_str("<table>\n<tr>");
                for c in h {
                    s.push_str(&format!("<th>{}</th>", inline(c)));
                }
                s.push_str("</tr>\n");
                for r in rows {
                    s.push_str("<tr>");
                    for c in r {
                        let class = match c.as_str() {
                            "holds" => " class=\"holds\"",
                            "differs" => " class=\"differs\"",
                            "cannot be judged" => " class=\"cannot\"",
                            _ => "",
                        };
                        s.push_str(&format!("<td{class}>{}</td>", inline(c)));
                    }
                    s.push_str("</tr>\n");
                }
                s.push_str("</table>\n");
            }
            Block::Figure(png, caption) => {
                fig += 1;
                let path = dir.path(png);
                let bytes = std::fs::read(&path)
                    .map_err(|e| ReportError::Failed(format!("cannot read {}: {e}", path.display())))?;
                s.push_str(&format!(
                    "<figure>\n<img alt=\"Figure {fig}\" src=\"data:image/png;base64,{}\">\n\
                     <figcaption><b>Figure {fig}.</b> {}</figcaption>\n</figure>\n",
                    base64(&bytes),
                    inline(caption)
                ));
            }
            Block::Animation(gif, glb, html, caption) => {
                anim += 1;
                let path = dir.path(gif);
                let bytes = std::fs::read(&path)
                    .map_err(|e| ReportError::Failed(format!("cannot read {}: {e}", path.display())))?;
                // the GIF inline like the figures; the 3D files are linked, they are too big to inline
                s.push_str(&format!(
                    "<figure>\n<img alt=\"Animation {anim}\" src=\"data:image/gif;base64,{}\">\n\
                     <figcaption><b>Animation {anim}.</b> {} Files: <a href=\"{}\">{}</a>, <a href=\"{}\">{}</a>.\
                     </figcaption>\n</figure>\n",
                    base64(&bytes),
                    inline(caption),
                    esc(html),
                    esc(html),
                    esc(glb),
                    esc(glb)
                ));
            }
            Block::Code(t) => s.push_str(&format!("<pre><code>{}</code></pre>\n", esc(t))),
        }
    }
    s.push_str("</body>\n</html>\n");
    Ok(s)
}
