//! Hover: a parameter's value and unit, a wing's masses, joints and actuators,
//! what a field or a keyword means.

use crate::analysis::{Analysis, BlockKind};
use crate::docs;
use wing_dsl::ast::DeclKind;
use wing_dsl::model::Span;

/// Markdown for what is under byte `offset`, and the span it describes.
pub fn hover(a: &Analysis, offset: usize) -> Option<(String, Span)> {
    let inside = |s: &Span| s.start <= offset && offset <= s.end;
    if let Some((name, span)) = a.name_at(offset) {
        if let Some(text) = param(a, &name) {
            return Some((text, span));
        }
    }
    for (kind, name, block) in a.blocks() {
        if let Some(name) = name.filter(|n| inside(&n.span)) {
            return Some((wing(a, &name.name), name.span));
        }
        if let Some(f) = block.fields.iter().find(|f| inside(&f.name.span)) {
            return field(kind, &f.name.name).map(|t| (t, f.name.span));
        }
    }
    for d in &a.file.decls {
        if let DeclKind::Mirror { name, of } = &d.kind {
            if let Some(id) = [name, of].into_iter().find(|i| inside(&i.span)) {
                return Some((wing(a, &id.name), id.span));
            }
        }
    }
    keyword(a, offset)
}

/// A parameter: its kind, value in its unit and in SI, its declaration.
fn param(a: &Analysis, name: &str) -> Option<String> {
    let decl = a.param(name)?;
    let kind = if decl.tunable { "tunable" } else { "param" };
    let source = a.text.get(decl.span.start..decl.span.end).unwrap_or("").trim();
    let mut out = format!("**{kind} `{name}`**");
    match a.model.as_ref().and_then(|m| m.params.iter().find(|p| p.name == name)) {
        Some(p) => {
            let unit = if p.unit.is_empty() { String::new() } else { format!(" {}", p.unit) };
            out.push_str(&format!(" = {}{unit}", number(p.value_in_unit)));
            if p.value_in_unit != p.value {
                out.push_str(&format!(" (SI: {} {})", number(p.value), p.si_unit));
            }
            if decl.tunable {
                out.push_str("\n\nThe default; the generated code takes it as a run-time parameter.");
            }
        }
        None => out.push_str("\n\n(no value: the model has errors)"),
    }
    out.push_str(&format!("\n\n```wing\n{source}\n```"));
    Some(out)
}

/// A wing: side, masses, joints, actuators and mass, from the lattice when the model is valid.
fn wing(a: &Analysis, name: &str) -> String {
    let mut out = format!("**wing `{name}`**");
    let (Some(model), Some(lattice)) = (&a.model, &a.lattice) else {
        out.push_str("\n\n(no lattice: the model has errors)");
        return out;
    };
    let Some(w) = model.wings.iter().position(|w| w.name == name) else { return out };
    let wing = &model.wings[w];
    let (first, n_masses) = lattice.wing_ranges.get(w).copied().unwrap_or((0, 0));
    // summed over the lattice at the tunables' defaults: a mass may vary over the planform
    let defaults: Vec<f64> = model.tunables.iter().map(|t| t.default).collect();
    let masses: Vec<f64> =
        lattice.masses.iter().skip(first).take(n_masses).map(|m| m.props.mass.eval(&defaults)).collect();
    let total: f64 = masses.iter().sum();
    let (lo, hi) = masses.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &m| (l.min(m), h.max(m)));
    let each = if lo == hi { format!("{} kg", number(lo)) } else { format!("{} to {} kg", number(lo), number(hi)) };
    let joints = lattice.joints.iter().filter(|j| j.wing == w);
    let chord = joints.clone().filter(|j| j.kind == wing_model::geometry::JointKind::Chord).count();
    let all = joints.clone().count();
    let actuated = joints.filter(|j| j.actuated).count();
    let mirror = wing.mirror_of.as_ref().map(|o| format!(", mirror of `{o}`")).unwrap_or_default();
    out.push_str(&format!(
        " ({:?}{mirror})\n\n- {n_masses} point masses of {each}: {} kg in all\n- {} spanwise joints, {chord} chordwise joints\n- {actuated} actuators\n- spacing {} m",
        wing.side,
        number(total),
        all - chord,
        number(wing.spacing),
    ));
    out
}

/// A field: its row of the reference table, and the words it accepts.
fn field(block: BlockKind, name: &str) -> Option<String> {
    let doc = docs::field(block, name)?;
    let mut out = format!(
        "**`{name}`** in `{}`: {}\n\n- dimension: {}\n- default: {}",
        block.keyword(),
        doc.value,
        doc.dimension,
        if doc.default.is_empty() { "none" } else { &doc.default }
    );
    if let Some((_, words)) = docs::WORDS.iter().find(|(f, _)| *f == name) {
        out.push_str(&format!("\n- words: {}", words.join(", ")));
    }
    Some(out)
}

/// A declaration keyword at `offset` (not a word of a comment).
fn keyword(a: &Analysis, offset: usize) -> Option<(String, Span)> {
    let bytes = a.text.as_bytes();
    // a comment runs from `#` to the end of its line (the language has no strings)
    let line_start =
        bytes[..offset.min(bytes.len())].iter().rposition(|&b| b == b'\n' || b == b'\r').map_or(0, |i| i + 1);
    if bytes[line_start..offset.min(bytes.len())].contains(&b'#') {
        return None;
    }
    let word = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let mut start = offset.min(bytes.len());
    while start > 0 && word(bytes[start - 1]) {
        start -= 1;
    }
    let mut end = offset.min(bytes.len());
    while end < bytes.len() && word(bytes[end]) {
        end += 1;
    }
    let w = a.text.get(start..end)?;
    let span = Span { start, end };
    if w == "model" {
        return Some((
            "**`model NAME`**: the model's name, first in the file; the prefix of generated code".into(),
            span,
        ));
    }
    let forms: Vec<String> =
        docs::keywords().iter().filter(|k| k.keyword == w).map(|k| format!("- `{}`: {}", k.form, k.meaning)).collect();
    (!forms.is_empty()).then(|| (forms.join("\n"), span))
}

/// A number as `wingc check` shows it.
pub fn number(x: f64) -> String {
    wing_dsl::units::display_number(x)
}
