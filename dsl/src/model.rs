//! The checked model: what the front end hands to the compiler.
//!
//! Everything here has been parsed, name-resolved, unit-checked and evaluated.
//! Geometry (spacing, planform, body size) is plain numbers: the lattice must be
//! known at compile time. Physical coefficients are [`Quantity`]s: a value at the
//! declared defaults plus an expression that keeps `tunable` parameters symbolic
//! (every `param` is already folded into numbers).

use serde::{Deserialize, Serialize};

/// A checked `.wing` model (the meaning of each field: docs/model.md, from
/// `#frames-body-and-lattice` to `#fluid-and-body-drag`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// The name after `model`; a valid identifier, used as a prefix in emitted code.
    pub name: String,
    /// Every declared parameter in declaration order, with its value and unit.
    pub params: Vec<ParamInfo>,
    /// The tunable parameters, in declaration order; `ParamExpr::Tunable(i)` indexes this list.
    pub tunables: Vec<Tunable>,
    /// The rigid body.
    pub body: Body,
    /// The wings in declaration order (a mirrored wing is already expanded).
    pub wings: Vec<Wing>,
    /// Defaults for gait commands, from the optional `gait` block.
    pub gait: GaitSpec,
}

/// A declared parameter, as `wingc check` reports it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParamInfo {
    /// Parameter name.
    pub name: String,
    /// Value in SI units (at the defaults of all tunables).
    pub value: f64,
    /// The unit as written in the source, normalized (e.g. `kg/m^3`); without a
    /// written unit, the SI unit of its dimension; empty when dimensionless.
    pub unit: String,
    /// The value expressed in [`Self::unit`]: 12.5 for `param d = 12.5 [mm]` (whose `value` is 0.0125).
    pub value_in_unit: f64,
    /// The SI unit of [`Self::value`] in base units (`m`, `kg/s`, `1/s`); empty when dimensionless.
    pub si_unit: String,
    /// True for `tunable`, false for `param`.
    pub tunable: bool,
}

/// A parameter that stays a symbol all the way into the generated code.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tunable {
    /// Parameter name, a valid identifier in Rust and C.
    pub name: String,
    /// Default value in SI units.
    pub default: f64,
    /// The unit, normalized as in [`ParamInfo::unit`].
    pub unit: String,
}

/// An expression over tunable parameters (params are folded to numbers).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ParamExpr {
    /// A number.
    Num(f64),
    /// The tunable parameter with this index in [`Model::tunables`].
    Tunable(usize),
    /// Sum.
    Add(Box<ParamExpr>, Box<ParamExpr>),
    /// Difference.
    Sub(Box<ParamExpr>, Box<ParamExpr>),
    /// Product.
    Mul(Box<ParamExpr>, Box<ParamExpr>),
    /// Quotient.
    Div(Box<ParamExpr>, Box<ParamExpr>),
    /// Power `a ^ b`.
    Pow(Box<ParamExpr>, Box<ParamExpr>),
    /// Negation.
    Neg(Box<ParamExpr>),
    /// A function of one argument.
    Func(Func, Box<ParamExpr>),
    /// A coordinate of the point of the wing the field is evaluated at (metres).
    Coord(Coord),
    /// The smaller of two values (never over tunables: folded per point).
    Min(Box<ParamExpr>, Box<ParamExpr>),
    /// The larger of two values (never over tunables: folded per point).
    Max(Box<ParamExpr>, Box<ParamExpr>),
    /// `select(lhs OP rhs, then, other)`; the condition never depends on a tunable.
    Select(Box<Select>),
}

/// The piecewise form `select(lhs OP rhs, then, other)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Select {
    /// The comparison.
    pub op: CmpOp,
    /// Its left side.
    pub lhs: ParamExpr,
    /// Its right side.
    pub rhs: ParamExpr,
    /// The value where the comparison holds.
    pub then: ParamExpr,
    /// The value where it does not.
    pub other: ParamExpr,
}

/// The built-in coordinates of a point of a wing, in the wing's own (span, chord) frame, metres
/// (docs/language.md#fields-over-the-planform).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Coord {
    /// `sp`: distance from the root line along the span (`i d` at mass `(i, k)`, 0 at a root joint).
    Span,
    /// `y`: the chordwise coordinate, as the planform is written.
    Chord,
    /// `r`: distance from the midpoint of the root chord, `sqrt(sp^2 + (y - y_mid)^2)`.
    Radius,
}

impl Coord {
    /// Every coordinate, in the order of a [`Point`].
    pub const ALL: [Coord; 3] = [Coord::Span, Coord::Chord, Coord::Radius];

    /// The name as written in `.wing` source.
    pub fn name(self) -> &'static str {
        match self {
            Coord::Span => "sp",
            Coord::Chord => "y",
            Coord::Radius => "r",
        }
    }

    /// The coordinate written `name`, if any.
    pub fn from_name(name: &str) -> Option<Coord> {
        Coord::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// A point of a wing as the fields see it: `[sp, y, r]`, metres.
pub type Point = [f64; 3];

/// Functions of one argument available in `.wing` expressions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Func {
    /// Square root.
    Sqrt,
    /// Sine (radians).
    Sin,
    /// Cosine (radians).
    Cos,
    /// Tangent (radians).
    Tan,
    /// Natural exponential.
    Exp,
    /// Natural logarithm.
    Ln,
    /// Absolute value.
    Abs,
}

impl Func {
    /// Every function, in the order the documentation lists them.
    pub const ALL: [Func; 7] = [Func::Sqrt, Func::Sin, Func::Cos, Func::Tan, Func::Exp, Func::Ln, Func::Abs];

    /// The function written `name` in `.wing` source, if any.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Applies the function to a number.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sqrt => x.sqrt(),
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Abs => x.abs(),
        }
    }

    /// The name as written in `.wing` source.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sqrt => "sqrt",
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Abs => "abs",
        }
    }

    /// The name of the C99 `<math.h>` function (`log` for `ln`, `fabs` for `abs`).
    pub fn c_name(self) -> &'static str {
        match self {
            Func::Ln => "log",
            Func::Abs => "fabs",
            f => f.name(),
        }
    }

    /// The name of the `f64` method in Rust (`x.ln()`, `x.abs()`): the source names are Rust's.
    pub fn rust_method(self) -> &'static str {
        self.name()
    }
}

impl ParamExpr {
    /// Evaluates the expression with the given tunable values.
    pub fn eval(&self, tunables: &[f64]) -> f64 {
        match self {
            ParamExpr::Num(x) => *x,
            ParamExpr::Tunable(i) => tunables[*i],
            ParamExpr::Add(a, b) => a.eval(tunables) + b.eval(tunables),
            ParamExpr::Sub(a, b) => a.eval(tunables) - b.eval(tunables),
            ParamExpr::Mul(a, b) => a.eval(tunables) * b.eval(tunables),
            ParamExpr::Div(a, b) => a.eval(tunables) / b.eval(tunables),
            ParamExpr::Pow(a, b) => a.eval(tunables).powf(b.eval(tunables)),
            ParamExpr::Neg(a) => -a.eval(tunables),
            ParamExpr::Func(f, a) => f.apply(a.eval(tunables)),
            // Not a point of a wing: fields over the planform go through `at` first.
            ParamExpr::Coord(_) => f64::NAN,
            ParamExpr::Min(a, b) => a.eval(tunables).min(b.eval(tunables)),
            ParamExpr::Max(a, b) => a.eval(tunables).max(b.eval(tunables)),
            ParamExpr::Select(s) => {
                if s.op.holds(s.lhs.eval(tunables), s.rhs.eval(tunables)) {
                    s.then.eval(tunables)
                } else {
                    s.other.eval(tunables)
                }
            }
        }
    }

    /// True when the expression mentions a coordinate of the wing (a field over the planform).
    pub fn depends_on_position(&self) -> bool {
        match self {
            ParamExpr::Num(_) | ParamExpr::Tunable(_) => false,
            ParamExpr::Coord(_) => true,
            ParamExpr::Add(a, b)
            | ParamExpr::Sub(a, b)
            | ParamExpr::Mul(a, b)
            | ParamExpr::Div(a, b)
            | ParamExpr::Pow(a, b)
            | ParamExpr::Min(a, b)
            | ParamExpr::Max(a, b) => a.depends_on_position() || b.depends_on_position(),
            ParamExpr::Neg(a) | ParamExpr::Func(_, a) => a.depends_on_position(),
            ParamExpr::Select(s) => [&s.lhs, &s.rhs, &s.then, &s.other].iter().any(|e| e.depends_on_position()),
        }
    }

    /// The expression at a point of the wing: coordinates become numbers and every part
    /// without a tunable is folded, so what is left is an expression over tunables only.
    /// An expression without coordinates comes back unchanged.
    pub fn at(&self, p: &Point) -> ParamExpr {
        if !self.depends_on_position() {
            return self.clone();
        }
        let bin = |a: &ParamExpr,
                   b: &ParamExpr,
                   f: fn(f64, f64) -> f64,
                   node: fn(Box<ParamExpr>, Box<ParamExpr>) -> ParamExpr| {
            match (a.at(p), b.at(p)) {
                (ParamExpr::Num(x), ParamExpr::Num(y)) => ParamExpr::Num(f(x, y)),
                (x, y) => node(Box::new(x), Box::new(y)),
            }
        };
        match self {
            ParamExpr::Num(_) | ParamExpr::Tunable(_) => self.clone(),
            ParamExpr::Coord(c) => ParamExpr::Num(p[*c as usize]),
            ParamExpr::Add(a, b) => bin(a, b, |x, y| x + y, ParamExpr::Add),
            ParamExpr::Sub(a, b) => bin(a, b, |x, y| x - y, ParamExpr::Sub),
            ParamExpr::Mul(a, b) => bin(a, b, |x, y| x * y, ParamExpr::Mul),
            ParamExpr::Div(a, b) => bin(a, b, |x, y| x / y, ParamExpr::Div),
            ParamExpr::Pow(a, b) => bin(a, b, f64::powf, ParamExpr::Pow),
            ParamExpr::Min(a, b) => bin(a, b, f64::min, ParamExpr::Min),
            ParamExpr::Max(a, b) => bin(a, b, f64::max, ParamExpr::Max),
            ParamExpr::Neg(a) => match a.at(p) {
                ParamExpr::Num(x) => ParamExpr::Num(-x),
                x => ParamExpr::Neg(Box::new(x)),
            },
            ParamExpr::Func(f, a) => match a.at(p) {
                ParamExpr::Num(x) => ParamExpr::Num(f.apply(x)),
                x => ParamExpr::Func(*f, Box::new(x)),
            },
            ParamExpr::Select(s) => {
                // The front end keeps tunables out of conditions, so both sides are numbers here.
                let num = |e: ParamExpr| if let ParamExpr::Num(x) = e { x } else { f64::NAN };
                let holds = s.op.holds(num(s.lhs.at(p)), num(s.rhs.at(p)));
                if holds {
                    s.then.at(p)
                } else {
                    s.other.at(p)
                }
            }
        }
    }

    /// True when the expression mentions no tunable parameter.
    pub fn is_constant(&self) -> bool {
        match self {
            ParamExpr::Num(_) => true,
            ParamExpr::Tunable(_) => false,
            ParamExpr::Add(a, b)
            | ParamExpr::Sub(a, b)
            | ParamExpr::Mul(a, b)
            | ParamExpr::Div(a, b)
            | ParamExpr::Pow(a, b) => a.is_constant() && b.is_constant(),
            ParamExpr::Neg(a) | ParamExpr::Func(_, a) => a.is_constant(),
            ParamExpr::Coord(_) => true,
            ParamExpr::Min(a, b) | ParamExpr::Max(a, b) => a.is_constant() && b.is_constant(),
            ParamExpr::Select(s) => [&s.lhs, &s.rhs, &s.then, &s.other].iter().all(|e| e.is_constant()),
        }
    }
}

/// Comparison operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CmpOp {
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
}

impl CmpOp {
    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
        }
    }

    /// The operator as written, if `text` is one.
    pub fn from_symbol(text: &str) -> Option<CmpOp> {
        [CmpOp::Lt, CmpOp::Le, CmpOp::Gt, CmpOp::Ge].into_iter().find(|op| op.symbol() == text)
    }

    /// Whether `a op b` holds.
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            CmpOp::Lt => a < b,
            CmpOp::Le => a <= b,
            CmpOp::Gt => a > b,
            CmpOp::Ge => a >= b,
        }
    }
}

/// A physical coefficient: its value at the defaults and its expression over tunables.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quantity {
    /// Value at the default tunable values, SI units.
    pub value: f64,
    /// The expression; `ParamExpr::Num(value)` when no tunable is involved.
    pub expr: ParamExpr,
}

impl Quantity {
    /// A quantity that does not depend on any tunable.
    pub fn constant(value: f64) -> Self {
        Quantity { value, expr: ParamExpr::Num(value) }
    }
}

/// The rigid body (docs/model.md#frames-body-and-lattice): a box centred on the body-frame origin.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// Extent `(w_b, l_b, h_b)` along body x, y, z, metres.
    pub size: [f64; 3],
    /// Mass `m_b`, kg (from `mass`, or `density` times the box volume).
    pub mass: Quantity,
    /// Principal moments of inertia about body x, y, z, kg m^2 (default: uniform box).
    pub inertia: [Quantity; 3],
    /// Body drag coefficients `(a_bx, a_by, a_bz)` in the body frame, N s/m.
    pub drag: [Quantity; 3],
    /// True when the orientation `phi = (yaw, roll, pitch)` is free.
    pub rotation_free: bool,
    /// Which translation axes (x, y, z) are free.
    pub free_axes: [bool; 3],
}

/// Which side of the body a wing is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Side {
    /// `s = +1`, the wing extends along +x.
    Right,
    /// `s = -1`, the wing extends along -x.
    Left,
}

impl Side {
    /// The side sign `s` (docs/model.md#frames-body-and-lattice).
    pub fn sign(self) -> f64 {
        match self {
            Side::Right => 1.0,
            Side::Left => -1.0,
        }
    }
}

/// Which joints of a wing carry actuators.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Actuation {
    /// Every spanwise joint, root joints included (the default; `l = n`).
    Spanwise,
    /// Only the root joint of each spanwise row.
    Root,
    /// No actuators on this wing.
    None,
    /// The union of the joints each selector picks (docs/language.md#actuator-sets).
    Select(Vec<Selector>),
}

/// A family of joints (docs/model.md#energies-joints-and-actuators).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum JointClass {
    /// The root joints, one per spanwise row.
    Root,
    /// Every spanwise joint, root joints included.
    Spanwise,
    /// The chordwise joints.
    Chordwise,
}

impl JointClass {
    /// Every class, in the order the documentation lists them.
    pub const ALL: [JointClass; 3] = [JointClass::Root, JointClass::Spanwise, JointClass::Chordwise];

    /// The name as written in `.wing` source.
    pub fn name(self) -> &'static str {
        match self {
            JointClass::Root => "root",
            JointClass::Spanwise => "spanwise",
            JointClass::Chordwise => "chordwise",
        }
    }

    /// The class written `name`, if any.
    pub fn from_name(name: &str) -> Option<JointClass> {
        JointClass::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// One part of an actuator selection: a class of joints, all of them, those where a
/// condition on the position holds, or the one at a given station.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Selector {
    /// Which joints it chooses from.
    pub class: JointClass,
    /// Which of them.
    pub filter: SelectorFilter,
    /// Where it is written (errors about it, such as selecting nothing, point here).
    pub span: Span,
}

/// Which joints of a class a [`Selector`] picks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum SelectorFilter {
    /// Every joint of the class (`spanwise`).
    All,
    /// Those where `lhs OP rhs` holds at the joint's point (`spanwise(sp <= 0.05 [m])`).
    Where {
        /// The comparison.
        op: CmpOp,
        /// Its left side, over the coordinates (no tunables).
        lhs: ParamExpr,
        /// Its right side.
        rhs: ParamExpr,
    },
    /// The joint of the class at the station `(sp, y)`, metres (`at(spanwise, 0.05 [m], 0 [m])`).
    At([f64; 2]),
}

/// Where each property of a wing is written, for the compiler's per-point errors.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct WingSpans {
    /// The point mass (`mass`, `density`/`thickness` or `areal_mass`).
    pub mass: Span,
    /// The stiffness (`stiffness` or `bending`).
    pub stiffness: Span,
    /// The drag (`drag` or `areal_drag`).
    pub drag: Span,
    /// The actuator selection (`actuate`), or the block when not written.
    pub actuate: Span,
    /// The torque limit, when written.
    pub torque_limit: Span,
}

/// A wing (docs/model.md#frames-body-and-lattice). Its properties (masses, stiffness, drag,
/// torque limit) may be fields over the planform: expressions mentioning [`Coord`]s, which
/// the compiler evaluates per mass and per joint (docs/model.md#fields-over-the-planform).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wing {
    /// The wing's name.
    pub name: String,
    /// Its side.
    pub side: Side,
    /// Lattice spacing `d`, metres (> 0).
    pub spacing: f64,
    /// Planform polygon in (span, chord) = (sp, y) coordinates, metres, as written
    /// (a rectangle `rectangle(span, chord)` becomes `(0,-c/2), (span,-c/2), (span,c/2), (0,c/2)`).
    pub planform: Vec<[f64; 2]>,
    /// Mass of each point mass `m_i`, kg.
    pub point_mass: Quantity,
    /// Stiffness of the interior spanwise joints, N m/rad.
    pub stiffness_span: Quantity,
    /// Stiffness of the root joints, N m/rad (the spanwise stiffness unless given).
    pub stiffness_root: Quantity,
    /// Stiffness of the chordwise joints, N m/rad.
    pub stiffness_chord: Quantity,
    /// Normal drag coefficient `c_n`, N s/m.
    pub drag_normal: Quantity,
    /// Tangential drag coefficient `c_t`, N s/m.
    pub drag_tangential: Quantity,
    /// Which joints are actuated.
    pub actuate: Actuation,
    /// The largest torque each actuator of this wing may give, N m (`None`: no limit).
    pub torque_limit: Option<Quantity>,
    /// Where the properties are written.
    pub spans: WingSpans,
    /// `Some(other)` when declared as `mirror(other)`.
    pub mirror_of: Option<String>,
    /// Where the wing's planform is written (for the compiler's lattice errors).
    pub planform_span: Span,
}

/// A byte range `[start, end)` in the model's source text.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

/// The cost criterion of the optimal gait (Theorem 1's `Pi`), as a weighted sum.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CostSpec {
    /// Weight of the actuation effort `mean(u^T u)`.
    pub effort: f64,
    /// Weight of the curvature amplitude `mean(|T_c z|^2)`.
    pub curvature: f64,
    /// Weight of the dissipated power `mean(theta'^T D theta')`.
    pub power: f64,
}

/// Defaults for gait commands, from the optional `gait` block.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GaitSpec {
    /// Target swimming speed `v_y`, m/s.
    pub velocity: Option<Quantity>,
    /// Cost criterion.
    pub cost: Option<CostSpec>,
    /// A fixed frequency, rad/s.
    pub omega: Option<f64>,
    /// A search range `(lo, hi)`, rad/s.
    pub search: Option<(f64, f64)>,
}

#[cfg(test)]
mod tests {
    use super::Func;

    #[test]
    fn function_names_in_source_c_and_rust() {
        for f in Func::ALL {
            assert_eq!(Func::from_name(f.name()), Some(f));
        }
        assert_eq!(Func::from_name("log"), None, "the source spelling is `ln`");
        let c: Vec<&str> = Func::ALL.iter().map(|f| f.c_name()).collect();
        assert_eq!(c, ["sqrt", "sin", "cos", "tan", "exp", "log", "fabs"]);
        let rust: Vec<&str> = Func::ALL.iter().map(|f| f.rust_method()).collect();
        assert_eq!(rust, ["sqrt", "sin", "cos", "tan", "exp", "ln", "abs"]);
        assert_eq!(Func::Ln.apply(1.0), 0.0);
        assert_eq!(Func::Abs.apply(-2.0), 2.0);
    }
}
