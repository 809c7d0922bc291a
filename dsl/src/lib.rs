//! The `.wing` model-description language.
//!
//! Text flows one way: [`parse`] (pest grammar) -> [`ast`] with source spans ->
//! [`resolve`] (names, parameter cycles, units) -> [`eval`] -> the checked
//! [`model::Model`] that the compiler consumes. Every stage reports into
//! [`diagnostics::Diagnostics`], which renders like rustc (file:line:column, the
//! source line, a caret, a hint).
//!
//! ```
//! let src = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../models/triangular.wing")).unwrap();
//! let model = wing_dsl::compile_source("triangular.wing", &src).unwrap();
//! assert_eq!(model.wings.len(), 2);
//! ```

pub mod ast;
pub mod diagnostics;
pub mod eval;
pub mod format;
pub mod model;
pub mod parse;
pub mod resolve;
pub mod source_file;
pub mod units;

pub use diagnostics::{Diagnostic, Diagnostics};
pub use model::Model;

/// Parses, resolves, unit-checks and evaluates a `.wing` source text.
///
/// `file_name` is used only in diagnostics. Never panics, on any input.
pub fn compile_source(file_name: &str, source: &str) -> Result<Model, Diagnostics> {
    let mut diags = Vec::new();
    let model = front_end(source, &mut diags);
    match model {
        Some(m) if diags.is_empty() => Ok(m),
        _ => {
            if diags.is_empty() {
                // Unreachable by construction (every failure reports); keep the contract anyway.
                diags.push(Diagnostic::new("the model could not be built", model::Span::default(), "here"));
            }
            Err(Diagnostics::from_items(file_name, source, diags))
        }
    }
}

/// The stages of [`compile_source`]; `None` or a non-empty `diags` is a failure.
fn front_end(source: &str, diags: &mut Vec<Diagnostic>) -> Option<Model> {
    let parsed = parse::parse(source, diags);
    let resolved = resolve::resolve(&parsed.file, &parsed.broken_names, diags);
    let mut ev = eval::Evaluator::new(&resolved, &parsed.broken_names, diags);
    let name = model_name(&mut ev, &parsed, source);
    let blocks = blocks(&mut ev, &parsed);
    let wings = expand_mirrors(&mut ev, &parsed, blocks.wings);
    let params = ev.param_infos();
    let tunables = ev.tunables();
    drop(ev);
    if !diags.is_empty() {
        return None;
    }
    Some(Model {
        name: name?,
        params,
        tunables,
        body: blocks.body?,
        wings: wings?,
        gait: blocks.gait.unwrap_or_default(),
    })
}

/// The name after `model`, which must come first and exactly once.
fn model_name(ev: &mut eval::Evaluator<'_, '_>, parsed: &parse::Parsed, source: &str) -> Option<String> {
    use ast::DeclKind;
    let mut name = None;
    for (i, decl) in parsed.file.decls.iter().enumerate() {
        if let DeclKind::Model(id) = &decl.kind {
            if name.is_some() {
                ev.report(Diagnostic::new("`model` is declared twice", id.span, "second `model`"));
            } else if i != 0 || broken_kw_before(source, decl.span.start) {
                ev.report(Diagnostic::new(
                    "`model NAME` must come first in the file",
                    decl.span,
                    "not the first declaration",
                ));
                name = Some(id.name.clone());
            } else {
                name = Some(id.name.clone());
            }
            if let Some(suffix) = reserved_suffix(&id.name) {
                let base = &id.name[..id.name.len() - suffix.len()];
                ev.report(
                    Diagnostic::new(
                        format!("the model name `{}` ends in `{suffix}`", id.name),
                        id.span,
                        "reserved ending",
                    )
                    .with_note(format!(
                        "help: the generated C names model `{base}`'s own files and identifiers so \
                             (`{base}{suffix}.h`, `{base}{suffix}_...`), and the two would clash: choose another name"
                    )),
                );
            }
        }
    }
    if name.is_none() && !parsed.broken_keywords.iter().any(|b| b == "model") {
        ev.report(
            Diagnostic::new("missing `model NAME` at the start of the file", model::Span::default(), "expected here")
                .with_note("help: start the file with a line like `model triangular`"),
        );
    }
    name
}

/// Most wings a model may declare (mirrors included): far more than any body carries, and
/// the compiler's work grows with the count (6,000 wings took minutes).
pub const MAX_WINGS: usize = 64;

/// The endings the generated code gives another model's files and identifiers (its plant,
/// state-space model, speed schedule, data file and gait table), which a model's own name
/// may not have.
pub const RESERVED_MODEL_SUFFIXES: [&str; 5] = ["_plant", "_ss", "_schedule", "_data", "_gait"];

/// The reserved ending `name` has after a non-empty base, if any.
fn reserved_suffix(name: &str) -> Option<&'static str> {
    RESERVED_MODEL_SUFFIXES.into_iter().find(|s| name.len() > s.len() && name.ends_with(s))
}

/// A wing as declared: its name, its evaluated block (`None` when it failed or is a mirror), and the mirrored wing.
type DeclaredWing<'f> = (&'f ast::Ident, Option<model::Wing>, Option<&'f ast::Ident>);

/// The evaluated blocks of a file, before mirrors are expanded.
struct Blocks<'f> {
    body: Option<model::Body>,
    gait: Option<model::GaitSpec>,
    wings: Vec<DeclaredWing<'f>>,
}

/// Evaluates `body`, `gait` and `wing` blocks, reporting duplicates and a missing body.
fn blocks<'f>(ev: &mut eval::Evaluator<'_, '_>, parsed: &'f parse::Parsed) -> Blocks<'f> {
    use ast::DeclKind;
    use model::Span;
    let mut out = Blocks { body: None, gait: None, wings: Vec::new() };
    let mut body_seen: Option<Span> = None;
    let mut gait_seen: Option<Span> = None;
    for decl in &parsed.file.decls {
        match &decl.kind {
            DeclKind::Body(block) => {
                if let Some(first) = body_seen {
                    ev.report(dup("body", decl.span, first));
                    continue;
                }
                body_seen = Some(decl.span);
                out.body = ev.body(block).ok();
            }
            DeclKind::Gait(block) => {
                if let Some(first) = gait_seen {
                    ev.report(dup("gait", decl.span, first));
                    continue;
                }
                gait_seen = Some(decl.span);
                out.gait = ev.gait(block).ok();
            }
            // reported once, at the first wing past the limit; the ones after it are skipped
            DeclKind::Wing { name, .. } | DeclKind::Mirror { name, .. } if out.wings.len() == MAX_WINGS => {
                ev.report(
                    Diagnostic::new(
                        format!("more than {MAX_WINGS} wings (the limit)"),
                        name.span,
                        "this wing is one too many",
                    )
                    .with_note("help: a body carries a few wings; model repeated fins as one wing's planform"),
                );
                out.wings.push((name, None, None));
            }
            DeclKind::Wing { .. } | DeclKind::Mirror { .. } if out.wings.len() > MAX_WINGS => {}
            DeclKind::Wing { name, .. } | DeclKind::Mirror { name, .. }
                if out.wings.iter().any(|w| w.0.name == name.name) =>
            {
                let first = out.wings.iter().find(|w| w.0.name == name.name).map_or(name.span, |w| w.0.span);
                ev.report(Diagnostic {
                    message: format!("wing `{}` is declared twice", name.name),
                    labels: vec![(name.span, "declared again here".into()), (first, "first declared here".into())],
                    notes: vec!["help: give each wing its own name".into()],
                });
            }
            DeclKind::Wing { name, block } => {
                let w = ev.wing(name, block).ok();
                out.wings.push((name, w, None));
            }
            DeclKind::Mirror { name, of } => out.wings.push((name, None, Some(of))),
            _ => {}
        }
    }
    let broken_kw = |k: &str| parsed.broken_keywords.iter().any(|b| b == k);
    if body_seen.is_none() && !broken_kw("body") {
        ev.report(
            Diagnostic::new("missing `body { ... }` block", Span::default(), "in this file")
                .with_note("help: add `body { size = (w_b, l_b, h_b); density = rho; ... }`"),
        );
    }
    if out.wings.is_empty() && !broken_kw("wing") {
        ev.report(Diagnostic::new("the model has no wing", Span::default(), "in this file"));
    }
    out
}

/// Expands each `mirror(OTHER)` into a copy of OTHER on the other side; `None` when some wing failed.
fn expand_mirrors(
    ev: &mut eval::Evaluator<'_, '_>,
    parsed: &parse::Parsed,
    wings: Vec<DeclaredWing<'_>>,
) -> Option<Vec<model::Wing>> {
    // (name, evaluated wing, is a mirror)
    let originals: Vec<(String, Option<model::Wing>, bool)> =
        wings.iter().map(|(n, w, m)| (n.name.clone(), w.clone(), m.is_some())).collect();
    let mut out = Vec::new();
    let mut failed = false;
    for (name, wing, mirror) in wings {
        let Some(of) = mirror else {
            match wing {
                Some(w) => out.push(w),
                None => failed = true,
            }
            continue;
        };
        match originals.iter().find(|o| o.0 == of.name) {
            Some((_, _, true)) => {
                ev.report(
                    Diagnostic::new(format!("`{}` is itself a mirror", of.name), of.span, "mirror of a mirror")
                        .with_note("help: mirror the wing that has a `{ ... }` block"),
                );
                failed = true;
            }
            Some((_, Some(other), false)) => {
                let side = match other.side {
                    model::Side::Right => model::Side::Left,
                    model::Side::Left => model::Side::Right,
                };
                out.push(model::Wing {
                    name: name.name.clone(),
                    side,
                    mirror_of: Some(other.name.clone()),
                    ..other.clone()
                });
            }
            Some((_, None, false)) => failed = true,
            None if parsed.broken_names.contains(&of.name) => failed = true,
            None => {
                let mut d = Diagnostic::new(format!("mirror of unknown wing `{}`", of.name), of.span, "no such wing");
                let names: Vec<&str> = originals.iter().filter(|o| !o.2).map(|o| o.0.as_str()).collect();
                if let Some(h) = resolve::hint(&of.name, names.iter().copied()) {
                    d = d.with_note(h);
                }
                ev.report(d);
                failed = true;
            }
        }
    }
    (!failed).then_some(out)
}

fn dup(what: &str, again: model::Span, first: model::Span) -> Diagnostic {
    Diagnostic {
        message: format!("`{what}` block is given twice"),
        labels: vec![(again, "given again here".into()), (first, "first given here".into())],
        notes: vec![],
    }
}

/// True when something other than whitespace and comments precedes `pos` (a declaration lost to a syntax error).
fn broken_kw_before(source: &str, pos: usize) -> bool {
    parse::skip_trivia(source, parse::text_start(source)) < pos
}

/// Reads and compiles a `.wing` file; an unreadable file is a diagnostic too.
pub fn compile_file(path: &std::path::Path) -> Result<Model, Diagnostics> {
    let name = path.display().to_string();
    match read_model_file(path) {
        Ok(text) => compile_source(&name, &text),
        Err(err) => Err(Diagnostics::read_error(&name, err)),
    }
}

/// The text of a `.wing` file, at most [`parse::MAX_SOURCE_BYTES`] of it.
pub fn read_model_file(path: &std::path::Path) -> Result<String, source_file::ReadError> {
    source_file::read_text(path, parse::MAX_SOURCE_BYTES)
}
