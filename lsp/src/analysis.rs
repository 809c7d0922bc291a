//! Everything the server knows about one version of a document: the same
//! diagnostics as `wingc check`, the syntax tree, the checked model and its lattice
//! when they exist, and the names declared and used.

use crate::lines::LineIndex;
use wing_compiler::lattice::Lattice;
use wing_dsl::ast::{Block, DeclKind, Expr, ExprKind, File, Ident, Value, ValueKind};
use wing_dsl::model::Span;
use wing_dsl::{Diagnostic, Diagnostics, Model};

/// The kinds of blocks, which decide the fields allowed in them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BlockKind {
    /// `body { ... }`.
    Body,
    /// `wing NAME { ... }`.
    Wing,
    /// `gait { ... }`.
    Gait,
}

impl BlockKind {
    /// The keyword that opens the block.
    pub fn keyword(self) -> &'static str {
        match self {
            BlockKind::Body => "body",
            BlockKind::Wing => "wing",
            BlockKind::Gait => "gait",
        }
    }
}

/// A `param` or `tunable` declaration.
#[derive(Clone, Debug)]
pub struct ParamDecl {
    /// The name where it is declared.
    pub name: Ident,
    /// True for `tunable`.
    pub tunable: bool,
    /// The whole declaration.
    pub span: Span,
}

/// A name used in an expression.
#[derive(Clone, Debug)]
pub struct Use {
    /// The name.
    pub name: String,
    /// Where it is written.
    pub span: Span,
}

/// One analysed version of a document.
#[derive(Debug)]
pub struct Analysis {
    /// The text.
    pub text: String,
    /// Its lines.
    pub index: LineIndex,
    /// What `wingc check` reports for this text (empty when the model is valid).
    pub diagnostics: Diagnostics,
    /// The declarations that parsed.
    pub file: File,
    /// The checked model, when the text has no errors of the language.
    pub model: Option<Model>,
    /// The lattice, when the model is valid.
    pub lattice: Option<Lattice>,
    /// Parameter declarations in source order.
    pub params: Vec<ParamDecl>,
    /// The text has syntax errors (declarations lost to them are not in `file`).
    pub syntax_errors: bool,
    /// Every name used in an expression as a parameter (declared or not; not the
    /// coordinates and words of fields).
    pub uses: Vec<Use>,
}

impl Analysis {
    /// Analyses a text exactly as `wingc check` does (language, then lattice).
    pub fn new(file_name: &str, text: String) -> Self {
        let (model, lattice, diagnostics) = match wing_dsl::compile_source(file_name, &text) {
            Err(d) => (None, None, d),
            Ok(model) => match wing_compiler::lattice::build(&model) {
                Ok(l) => (Some(model), Some(l), Diagnostics::from_items(file_name, &text, Vec::new())),
                Err(items) => (Some(model), None, Diagnostics::from_items(file_name, &text, items)),
            },
        };
        let mut ignored: Vec<Diagnostic> = Vec::new();
        let file = wing_dsl::parse::parse(&text, &mut ignored).file;
        let (params, uses) = names(&file);
        let syntax_errors = !ignored.is_empty();
        Analysis { index: LineIndex::new(&text), text, diagnostics, file, model, lattice, params, syntax_errors, uses }
    }

    /// The parameter declared as `name`.
    pub fn param(&self, name: &str) -> Option<&ParamDecl> {
        self.params.iter().find(|p| p.name.name == name)
    }

    /// The name (a parameter's declaration or any use) under byte `offset`.
    pub fn name_at(&self, offset: usize) -> Option<(String, Span)> {
        let inside = |s: &Span| s.start <= offset && offset <= s.end;
        if let Some(p) = self.params.iter().find(|p| inside(&p.name.span)) {
            return Some((p.name.name.clone(), p.name.span));
        }
        self.uses.iter().find(|u| inside(&u.span)).map(|u| (u.name.clone(), u.span))
    }

    /// Every place parameter `name` is written: its declaration first, then its uses.
    pub fn occurrences(&self, name: &str) -> Vec<Span> {
        let mut out: Vec<Span> = self.param(name).map(|p| p.name.span).into_iter().collect();
        out.extend(self.uses.iter().filter(|u| u.name == name).map(|u| u.span));
        out
    }

    /// The blocks of the file with their kinds (and the wing's name).
    pub fn blocks(&self) -> impl Iterator<Item = (BlockKind, Option<&Ident>, &Block)> {
        self.file.decls.iter().filter_map(|d| match &d.kind {
            DeclKind::Body(b) => Some((BlockKind::Body, None, b)),
            DeclKind::Gait(b) => Some((BlockKind::Gait, None, b)),
            DeclKind::Wing { name, block } => Some((BlockKind::Wing, Some(name), block)),
            _ => None,
        })
    }
}

/// Whether `name`, written in the value of field `field`, is the language's own and never a
/// parameter: a coordinate of the wing (`sp`, `y`, `r`, ...; inside a field it hides a
/// parameter of that name) or a word of a word-valued field (`free`, `effort`).
fn not_a_parameter(name: &str, field: Option<&str>) -> bool {
    let Some(field) = field else { return false };
    wing_dsl::model::Coord::from_name(name).is_some()
        || crate::docs::WORDS.iter().any(|(f, words)| *f == field && words.contains(&name))
}

/// The parameter declarations and every name used in an expression as a parameter (not the
/// coordinates and words of fields, which rename and references must leave alone).
fn names(file: &File) -> (Vec<ParamDecl>, Vec<Use>) {
    let mut params = Vec::new();
    // each with the field it is written in (none in a parameter's declaration)
    let mut exprs: Vec<(&Expr, Option<&str>)> = Vec::new();
    let mut values: Vec<(&Value, &str)> = Vec::new();
    for d in &file.decls {
        match &d.kind {
            DeclKind::Param { tunable, name, value } => {
                params.push(ParamDecl { name: name.clone(), tunable: *tunable, span: d.span });
                exprs.push((&value.expr, None));
            }
            DeclKind::Body(b) | DeclKind::Gait(b) | DeclKind::Wing { block: b, .. } => {
                values.extend(b.fields.iter().map(|f| (&f.value, f.name.name.as_str())));
            }
            _ => {}
        }
    }
    // Explicit stacks: expressions may be long chains.
    while let Some((v, field)) = values.pop() {
        match &v.kind {
            ValueKind::Expr(e) => exprs.push((&e.expr, Some(field))),
            ValueKind::Range(a, b) => exprs.extend([(&a.expr, Some(field)), (&b.expr, Some(field))]),
            ValueKind::Tuple(items) | ValueKind::Shape(_, items) => {
                values.extend(items.iter().map(|i| (&i.value, field)))
            }
        }
    }
    let mut uses = Vec::new();
    while let Some((e, field)) = exprs.pop() {
        match &e.kind {
            ExprKind::Ref(name) if not_a_parameter(name, field) => {}
            ExprKind::Ref(name) => uses.push(Use { name: name.clone(), span: e.span }),
            ExprKind::Neg(a) => exprs.push((a, field)),
            ExprKind::Call(_, args) => exprs.extend(args.iter().map(|a| (a, field))),
            ExprKind::Bin(_, a, b) | ExprKind::Cmp(_, a, b) => exprs.extend([(&**a, field), (&**b, field)]),
            ExprKind::Num(_) | ExprKind::Quantity(..) | ExprKind::Invalid => {}
        }
    }
    uses.sort_by_key(|u| u.span.start);
    (params, uses)
}

impl Analysis {
    /// The analysis of a text whose analysis failed (a bug): one diagnostic says so.
    pub fn failed(file_name: &str, text: String) -> Self {
        let d = Diagnostic::new(
            "internal error while checking this file (a bug in wingc); other features are off",
            Span::default(),
            "here",
        );
        Analysis {
            index: LineIndex::new(&text),
            diagnostics: Diagnostics::from_items(file_name, &text, vec![d]),
            text,
            file: File::default(),
            model: None,
            lattice: None,
            params: Vec::new(),
            syntax_errors: true,
            uses: Vec::new(),
        }
    }
}
