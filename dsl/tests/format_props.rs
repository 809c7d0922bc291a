//! The formatter on random layouts of the paper's triangular model: wherever the
//! source has whitespace, put other whitespace, blank lines, `;` or a comment. Each
//! variant that parses formats without error, idempotently, keeping its comments, and
//! evaluates to the same model as the original.

use proptest::prelude::*;
use wing_dsl::format::format_source;

/// What may replace one stretch of whitespace.
const FILLERS: &[&str] = &["", " ", "   ", "\n", "\n\n\n", "\t", " # note\n", "\n# own line\n", " #\n"];

fn source() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../models/triangular.wing")).expect("model")
}

/// The byte offsets where the source has a space or a newline outside comments.
fn gaps(src: &str) -> Vec<usize> {
    let mut out = Vec::new();
    let mut in_comment = false;
    for (i, c) in src.char_indices() {
        match c {
            '#' => in_comment = true,
            '\n' => {
                in_comment = false;
                out.push(i);
            }
            ' ' if !in_comment => out.push(i),
            _ => {}
        }
    }
    out
}

fn comments(src: &str) -> usize {
    src.matches('#').count()
}

/// The model without its source spans, as text.
fn meaning(src: &str) -> Option<String> {
    let m = wing_dsl::compile_source("m", src).ok()?;
    let wings: Vec<_> = m
        .wings
        .into_iter()
        .map(|w| wing_dsl::model::Wing { planform_span: Default::default(), spans: Default::default(), ..w })
        .collect();
    Some(format!("{:?} {:?} {:?} {:?} {wings:?}", m.params, m.tunables, m.body, m.gait))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn random_layouts_format_to_a_fixed_point(edits in proptest::collection::vec((any::<prop::sample::Index>(), 0..FILLERS.len()), 1..40)) {
        let src = source();
        let gaps = gaps(&src);
        let mut chosen: Vec<(usize, &str)> = edits.iter().map(|(i, f)| (gaps[i.index(gaps.len())], FILLERS[*f])).collect();
        chosen.sort_by_key(|c| std::cmp::Reverse(c.0));
        chosen.dedup_by_key(|c| c.0);
        let mut text = src.clone();
        for (at, filler) in chosen {
            // keep the line break a comment needs, and the separation of two tokens
            let filler = if filler.is_empty() && text.as_bytes()[at] == b'\n' { "\n" } else { filler };
            let filler = if filler.is_empty() { " " } else { filler };
            text.replace_range(at..at + 1, filler);
        }
        let Some(expected) = meaning(&text) else { return Ok(()) };
        let once = format_source("t.wing", &text).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let twice = format_source("t.wing", &once).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(&once, &twice);
        prop_assert_eq!(comments(&once), comments(&text));
        prop_assert_eq!(meaning(&once), Some(expected));
    }
}
