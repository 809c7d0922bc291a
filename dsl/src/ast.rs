//! The syntax tree of a `.wing` file, with byte spans into the source.
//!
//! The tree is what was written, before any name lookup or unit check: a
//! reference is a name, a unit is a list of factors, and a field value keeps its
//! shape (tuple, labelled tuple, range, `rectangle(..)`/`polygon(..)`).

pub use crate::model::CmpOp;
use crate::model::Span;

/// A name with the place it is written.
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    /// The name.
    pub name: String,
    /// Where it is written.
    pub span: Span,
}

/// A whole file: its top-level declarations in source order (syntactically broken ones are left out).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct File {
    /// The declarations.
    pub decls: Vec<Decl>,
}

/// One top-level declaration.
#[derive(Clone, Debug, PartialEq)]
pub struct Decl {
    /// What it declares.
    pub kind: DeclKind,
    /// The whole declaration.
    pub span: Span,
}

/// The kinds of top-level declarations.
#[derive(Clone, Debug, PartialEq)]
pub enum DeclKind {
    /// `model NAME`.
    Model(Ident),
    /// `param NAME = EXPR [UNIT]` (`tunable` is true for `tunable NAME = ...`).
    Param {
        /// True for `tunable`.
        tunable: bool,
        /// The parameter's name.
        name: Ident,
        /// Its defining expression with the optional trailing unit.
        value: ExprUnit,
    },
    /// `body { ... }`.
    Body(Block),
    /// `wing NAME { ... }`.
    Wing {
        /// The wing's name.
        name: Ident,
        /// Its fields.
        block: Block,
    },
    /// `wing NAME = mirror(OTHER)`.
    Mirror {
        /// The new wing's name.
        name: Ident,
        /// The wing it mirrors.
        of: Ident,
    },
    /// `gait { ... }`.
    Gait(Block),
}

/// A `{ ... }` block of `name = value` fields.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    /// The fields in source order.
    pub fields: Vec<Field>,
    /// The block, braces included.
    pub span: Span,
}

/// A field `name = value`.
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    /// The field name.
    pub name: Ident,
    /// Its value.
    pub value: Value,
    /// The whole field.
    pub span: Span,
}

/// A field value.
#[derive(Clone, Debug, PartialEq)]
pub struct Value {
    /// Its shape.
    pub kind: ValueKind,
    /// Where it is written.
    pub span: Span,
}

/// The shapes a field value can take.
#[derive(Clone, Debug, PartialEq)]
pub enum ValueKind {
    /// An expression with an optional trailing unit (a bare name is also how words like `free` are written).
    Expr(ExprUnit),
    /// `LO .. HI`.
    Range(ExprUnit, ExprUnit),
    /// `(a, b, ...)` or `(label: a, ...)`.
    Tuple(Vec<Element>),
    /// `rectangle(...)` or `polygon(...)`.
    Shape(Ident, Vec<Element>),
}

/// An element of a tuple or of a shape's argument list, optionally labelled (`span: k`).
#[derive(Clone, Debug, PartialEq)]
pub struct Element {
    /// The label before `:`, if any.
    pub label: Option<Ident>,
    /// The value.
    pub value: Value,
}

/// An expression with an optional trailing `[UNIT]` stating its dimension.
#[derive(Clone, Debug, PartialEq)]
pub struct ExprUnit {
    /// The expression.
    pub expr: Expr,
    /// The trailing unit, if written.
    pub unit: Option<UnitExpr>,
    /// Expression and unit together.
    pub span: Span,
}

/// An arithmetic expression.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    /// The operation.
    pub kind: ExprKind,
    /// Where it is written.
    pub span: Span,
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`
    Pow,
}

impl BinOp {
    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Pow => "^",
        }
    }
}

/// The operations of an expression.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// A number literal.
    Num(f64),
    /// A number with its own unit, `2 [1/s]`.
    Quantity(f64, UnitExpr),
    /// A reference to a parameter (or, in word-valued fields, a word such as `free`).
    Ref(String),
    /// Unary minus.
    Neg(Box<Expr>),
    /// A binary operation.
    Bin(BinOp, Box<Expr>, Box<Expr>),
    /// A function call `name(arg, ...)` (at least one argument).
    Call(Ident, Vec<Expr>),
    /// A comparison `a < b` (only meaningful as a condition: `select(..)`, actuator selections).
    Cmp(CmpOp, Box<Expr>, Box<Expr>),
    /// A part that failed to parse (already reported); evaluation skips it silently.
    Invalid,
}

/// A unit as written between brackets, e.g. `[kg/m^3]`: factors multiplied or divided left to right.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitExpr {
    /// `(divide, factor)`: `divide` is true after `/`.
    pub factors: Vec<(bool, UnitFactor)>,
    /// The unit, brackets included.
    pub span: Span,
}

/// One factor of a unit, `m^3` or `1`.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitFactor {
    /// The unit atom's name; `None` for the number `1` (as in `1/s`).
    pub name: Option<String>,
    /// The integer exponent (1 when not written).
    pub exponent: i32,
    /// Where the factor is written.
    pub span: Span,
}

impl UnitExpr {
    /// The unit normalized as text: no spaces, e.g. `kg/m^3`, `N*m/rad`, `1/s`.
    pub fn normalized(&self) -> String {
        let mut out = String::new();
        for (i, (divide, factor)) in self.factors.iter().enumerate() {
            if i > 0 {
                out.push(if *divide { '/' } else { '*' });
            }
            out.push_str(factor.name.as_deref().unwrap_or("1"));
            if factor.exponent != 1 {
                out.push('^');
                out.push_str(&factor.exponent.to_string());
            }
        }
        out
    }
}
