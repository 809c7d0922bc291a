//! The floating-point type of emitted C code: type names, literals, math functions.

use super::float_literal;

/// The floating-point type of emitted C code.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Real {
    /// IEEE single precision (`float`, literals with an `f` suffix, `sinf`, ...): for
    /// microcontrollers with a single-precision FPU such as the Cortex-M4F.
    Float,
    /// IEEE double precision (`double`), the default: the values equal Rust's to rounding.
    #[default]
    Double,
}

impl Real {
    /// The C type name.
    pub fn c_type(self) -> &'static str {
        match self {
            Real::Float => "float",
            Real::Double => "double",
        }
    }

    /// A literal of this precision: the shortest digits that read back to the value rounded
    /// to the type (`0.1f` in float, `0.1` in double); `NAN` / `INFINITY` when not finite.
    pub fn literal(self, x: f64) -> String {
        match self {
            Real::Double => float_literal(x),
            // `as f32` rounds to nearest (beyond the float range: to an infinity); `{:?}` of
            // an f32 is its shortest round-trip form
            Real::Float if (x as f32).is_finite() => format!("{:?}f", x as f32),
            Real::Float => float_literal(f64::from(x as f32)),
        }
    }

    /// The math.h name of a function in this precision (`sinf` for `sin` in float).
    pub fn math(self, name: &str) -> String {
        match self {
            Real::Float => format!("{name}f"),
            Real::Double => name.to_string(),
        }
    }
}

impl std::str::FromStr for Real {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "float" => Ok(Real::Float),
            "double" => Ok(Real::Double),
            _ => Err(format!("unknown precision `{s}` (expected float or double)")),
        }
    }
}

impl std::fmt::Display for Real {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.c_type())
    }
}
