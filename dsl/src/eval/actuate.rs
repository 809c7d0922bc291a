//! The `actuate` field: which joints of a wing carry actuators
//! (docs/language.md#actuator-sets).
//!
//! A selection is a word (`spanwise`, `root`, `chordwise`, `none`), a class with a
//! condition on the position (`spanwise(sp <= 0.05 [m])`), one station
//! (`at(chordwise, 0.05 [m], 0.01 [m])`), or a tuple of these (their union).

use super::{Evaluator, Reported, R, U_M};
use crate::ast::{Expr, ExprKind, ExprUnit, Value, ValueKind};
use crate::diagnostics::Diagnostic;
use crate::model::{Actuation, JointClass, Selector, SelectorFilter, Span};
use crate::resolve::hint;

/// The words of a selection.
const WORDS: [&str; 4] = ["spanwise", "root", "chordwise", "none"];

impl Evaluator<'_, '_> {
    /// Evaluates the `actuate` field.
    pub(super) fn actuation(&mut self, v: &Value) -> R<Actuation> {
        match &v.kind {
            ValueKind::Tuple(els) => {
                let mut out = Vec::new();
                let mut failed = false;
                for e in els {
                    if let Some(l) = &e.label {
                        self.diags.push(Diagnostic::new(
                            "an actuator selection has no labels",
                            l.span,
                            "unexpected label",
                        ));
                        failed = true;
                        continue;
                    }
                    match self.selector_value(&e.value) {
                        Ok(Some(s)) => out.push(s),
                        Ok(None) => {
                            self.diags.push(
                                Diagnostic::new("`none` cannot be part of a selection", e.value.span, "here")
                                    .with_note("help: leave it out; the selection is the union of its parts"),
                            );
                            failed = true;
                        }
                        Err(Reported) => failed = true,
                    }
                }
                if failed {
                    return Err(Reported);
                }
                Ok(Actuation::Select(out))
            }
            _ => match self.selector_value(v)? {
                None => Ok(Actuation::None),
                Some(Selector { class: JointClass::Spanwise, filter: SelectorFilter::All, .. }) => {
                    Ok(Actuation::Spanwise)
                }
                Some(Selector { class: JointClass::Root, filter: SelectorFilter::All, .. }) => Ok(Actuation::Root),
                Some(s) => Ok(Actuation::Select(vec![s])),
            },
        }
    }

    /// One part of a selection; `None` for `none`.
    fn selector_value(&mut self, v: &Value) -> R<Option<Selector>> {
        let ValueKind::Expr(ExprUnit { expr, unit: None, .. }) = &v.kind else {
            return Err(self.bad_selector(v.span, None));
        };
        match &expr.kind {
            ExprKind::Ref(w) if w == "none" => Ok(None),
            ExprKind::Ref(w) => match JointClass::from_name(w) {
                Some(class) => Ok(Some(Selector { class, filter: SelectorFilter::All, span: v.span })),
                None => Err(self.bad_selector(v.span, Some(w))),
            },
            ExprKind::Call(f, args) if f.name == "at" => self.station(args, v.span).map(Some),
            ExprKind::Call(f, args) => {
                let Some(class) = JointClass::from_name(&f.name) else {
                    return Err(self.bad_selector(f.span, Some(&f.name)));
                };
                let [cond] = args.as_slice() else {
                    return Err(self.err(Diagnostic::new(
                        format!("`{}(..)` takes one condition", f.name),
                        v.span,
                        "expected one comparison",
                    )));
                };
                let (op, lhs, rhs) = self.in_field("actuate", |ev| ev.condition(cond, "actuate"))?;
                if lhs.dim != crate::units::Dim::new(0, 1, 0) {
                    let _ = rhs;
                    return Err(self.err(
                        Diagnostic::new(
                            format!("an actuator condition compares lengths, found [{}]", lhs.dim),
                            cond.span,
                            "not a length",
                        )
                        .with_note("help: compare a position with a length, for example `sp <= 0.05 [m]`"),
                    ));
                }
                let filter = SelectorFilter::Where { op, lhs: lhs.pexpr(), rhs: rhs.pexpr() };
                Ok(Some(Selector { class, filter, span: v.span }))
            }
            _ => Err(self.bad_selector(v.span, None)),
        }
    }

    /// `at(CLASS, SP, Y)`: the joint of a class at one station.
    fn station(&mut self, args: &[Expr], span: Span) -> R<Selector> {
        let [class, sp, y] = args else {
            return Err(self.err(
                Diagnostic::new(format!("`at` takes 3 arguments, found {}", args.len()), span, "expected 3")
                    .with_note("help: write a station as `at(spanwise, 0.05 [m], 0 [m])`: the class, then sp and y"),
            ));
        };
        let class = match &class.kind {
            ExprKind::Ref(w) => JointClass::from_name(w).ok_or_else(|| self.bad_selector(class.span, Some(w)))?,
            _ => return Err(self.bad_selector(class.span, None)),
        };
        let mut coord = |e: &Expr| -> R<f64> {
            let wrapped =
                Value { kind: ValueKind::Expr(ExprUnit { expr: e.clone(), unit: None, span: e.span }), span: e.span };
            self.constant(&wrapped, "at", U_M)
        };
        let (sp, y) = (coord(sp), coord(y));
        Ok(Selector { class, filter: SelectorFilter::At([sp?, y?]), span })
    }

    fn bad_selector(&mut self, span: Span, word: Option<&str>) -> Reported {
        let mut d =
            Diagnostic::new("not an actuator selection", span, "expected a joint class, a condition or a station")
                .with_note(
                    "help: write `spanwise`, `root`, `chordwise` or `none`, a class with a condition such as \
                 `spanwise(sp <= 0.05 [m])`, a station `at(root, 0 [m], 0.02 [m])`, or a tuple of these",
                );
        if let Some(h) = word.and_then(|w| hint(w, WORDS.iter().copied().chain(["at"]))) {
            d = d.with_note(h);
        }
        self.err(d)
    }
}
