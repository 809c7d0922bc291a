//! Typed field values: scalars with the field's unit, compile-time constants,
//! words, tuples and labelled pairs, and the field table of one block.

use super::{Evaluator, FieldUnit, Reported, Val, R};
use crate::ast::{Block, Expr, ExprKind, ExprUnit, Field, Value, ValueKind};
use crate::diagnostics::Diagnostic;
use crate::model::Span;
use crate::resolve::hint;
use std::collections::HashMap;

impl Evaluator<'_, '_> {
    /// A scalar field value with the field's dimension (a dimensionless value is read in SI).
    pub(super) fn scalar(&mut self, v: &Value, what: &str, unit: FieldUnit) -> R<Val> {
        let ValueKind::Expr(eu) = &v.kind else {
            return Err(self.err(Diagnostic::new(
                format!("`{what}` needs a single value"),
                v.span,
                "not a single value",
            )));
        };
        let val = self.expr_unit(eu)?;
        if val.dim.is_none() || val.dim == unit.dim {
            return Ok(Val { dim: unit.dim, ..val });
        }
        let mut d = Diagnostic::new(
            format!("unit mismatch: found [{}], expected [{}]", val.dim, unit.text),
            eu.span,
            format!("this has dimension [{}]", val.dim),
        )
        .with_note(format!("help: `{what}` is in [{}] = [{}]", unit.text, unit.dim));
        d.labels.extend(self.declaration_labels(&[&eu.expr]));
        Err(self.err(d))
    }

    /// A field value that must be known at compile time (geometry).
    pub(super) fn constant(&mut self, v: &Value, what: &str, unit: FieldUnit) -> R<f64> {
        let val = self.scalar(v, what, unit)?;
        if let Some(t) = self.first_tunable(&val) {
            return Err(self.err(self.compile_time_error(what, &t, v.span)));
        }
        Ok(val.value)
    }

    /// The error for a compile-time field that depends on a tunable.
    pub(super) fn compile_time_error(&self, what: &str, tunable: &str, span: Span) -> Diagnostic {
        Diagnostic::new(format!("`{what}` depends on tunable `{tunable}`"), span, "must be known at compile time")
            .with_note("help: the lattice (body size, spacing, planform) is fixed when the model is compiled; declare it with `param`, not `tunable`")
    }

    pub(super) fn positive(&mut self, x: f64, v: &Value, what: &str, strict: bool) -> R<f64> {
        if (strict && x <= 0.0) || (!strict && x < 0.0) {
            let need = if strict { "positive" } else { "zero or positive" };
            return Err(self.err(Diagnostic::new(
                format!("`{what}` must be {need}, found {x}"),
                v.span,
                format!("must be {need}"),
            )));
        }
        Ok(x)
    }

    /// A word from a list (`free`, `fixed`, ...), written as a bare name.
    pub(super) fn word<'v>(&mut self, v: &'v Value, what: &str, allowed: &[&str]) -> R<&'v str> {
        if let ValueKind::Expr(ExprUnit { expr: Expr { kind: ExprKind::Ref(name), .. }, unit: None, .. }) = &v.kind {
            if allowed.contains(&name.as_str()) {
                return Ok(name);
            }
        }
        let list: Vec<String> = allowed.iter().map(|a| format!("`{a}`")).collect();
        let mut d = Diagnostic::new(format!("`{what}` must be one of {}", list.join(", ")), v.span, "not allowed here");
        if let ValueKind::Expr(ExprUnit { expr: Expr { kind: ExprKind::Ref(name), .. }, .. }) = &v.kind {
            if let Some(h) = hint(name, allowed.iter().copied()) {
                d = d.with_note(h);
            }
        }
        Err(self.err(d))
    }

    /// A tuple of exactly `n` unlabelled values.
    pub(super) fn tuple<'v>(&mut self, v: &'v Value, what: &str, n: usize, names: &str) -> R<Vec<&'v Value>> {
        match &v.kind {
            ValueKind::Tuple(els) if els.len() == n && els.iter().all(|e| e.label.is_none()) => {
                Ok(els.iter().map(|e| &e.value).collect())
            }
            ValueKind::Tuple(els) if els.len() != n => Err(self.err(Diagnostic::new(
                format!("`{what}` needs {n} values {names}, found {}", els.len()),
                v.span,
                format!("expected {n} values"),
            ))),
            _ => Err(self.err(Diagnostic::new(
                format!("`{what}` needs {n} values {names}"),
                v.span,
                format!("expected a tuple {names}"),
            ))),
        }
    }

    /// A labelled pair `(a: X, b: Y)` (or one value for both when `single_ok`).
    pub(super) fn labelled<'v>(
        &mut self,
        v: &'v Value,
        what: &str,
        labels: [&str; 2],
        single_ok: bool,
    ) -> R<[&'v Value; 2]> {
        let [a, b] = self.labelled_opt(v, what, labels, 2, single_ok)?;
        Ok([a.ok_or(Reported)?, b.ok_or(Reported)?])
    }

    /// A labelled tuple `(a: X, b: Y, ...)` whose first `required` labels must be given and
    /// the rest may be; one unlabelled value stands for the required ones when `single_ok`.
    pub(super) fn labelled_opt<'v, const N: usize>(
        &mut self,
        v: &'v Value,
        what: &str,
        labels: [&str; N],
        required: usize,
        single_ok: bool,
    ) -> R<[Option<&'v Value>; N]> {
        if let ValueKind::Tuple(els) = &v.kind {
            let mut out: [Option<&Value>; N] = [None; N];
            let mut bad = false;
            for e in els {
                let Some(l) = &e.label else {
                    bad = true;
                    continue;
                };
                match labels.iter().position(|x| *x == l.name) {
                    Some(i) if out[i].is_none() => out[i] = Some(&e.value),
                    Some(_) => {
                        self.diags.push(Diagnostic::new(
                            format!("`{}` is given twice in `{what}`", l.name),
                            l.span,
                            "again here",
                        ));
                        bad = true;
                    }
                    None => {
                        let mut d =
                            Diagnostic::new(format!("unknown label `{}` in `{what}`", l.name), l.span, "unknown label");
                        if let Some(h) = hint(&l.name, labels.iter().copied()) {
                            d = d.with_note(h);
                        }
                        self.diags.push(d);
                        bad = true;
                    }
                }
            }
            if !bad && out[..required].iter().all(Option::is_some) {
                return Ok(out);
            }
        } else if single_ok {
            let mut out: [Option<&Value>; N] = [None; N];
            for o in out.iter_mut().take(required) {
                *o = Some(v);
            }
            return Ok(out);
        }
        let mut form: Vec<String> = labels[..required].iter().map(|l| format!("{l}: ...")).collect();
        form.extend(labels[required..].iter().map(|l| format!("[{l}: ...]")));
        Err(self.err(Diagnostic::new(
            format!("`{what}` needs `({})`", form.join(", ")),
            v.span,
            "expected a labelled tuple",
        )))
    }
}

/// The fields of one block: duplicates and unknown names are reported on construction.
pub(super) struct Fields<'a> {
    map: HashMap<&'static str, &'a Field>,
    span: Span,
    block: &'static str,
}

impl<'a> Fields<'a> {
    pub(super) fn new(
        block: &'a Block,
        kind: &'static str,
        allowed: &[&'static str],
        diags: &mut Vec<Diagnostic>,
    ) -> Self {
        let mut map: HashMap<&'static str, &'a Field> = HashMap::new();
        for f in &block.fields {
            let Some(&key) = allowed.iter().find(|a| **a == f.name.name) else {
                let mut d = Diagnostic::new(
                    format!("unknown field `{}` in `{kind}`", f.name.name),
                    f.name.span,
                    "unknown field",
                );
                d = d.with_note(hint(&f.name.name, allowed.iter().copied()).unwrap_or_else(|| {
                    let list: Vec<String> = allowed.iter().map(|a| format!("`{a}`")).collect();
                    format!("help: the fields of `{kind}` are {}", list.join(", "))
                }));
                diags.push(d);
                continue;
            };
            if let Some(first) = map.get(key) {
                diags.push(Diagnostic {
                    message: format!("field `{key}` is given twice"),
                    labels: vec![
                        (f.name.span, "given again here".into()),
                        (first.name.span, "first given here".into()),
                    ],
                    notes: vec![],
                });
                continue;
            }
            map.insert(key, f);
        }
        Fields { map, span: block.span, block: kind }
    }

    pub(super) fn get(&self, name: &str) -> Option<&'a Value> {
        self.map.get(name).map(|f| &f.value)
    }

    pub(super) fn require(&self, name: &str, diags: &mut Vec<Diagnostic>) -> Option<&'a Value> {
        let v = self.get(name);
        if v.is_none() {
            let open = Span { start: self.span.start, end: (self.span.start + 1).min(self.span.end) };
            diags.push(Diagnostic::new(format!("missing field `{name}` in `{}`", self.block), open, "in this block"));
        }
        v
    }
}

/// All results, or the first failure (every failure is already reported).
pub(super) fn collect<T>(results: Vec<R<T>>) -> R<Vec<T>> {
    results.into_iter().collect()
}
