//! `view.html`: the self-contained player, the `.glb` embedded as base64 in a page with its
//! own small WebGL 2 renderer (`player.html`), so it plays offline in any browser
//! (docs/view.md).

use base64::Engine;

/// The page, with `{{TITLE}}`, `{{NOTE}}` and `{{GLB_BASE64}}` to fill.
const TEMPLATE: &str = include_str!("player.html");

/// `s` with the characters that mean something in HTML escaped.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            '{' => out.push_str("&#123;"),
            '}' => out.push_str("&#125;"),
            c => out.push(c),
        }
    }
    out
}

/// The player page for the glTF binary `glb`, titled `title`, with `note` (how the
/// deflections are scaled) under the view.
pub fn player_html(title: &str, note: &str, glb: &[u8]) -> String {
    let data = base64::engine::general_purpose::STANDARD.encode(glb);
    // base64 has no `{`, and the title and note are escaped, so no placeholder can be forged
    TEMPLATE.replace("{{TITLE}}", &escape(title)).replace("{{NOTE}}", &escape(note)).replace("{{GLB_BASE64}}", &data)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn page_embeds_the_binary_and_escapes_the_text() {
        let page = player_html("a <b> & c", "x2", &[0, 1, 2, 250]);
        assert!(page.contains("a &lt;b&gt; &amp; c"));
        assert!(page.contains(">AAEC+g==</script>"));
        assert!(!page.contains("{{"));
        // nothing is fetched from anywhere
        assert!(!page.contains("http://") && !page.contains("https://") && !page.contains("src=\""));
    }
}
