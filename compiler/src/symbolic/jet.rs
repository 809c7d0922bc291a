//! Truncated multivariate Taylor polynomials ("jets") with symbolic coefficients.
//!
//! A [`Jet`] is `c0 + sum_i c_i x_i + sum_{i<=j} c_ij x_i x_j`, truncated at
//! order 2 in the local coordinates `x` (at most 2 is all the bilinear model
//! needs: docs/model.md#the-bilinear-model). Coefficients are expressions in an [`Arena`], so
//! the Taylor coefficients are exact derivatives (divided by the usual
//! factorials), not finite differences.

use super::expr::{Arena, ExprId, Func};
use std::collections::BTreeMap;

/// A truncated Taylor polynomial of order <= 2 in local variables `0..256`.
#[derive(Clone, Debug, PartialEq)]
pub struct Jet {
    /// Constant term.
    pub c0: ExprId,
    /// Linear coefficients by variable.
    pub c1: BTreeMap<u8, ExprId>,
    /// Quadratic coefficients by `(i, j)`, `i <= j`, of `x_i x_j`.
    pub c2: BTreeMap<(u8, u8), ExprId>,
}

impl Jet {
    /// The constant jet `e`.
    pub fn constant(e: ExprId) -> Self {
        Jet { c0: e, c1: BTreeMap::new(), c2: BTreeMap::new() }
    }

    /// The jet of `value + x_var`.
    pub fn variable(ar: &mut Arena, value: ExprId, var: u8) -> Self {
        let mut j = Jet::constant(value);
        j.c1.insert(var, ar.num(1.0));
        j
    }

    /// The number `x` as a jet.
    pub fn num(ar: &mut Arena, x: f64) -> Self {
        Jet::constant(ar.num(x))
    }

    /// First partial derivative at 0 with respect to `x_i`.
    pub fn d1(&self, ar: &mut Arena, i: u8) -> ExprId {
        self.c1.get(&i).copied().unwrap_or_else(|| ar.num(0.0))
    }

    /// Second partial derivative at 0 with respect to `x_i`, `x_j`.
    pub fn d2(&self, ar: &mut Arena, i: u8, j: u8) -> ExprId {
        let key = if i <= j { (i, j) } else { (j, i) };
        match self.c2.get(&key) {
            Some(&c) => {
                if i == j {
                    ar.scale(2.0, c)
                } else {
                    c
                }
            }
            None => ar.num(0.0),
        }
    }
}

fn merge<K: Ord + Copy>(
    ar: &mut Arena,
    a: &BTreeMap<K, ExprId>,
    b: &BTreeMap<K, ExprId>,
    sb: f64,
) -> BTreeMap<K, ExprId> {
    let mut out = a.clone();
    for (k, &v) in b {
        let v = ar.scale(sb, v);
        let e = out.entry(*k).or_insert_with(|| ar.num(0.0));
        *e = ar.add(*e, v);
    }
    out.retain(|_, v| !ar.is_zero(*v));
    out
}

/// `a + b`.
pub fn add(ar: &mut Arena, a: &Jet, b: &Jet) -> Jet {
    Jet { c0: ar.add(a.c0, b.c0), c1: merge(ar, &a.c1, &b.c1, 1.0), c2: merge(ar, &a.c2, &b.c2, 1.0) }
}

/// `a - b`.
pub fn sub(ar: &mut Arena, a: &Jet, b: &Jet) -> Jet {
    Jet { c0: ar.sub(a.c0, b.c0), c1: merge(ar, &a.c1, &b.c1, -1.0), c2: merge(ar, &a.c2, &b.c2, -1.0) }
}

/// `c * a` for an expression `c`.
pub fn scale(ar: &mut Arena, c: ExprId, a: &Jet) -> Jet {
    let mut out = Jet::constant(ar.mul(c, a.c0));
    for (k, &v) in &a.c1 {
        let p = ar.mul(c, v);
        if !ar.is_zero(p) {
            out.c1.insert(*k, p);
        }
    }
    for (k, &v) in &a.c2 {
        let p = ar.mul(c, v);
        if !ar.is_zero(p) {
            out.c2.insert(*k, p);
        }
    }
    out
}

/// `a * b`, truncated at order 2.
pub fn mul(ar: &mut Arena, a: &Jet, b: &Jet) -> Jet {
    let mut out = scale(ar, b.c0, a);
    let rest = Jet { c0: ar.num(0.0), c1: b.c1.clone(), c2: b.c2.clone() };
    let t = scale(ar, a.c0, &rest);
    out = add(ar, &out, &t);
    // a1 (x) b1
    let mut quad: BTreeMap<(u8, u8), ExprId> = BTreeMap::new();
    for (&i, &ai) in &a.c1 {
        for (&j, &bj) in &b.c1 {
            let key = if i <= j { (i, j) } else { (j, i) };
            let p = ar.mul(ai, bj);
            let e = quad.entry(key).or_insert_with(|| ar.num(0.0));
            *e = ar.add(*e, p);
        }
    }
    out.c2 = merge(ar, &out.c2, &quad, 1.0);
    out
}

/// `f(a)` truncated at order 2, given `f(a0)`, `f'(a0)`, `f''(a0)`.
pub fn compose(ar: &mut Arena, a: &Jet, f0: ExprId, f1: ExprId, f2: ExprId) -> Jet {
    let delta = Jet { c0: ar.num(0.0), c1: a.c1.clone(), c2: a.c2.clone() };
    let d2 = mul(ar, &delta, &delta);
    let lin = scale(ar, f1, &delta);
    let half_f2 = ar.scale(0.5, f2);
    let quad = scale(ar, half_f2, &d2);
    let mut out = add(ar, &lin, &quad);
    out.c0 = f0;
    out
}

/// `sin(a)`.
pub fn sin(ar: &mut Arena, a: &Jet) -> Jet {
    let s = ar.func(Func::Sin, a.c0);
    let c = ar.func(Func::Cos, a.c0);
    let ms = ar.neg(s);
    compose(ar, a, s, c, ms)
}

/// `cos(a)`.
pub fn cos(ar: &mut Arena, a: &Jet) -> Jet {
    let s = ar.func(Func::Sin, a.c0);
    let c = ar.func(Func::Cos, a.c0);
    let ms = ar.neg(s);
    let mc = ar.neg(c);
    compose(ar, a, c, ms, mc)
}

/// `a^(-1/2)`.
pub fn rsqrt(ar: &mut Arena, a: &Jet) -> Jet {
    let r = ar.func(Func::Sqrt, a.c0);
    let f0 = ar.powi(r, -1);
    let f1 = ar.powi(r, -3);
    let f1 = ar.scale(-0.5, f1);
    let f2 = ar.powi(r, -5);
    let f2 = ar.scale(0.75, f2);
    compose(ar, a, f0, f1, f2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jet_of_composite_matches_exact_derivatives() {
        // f(x, y) = sin(x) * (2 + y)^(-1/2): jet at (0.3, 0.5) against Arena::diff
        let mut ar = Arena::new();
        let xs = ar.symbol("x");
        let ys = ar.symbol("y");
        let x0 = ar.num(0.3);
        let y0 = ar.num(2.5);
        let jx = Jet::variable(&mut ar, x0, 0);
        let jy = Jet::variable(&mut ar, y0, 1);
        let s = sin(&mut ar, &jx);
        let r = rsqrt(&mut ar, &jy);
        let f = mul(&mut ar, &s, &r);
        // symbolic reference
        let sx = ar.func(Func::Sin, xs);
        let sq = ar.func(Func::Sqrt, ys);
        let inv = ar.powi(sq, -1);
        let g = ar.mul(sx, inv);
        let at = [0.3, 2.5];
        let gx = ar.diff(g, xs);
        let gxy = ar.diff(gx, ys);
        let gyy = {
            let gy = ar.diff(g, ys);
            ar.diff(gy, ys)
        };
        let fx = f.d1(&mut ar, 0);
        let fxy = f.d2(&mut ar, 0, 1);
        let fyy = f.d2(&mut ar, 1, 1);
        assert!((ar.eval(f.c0, &at) - ar.eval(g, &at)).abs() < 1e-14);
        assert!((ar.eval(fx, &at) - ar.eval(gx, &at)).abs() < 1e-14);
        assert!((ar.eval(fxy, &at) - ar.eval(gxy, &at)).abs() < 1e-14);
        assert!((ar.eval(fyy, &at) - ar.eval(gyy, &at)).abs() < 1e-14);
    }
}
