//! Physical dimensions over the SI base units kg, m, s, and the unit atoms of `.wing` files.
//!
//! A dimension is a vector of rational exponents of (kg, m, s): `sqrt` halves
//! them, so `sqrt(rho * mu * d * v_o)` (docs/model.md#fluid-and-body-drag) has the dimension
//! kg/(m s). Angles are dimensionless (`rad` = 1), so a stiffness in [N*m/rad]
//! has the dimension of a torque.

use crate::ast::UnitExpr;

/// A rational number `num/den` in lowest terms with `den > 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rational {
    /// Numerator.
    pub num: i64,
    /// Denominator, positive.
    pub den: i64,
}

fn gcd(a: i64, b: i64) -> i64 {
    let (mut a, mut b) = (a.unsigned_abs(), b.unsigned_abs());
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.max(1) as i64
}

/// Exponents are kept small: anything larger is a nonsense unit, reported instead of overflowing.
const MAX_EXPONENT_PART: i64 = 1 << 20;

impl Rational {
    /// The integer `n`.
    pub const fn int(n: i64) -> Self {
        Rational { num: n, den: 1 }
    }

    /// `num/den` reduced; `None` for a zero denominator or parts too large.
    pub fn new(num: i64, den: i64) -> Option<Self> {
        if den == 0 {
            return None;
        }
        let g = gcd(num, den);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = n.checked_neg()?;
            d = d.checked_neg()?;
        }
        if n.abs() > MAX_EXPONENT_PART || d > MAX_EXPONENT_PART {
            return None;
        }
        Some(Rational { num: n, den: d })
    }

    /// Sum, `None` on overflow.
    pub fn checked_add(self, o: Self) -> Option<Self> {
        Rational::new(
            self.num.checked_mul(o.den)?.checked_add(o.num.checked_mul(self.den)?)?,
            self.den.checked_mul(o.den)?,
        )
    }

    /// Product, `None` on overflow.
    pub fn checked_mul(self, o: Self) -> Option<Self> {
        Rational::new(self.num.checked_mul(o.num)?, self.den.checked_mul(o.den)?)
    }

    /// Negation.
    pub fn negated(self) -> Self {
        Rational { num: -self.num, den: self.den }
    }

    /// True for zero.
    pub fn is_zero(self) -> bool {
        self.num == 0
    }

    /// The closest rational with a denominator up to 12, if `x` is one (to 1e-9); for `^` exponents.
    pub fn from_f64(x: f64) -> Option<Self> {
        if !x.is_finite() || x.abs() > MAX_EXPONENT_PART as f64 {
            return None;
        }
        (1..=12i64).find_map(|den| {
            let num = (x * den as f64).round();
            if (num / den as f64 - x).abs() <= 1e-9 * x.abs().max(1.0) {
                Rational::new(num as i64, den)
            } else {
                None
            }
        })
    }
}

impl std::fmt::Display for Rational {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "({}/{})", self.num, self.den)
        }
    }
}

/// A physical dimension: exponents of kg, m and s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dim(pub [Rational; 3]);

impl Dim {
    /// Dimensionless.
    pub const NONE: Dim = Dim([Rational::int(0); 3]);

    /// `kg^a m^b s^c` with integer exponents.
    pub const fn new(kg: i64, m: i64, s: i64) -> Dim {
        Dim([Rational::int(kg), Rational::int(m), Rational::int(s)])
    }

    /// True when every exponent is zero.
    pub fn is_none(&self) -> bool {
        self.0.iter().all(|r| r.is_zero())
    }

    /// Product of two dimensions (exponents add); `None` on overflow.
    pub fn mul(&self, o: &Dim) -> Option<Dim> {
        Some(Dim([self.0[0].checked_add(o.0[0])?, self.0[1].checked_add(o.0[1])?, self.0[2].checked_add(o.0[2])?]))
    }

    /// Quotient of two dimensions; `None` on overflow.
    pub fn div(&self, o: &Dim) -> Option<Dim> {
        self.mul(&o.pow(Rational::int(-1))?)
    }

    /// The dimension raised to a rational power; `None` on overflow.
    pub fn pow(&self, p: Rational) -> Option<Dim> {
        Some(Dim([self.0[0].checked_mul(p)?, self.0[1].checked_mul(p)?, self.0[2].checked_mul(p)?]))
    }
}

impl std::fmt::Display for Dim {
    /// Renders in base units: `kg/s`, `kg*m^2/s^2`, `1/s`; `1` when dimensionless.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        const NAMES: [&str; 3] = ["kg", "m", "s"];
        let part = |r: Rational, name: &str| {
            if r == Rational::int(1) {
                name.to_string()
            } else {
                format!("{name}^{r}")
            }
        };
        let num: Vec<String> = (0..3).filter(|&i| self.0[i].num > 0).map(|i| part(self.0[i], NAMES[i])).collect();
        let den: Vec<String> =
            (0..3).filter(|&i| self.0[i].num < 0).map(|i| part(self.0[i].negated(), NAMES[i])).collect();
        let top = if num.is_empty() { "1".to_string() } else { num.join("*") };
        if den.is_empty() {
            f.write_str(&top)
        } else {
            write!(f, "{top}/{}", den.join("/"))
        }
    }
}

/// The atom for cycles per second. Its dimension is 1/s like `rad/s`, but one cycle is
/// 2 pi radians, so an angular-frequency field converts or refuses it (see `eval`).
pub const HERTZ: &str = "Hz";

/// The unit atoms of the language: name, scale to SI, dimension.
pub const ATOMS: &[(&str, f64, Dim)] = &[
    ("m", 1.0, Dim::new(0, 1, 0)),
    ("mm", 1e-3, Dim::new(0, 1, 0)),
    ("cm", 1e-2, Dim::new(0, 1, 0)),
    ("kg", 1.0, Dim::new(1, 0, 0)),
    ("g", 1e-3, Dim::new(1, 0, 0)),
    ("s", 1.0, Dim::new(0, 0, 1)),
    ("N", 1.0, Dim::new(1, 1, -2)),
    ("J", 1.0, Dim::new(1, 2, -2)),
    ("W", 1.0, Dim::new(1, 2, -3)),
    ("Pa", 1.0, Dim::new(1, -1, -2)),
    (HERTZ, 1.0, Dim::new(0, 0, -1)),
    ("rad", 1.0, Dim::new(0, 0, 0)),
];

/// Looks up a unit atom: `(scale to SI, dimension)`.
pub fn atom(name: &str) -> Option<(f64, Dim)> {
    ATOMS.iter().find(|(n, _, _)| *n == name).map(|&(_, scale, dim)| (scale, dim))
}

/// Writes `name` as a product of known atoms when it is several atoms run
/// together (`Nm` is `N*m`, `kgm` is `kg*m`), using as few atoms as possible.
pub fn split_atoms(name: &str) -> Option<Vec<&'static str>> {
    // best[i]: the fewest atoms that spell name[..i], and the last of them (memory linear
    // in the name's length, however long a name is written)
    let mut best: Vec<Option<(usize, &'static str)>> = vec![None; name.len() + 1];
    best[0] = Some((0, ""));
    for i in 0..name.len() {
        let Some((count, _)) = best[i] else { continue };
        for &(atom, _, _) in ATOMS {
            let j = i + atom.len();
            if name.get(i..j) == Some(atom) && best[j].is_none_or(|(c, _)| c > count + 1) {
                best[j] = Some((count + 1, atom));
            }
        }
    }
    let mut parts = Vec::new();
    let mut end = name.len();
    while end > 0 {
        let (_, atom) = best[end]?;
        parts.push(atom);
        end -= atom.len();
    }
    parts.reverse();
    (parts.len() > 1).then_some(parts)
}

/// A "did you mean" note for an unknown unit atom: atoms run together
/// (`Nm` -> `N*m`), else the closest atom by edit distance. A split into atoms
/// of one dimension (`kgg` = `kg*g`) is more likely a typo, so it is not offered.
pub fn unit_hint(name: &str) -> Option<String> {
    if let Some(parts) = split_atoms(name) {
        let dims: Vec<Dim> = parts.iter().filter_map(|p| atom(p)).map(|(_, d)| d).collect();
        let distinct = dims.iter().enumerate().all(|(i, d)| !dims[..i].contains(d));
        if distinct {
            return Some(format!("help: did you mean `{}`? (write a product of units with `*`)", parts.join("*")));
        }
    }
    crate::resolve::hint(name, ATOMS.iter().map(|a| a.0))
}

/// Why a unit could not be evaluated.
#[derive(Clone, Debug, PartialEq)]
pub enum UnitError {
    /// An atom that is not in [`ATOMS`], with the span of the factor.
    Unknown(String, crate::model::Span),
    /// Exponents that overflow.
    Overflow(crate::model::Span),
}

/// A unit's scale to SI and its dimension: `[mm]` is (1e-3, m), `[kg/m^3]` is (1, kg m^-3).
pub fn eval_unit(unit: &UnitExpr) -> Result<(f64, Dim), UnitError> {
    let mut scale = 1.0;
    let mut dim = Dim::NONE;
    for (divide, factor) in &unit.factors {
        let (s, d) = match &factor.name {
            None => (1.0, Dim::NONE),
            Some(name) => atom(name).ok_or_else(|| UnitError::Unknown(name.clone(), factor.span))?,
        };
        let e = if *divide { -(factor.exponent as i64) } else { factor.exponent as i64 };
        let d = d.pow(Rational::int(e)).ok_or(UnitError::Overflow(factor.span))?;
        dim = dim.mul(&d).ok_or(UnitError::Overflow(factor.span))?;
        scale *= s.powi(e.clamp(-1000, 1000) as i32);
    }
    Ok((scale, dim))
}

/// Significant digits of a number as the tools show it ([`display_number`]).
const DISPLAY_DIGITS: i32 = 7;

/// A number as `wingc check` and the language server show it: 7 significant digits with
/// trailing zeros dropped (so the rounding noise of a unit conversion is hidden), scientific
/// notation outside [1e-3, 1e6).
pub fn display_number(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e6) {
        return format!("{x:.6e}");
    }
    let magnitude = if x == 0.0 { 0 } else { x.abs().log10().floor() as i32 };
    let decimals = (DISPLAY_DIGITS - 1 - magnitude).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ast::UnitFactor;
    use crate::model::Span;

    fn unit(parts: &[(bool, Option<&str>, i32)]) -> UnitExpr {
        UnitExpr {
            factors: parts
                .iter()
                .map(|&(d, n, e)| (d, UnitFactor { name: n.map(str::to_string), exponent: e, span: Span::default() }))
                .collect(),
            span: Span::default(),
        }
    }

    #[test]
    fn derived_units_reduce_to_base_dimensions() {
        let (s, d) = eval_unit(&unit(&[(false, Some("N"), 1), (false, Some("s"), 1), (true, Some("m"), 1)])).unwrap();
        assert_eq!(s, 1.0);
        assert_eq!(d, Dim::new(1, 0, -1));
        assert_eq!(d.to_string(), "kg/s");
        let (_, torque) =
            eval_unit(&unit(&[(false, Some("N"), 1), (false, Some("m"), 1), (true, Some("rad"), 1)])).unwrap();
        assert_eq!(torque, Dim::new(1, 2, -2));
        assert_eq!(torque.to_string(), "kg*m^2/s^2");
    }

    #[test]
    fn prefixed_units_scale() {
        let (s, d) = eval_unit(&unit(&[(false, Some("mm"), 2)])).unwrap();
        assert!((s - 1e-6).abs() < 1e-20);
        assert_eq!(d, Dim::new(0, 2, 0));
        let (s, d) = eval_unit(&unit(&[(false, Some("g"), 1), (true, Some("cm"), 3)])).unwrap();
        assert!((s - 1000.0).abs() < 1e-9, "g/cm^3 is 1000 kg/m^3, got {s}");
        assert_eq!(d, Dim::new(1, -3, 0));
        let (_, inv) = eval_unit(&unit(&[(false, None, 1), (true, Some("s"), 1)])).unwrap();
        assert_eq!(inv.to_string(), "1/s");
    }

    #[test]
    fn unknown_atom_is_reported() {
        assert!(matches!(eval_unit(&unit(&[(false, Some("kgs"), 1)])), Err(UnitError::Unknown(n, _)) if n == "kgs"));
    }

    #[test]
    fn atoms_run_together_are_split() {
        assert_eq!(split_atoms("Nm"), Some(vec!["N", "m"]));
        assert_eq!(split_atoms("kgm"), Some(vec!["kg", "m"]));
        assert_eq!(split_atoms("Nms"), Some(vec!["N", "m", "s"]));
        assert_eq!(split_atoms("Pas"), Some(vec!["Pa", "s"]));
        assert_eq!(split_atoms("mm"), None, "an atom alone is not a split");
        assert_eq!(split_atoms("kgs2"), None);
        assert_eq!(split_atoms(""), None);
        // a name of a hundred thousand letters is split in linear memory (the split kept
        // whole for every prefix needed about 40 GB)
        let long = "m".repeat(100_000);
        let parts = split_atoms(&long).expect("a split");
        assert_eq!((parts.concat(), parts.len()), (long.clone(), 50_000), "as few atoms as possible: `mm`s");
        // one dimension repeated is taken for a typo: no hint spells out the split
        assert!(unit_hint(&long).is_none_or(|h| h.len() < 200), "{:?}", unit_hint(&long).map(|h| h.len()));
        assert!(unit_hint("Nm").is_some_and(|h| h.contains("`N*m`")));
        assert!(unit_hint("kgg").is_some_and(|h| h.contains("`kg`")), "a typo, not a product of masses");
        assert!(unit_hint("Hzz").is_some_and(|h| h.contains("`Hz`")), "{:?}", unit_hint("Hzz"));
    }

    #[test]
    fn sqrt_halves_exponents() {
        let d = Dim::new(2, -2, -2).pow(Rational::new(1, 2).unwrap()).unwrap();
        assert_eq!(d, Dim::new(1, -1, -1));
        let q = Dim::new(0, 1, 0).pow(Rational::new(1, 2).unwrap()).unwrap();
        assert_eq!(q.to_string(), "m^(1/2)");
        assert_eq!(q.mul(&q).unwrap(), Dim::new(0, 1, 0));
    }

    #[test]
    fn rationals_from_floats() {
        assert_eq!(Rational::from_f64(0.5), Rational::new(1, 2));
        assert_eq!(Rational::from_f64(-3.0), Some(Rational::int(-3)));
        assert_eq!(Rational::from_f64(1.0 / 3.0), Rational::new(1, 3));
        assert_eq!(Rational::from_f64(std::f64::consts::PI), None);
        assert_eq!(Rational::new(1, 0), None);
    }
}
