//! A hash-consed expression arena: the project's own small symbolic engine.
//!
//! Expressions are numbers, symbols (tunable parameters, per-mass geometry,
//! generalized coordinates), canonical sums `c0 + sum c_k e_k`, canonical
//! products `prod e_k^p_k`, and functions of one argument. Every node is stored
//! once ([`ExprId`] equality is structural equality), constants fold eagerly,
//! sums and products are flattened and sorted, so equal expressions built in
//! different orders share one node.

use rustc_hash::FxHashMap as HashMap;

/// A handle to an expression in an [`Arena`]; cheap to copy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExprId(pub u32);

/// A function of one argument: the language's own [`wing_dsl::model::Func`], so
/// that the front end, the arena and the emitters share one list and one `apply`.
/// (`abs` is not differentiable at 0.)
pub use wing_dsl::model::Func;

/// One node of the arena.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    /// A finite number.
    Num(f64),
    /// Symbol number `k` (its meaning is the caller's: see [`Arena::symbol`]).
    Sym(u32),
    /// `constant + sum coeff_k * term_k`; terms sorted by id, none a number or a sum, coefficients nonzero.
    Sum(Box<[(ExprId, f64)]>, f64),
    /// `prod base_k ^ power_k`; bases sorted, none a number or a product, powers nonzero, at least two factors or one power != 1.
    Prod(Box<[(ExprId, i32)]>),
    /// `f(arg)`.
    Func(Func, ExprId),
    /// `base ^ exponent` for a non-integer exponent.
    Pow(ExprId, ExprId),
}

#[derive(Clone, PartialEq, Eq, Hash)]
enum Key {
    Num(u64),
    Sym(u32),
    Sum(Box<[(ExprId, u64)]>, u64),
    Prod(Box<[(ExprId, i32)]>),
    Func(Func, ExprId),
    Pow(ExprId, ExprId),
}

fn key_of(node: &Node) -> Key {
    // -0.0 and 0.0 are the same number here
    let bits = |x: f64| if x == 0.0 { 0u64 } else { x.to_bits() };
    match node {
        Node::Num(x) => Key::Num(bits(*x)),
        Node::Sym(k) => Key::Sym(*k),
        Node::Sum(t, c) => Key::Sum(t.iter().map(|(e, x)| (*e, bits(*x))).collect(), bits(*c)),
        Node::Prod(f) => Key::Prod(f.clone()),
        Node::Func(f, a) => Key::Func(*f, *a),
        Node::Pow(a, b) => Key::Pow(*a, *b),
    }
}

/// The arena: owns every node, hands out [`ExprId`]s.
#[derive(Clone, Default)]
pub struct Arena {
    nodes: Vec<Node>,
    index: HashMap<Key, ExprId>,
    symbol_names: Vec<String>,
}

impl std::fmt::Debug for Arena {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Arena({} nodes, {} symbols)", self.nodes.len(), self.symbol_names.len())
    }
}

impl Arena {
    /// An empty arena.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of distinct nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when no node has been created.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind a handle.
    pub fn node(&self, e: ExprId) -> &Node {
        &self.nodes[e.0 as usize]
    }

    fn intern(&mut self, node: Node) -> ExprId {
        let key = key_of(&node);
        if let Some(&id) = self.index.get(&key) {
            return id;
        }
        let id = ExprId(self.nodes.len() as u32);
        self.nodes.push(node);
        self.index.insert(key, id);
        id
    }

    /// A new symbol with a display name; returns its expression.
    pub fn symbol(&mut self, name: &str) -> ExprId {
        let k = self.symbol_names.len() as u32;
        self.symbol_names.push(name.to_string());
        self.intern(Node::Sym(k))
    }

    /// The display name of symbol number `k`.
    pub fn symbol_name(&self, k: u32) -> &str {
        &self.symbol_names[k as usize]
    }

    /// Number of symbols created.
    pub fn n_symbols(&self) -> usize {
        self.symbol_names.len()
    }

    /// The number `x` (non-finite numbers are kept as they are; callers check).
    pub fn num(&mut self, x: f64) -> ExprId {
        self.intern(Node::Num(if x == 0.0 { 0.0 } else { x }))
    }

    /// `Some(x)` when `e` is the number `x`.
    pub fn as_num(&self, e: ExprId) -> Option<f64> {
        match self.node(e) {
            Node::Num(x) => Some(*x),
            _ => None,
        }
    }

    /// True when `e` is the number 0.
    pub fn is_zero(&self, e: ExprId) -> bool {
        self.as_num(e) == Some(0.0)
    }

    /// Splits `e` into `(constant, terms)` of a sum.
    fn as_sum(&self, e: ExprId) -> (f64, Vec<(ExprId, f64)>) {
        match self.node(e) {
            Node::Num(x) => (*x, vec![]),
            Node::Sum(t, c) => (*c, t.to_vec()),
            _ => (0.0, vec![(e, 1.0)]),
        }
    }

    fn make_sum(&mut self, constant: f64, mut terms: Vec<(ExprId, f64)>) -> ExprId {
        terms.sort_by_key(|t| t.0);
        let mut merged: Vec<(ExprId, f64)> = Vec::with_capacity(terms.len());
        for (e, c) in terms {
            match merged.last_mut() {
                Some(last) if last.0 == e => last.1 += c,
                _ => merged.push((e, c)),
            }
        }
        merged.retain(|t| t.1 != 0.0);
        if merged.is_empty() {
            return self.num(constant);
        }
        if constant == 0.0 && merged.len() == 1 && merged[0].1 == 1.0 {
            return merged[0].0;
        }
        self.intern(Node::Sum(merged.into_boxed_slice(), constant))
    }

    /// `a + b`.
    pub fn add(&mut self, a: ExprId, b: ExprId) -> ExprId {
        if self.is_zero(a) {
            return b;
        }
        if self.is_zero(b) {
            return a;
        }
        let (ca, mut ta) = self.as_sum(a);
        let (cb, tb) = self.as_sum(b);
        ta.extend(tb);
        self.make_sum(ca + cb, ta)
    }

    /// `sum of all`.
    pub fn add_many(&mut self, items: &[ExprId]) -> ExprId {
        let mut constant = 0.0;
        let mut terms = Vec::new();
        for &e in items {
            let (c, t) = self.as_sum(e);
            constant += c;
            terms.extend(t);
        }
        self.make_sum(constant, terms)
    }

    /// `c * a` for a number `c`.
    pub fn scale(&mut self, c: f64, a: ExprId) -> ExprId {
        if c == 0.0 {
            return self.num(0.0);
        }
        if c == 1.0 {
            return a;
        }
        let (ca, ta) = self.as_sum(a);
        let terms = ta.into_iter().map(|(e, x)| (e, x * c)).collect();
        self.make_sum(ca * c, terms)
    }

    /// `-a`.
    pub fn neg(&mut self, a: ExprId) -> ExprId {
        self.scale(-1.0, a)
    }

    /// `a - b`.
    pub fn sub(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// Splits `e` into `(coefficient, factors)`.
    fn as_prod(&self, e: ExprId) -> (f64, Vec<(ExprId, i32)>) {
        match self.node(e) {
            Node::Num(x) => (*x, vec![]),
            Node::Prod(f) => (1.0, f.to_vec()),
            Node::Sum(t, c) if *c == 0.0 && t.len() == 1 => {
                let (inner, coeff) = t[0];
                let (c2, f) = self.as_prod(inner);
                (coeff * c2, f)
            }
            _ => (1.0, vec![(e, 1)]),
        }
    }

    fn make_prod(&mut self, coeff: f64, mut factors: Vec<(ExprId, i32)>) -> ExprId {
        if coeff == 0.0 {
            return self.num(0.0);
        }
        factors.sort_by_key(|f| f.0);
        let mut merged: Vec<(ExprId, i32)> = Vec::with_capacity(factors.len());
        for (e, p) in factors {
            match merged.last_mut() {
                Some(last) if last.0 == e => last.1 += p,
                _ => merged.push((e, p)),
            }
        }
        merged.retain(|f| f.1 != 0);
        let core = match merged.len() {
            0 => return self.num(coeff),
            1 if merged[0].1 == 1 => merged[0].0,
            _ => self.intern(Node::Prod(merged.into_boxed_slice())),
        };
        self.scale(coeff, core)
    }

    /// `a * b`.
    pub fn mul(&mut self, a: ExprId, b: ExprId) -> ExprId {
        if let Some(x) = self.as_num(a) {
            return self.scale(x, b);
        }
        if let Some(x) = self.as_num(b) {
            return self.scale(x, a);
        }
        let (ca, mut fa) = self.as_prod(a);
        let (cb, fb) = self.as_prod(b);
        fa.extend(fb);
        self.make_prod(ca * cb, fa)
    }

    /// `a ^ p` for an integer power.
    pub fn powi(&mut self, a: ExprId, p: i32) -> ExprId {
        if let Some(x) = self.as_num(a) {
            return self.num(x.powi(p));
        }
        if p == 0 {
            return self.num(1.0);
        }
        let (c, f) = self.as_prod(a);
        let factors = f.into_iter().map(|(e, q)| (e, q * p)).collect();
        self.make_prod(c.powi(p), factors)
    }

    /// `a / b`.
    pub fn div(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let inv = self.powi(b, -1);
        self.mul(a, inv)
    }

    /// `a ^ b` for a general exponent (integer numbers use [`Arena::powi`]).
    pub fn pow(&mut self, a: ExprId, b: ExprId) -> ExprId {
        if let Some(y) = self.as_num(b) {
            if y.fract() == 0.0 && y.abs() < 1e6 {
                return self.powi(a, y as i32);
            }
            if y == 0.5 {
                return self.func(Func::Sqrt, a);
            }
            if let Some(x) = self.as_num(a) {
                return self.num(x.powf(y));
            }
        }
        self.intern(Node::Pow(a, b))
    }

    /// `f(a)`, folded when `a` is a number.
    pub fn func(&mut self, f: Func, a: ExprId) -> ExprId {
        if let Some(x) = self.as_num(a) {
            return self.num(f.apply(x));
        }
        self.intern(Node::Func(f, a))
    }

    /// Exact derivative `d e / d s` for the symbol expression `s`.
    pub fn diff(&mut self, e: ExprId, s: ExprId) -> ExprId {
        let mut memo = HashMap::default();
        self.diff_memo(e, s, &mut memo)
    }

    fn diff_memo(&mut self, e: ExprId, s: ExprId, memo: &mut HashMap<ExprId, ExprId>) -> ExprId {
        if let Some(&d) = memo.get(&e) {
            return d;
        }
        let d = match self.node(e).clone() {
            Node::Num(_) => self.num(0.0),
            Node::Sym(_) => self.num(if e == s { 1.0 } else { 0.0 }),
            Node::Sum(terms, _) => {
                let mut parts = Vec::with_capacity(terms.len());
                for (t, c) in terms.iter() {
                    let dt = self.diff_memo(*t, s, memo);
                    parts.push(self.scale(*c, dt));
                }
                self.add_many(&parts)
            }
            Node::Prod(factors) => {
                // d(prod b_k^p_k) = sum_k p_k b_k^(p_k-1) db_k prod_{j != k} b_j^p_j
                let mut parts = Vec::new();
                for k in 0..factors.len() {
                    let (bk, pk) = factors[k];
                    let dbk = self.diff_memo(bk, s, memo);
                    if self.is_zero(dbk) {
                        continue;
                    }
                    let mut rest: Vec<(ExprId, i32)> = factors.to_vec();
                    rest[k].1 -= 1;
                    let others = self.make_prod(pk as f64, rest);
                    parts.push(self.mul(others, dbk));
                }
                self.add_many(&parts)
            }
            Node::Func(f, a) => {
                let da = self.diff_memo(a, s, memo);
                if self.is_zero(da) {
                    self.num(0.0)
                } else {
                    let outer = match f {
                        Func::Sin => self.func(Func::Cos, a),
                        Func::Cos => {
                            let sn = self.func(Func::Sin, a);
                            self.neg(sn)
                        }
                        Func::Sqrt => {
                            let r = self.func(Func::Sqrt, a);
                            let inv = self.powi(r, -1);
                            self.scale(0.5, inv)
                        }
                        Func::Tan => {
                            let c = self.func(Func::Cos, a);
                            self.powi(c, -2)
                        }
                        Func::Exp => e,
                        Func::Ln => self.powi(a, -1),
                        Func::Abs => {
                            // sign(a) = a / |a|
                            self.div(a, e)
                        }
                    };
                    self.mul(outer, da)
                }
            }
            Node::Pow(a, b) => {
                // d(a^b) = a^b (b' ln a + b a'/a)
                let da = self.diff_memo(a, s, memo);
                let db = self.diff_memo(b, s, memo);
                let ln_a = self.func(Func::Ln, a);
                let t1 = self.mul(db, ln_a);
                let ba = self.div(b, a);
                let t2 = self.mul(ba, da);
                let inner = self.add(t1, t2);
                self.mul(e, inner)
            }
        };
        memo.insert(e, d);
        d
    }

    /// Numeric value with `symbols[k]` for symbol `k`.
    pub fn eval(&self, e: ExprId, symbols: &[f64]) -> f64 {
        let mut memo = HashMap::default();
        self.eval_memo(e, symbols, &mut memo)
    }

    fn eval_memo(&self, e: ExprId, symbols: &[f64], memo: &mut HashMap<ExprId, f64>) -> f64 {
        if let Some(&v) = memo.get(&e) {
            return v;
        }
        let v = match self.node(e) {
            Node::Num(x) => *x,
            Node::Sym(k) => symbols[*k as usize],
            Node::Sum(t, c) => *c + t.iter().map(|(x, k)| k * self.eval_memo(*x, symbols, memo)).sum::<f64>(),
            Node::Prod(f) => f.iter().map(|(x, p)| self.eval_memo(*x, symbols, memo).powi(*p)).product(),
            Node::Func(f, a) => f.apply(self.eval_memo(*a, symbols, memo)),
            Node::Pow(a, b) => self.eval_memo(*a, symbols, memo).powf(self.eval_memo(*b, symbols, memo)),
        };
        memo.insert(e, v);
        v
    }

    /// The symbols an expression depends on (sorted symbol numbers).
    pub fn free_symbols(&self, e: ExprId) -> Vec<u32> {
        let mut seen = std::collections::HashSet::new();
        let mut out = Vec::new();
        let mut stack = vec![e];
        while let Some(x) = stack.pop() {
            if !seen.insert(x) {
                continue;
            }
            match self.node(x) {
                Node::Num(_) => {}
                Node::Sym(k) => out.push(*k),
                Node::Sum(t, _) => stack.extend(t.iter().map(|p| p.0)),
                Node::Prod(f) => stack.extend(f.iter().map(|p| p.0)),
                Node::Func(_, a) => stack.push(*a),
                Node::Pow(a, b) => stack.extend([*a, *b]),
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn canonical_forms_share_nodes() {
        let mut a = Arena::new();
        let x = a.symbol("x");
        let y = a.symbol("y");
        let xy = a.mul(x, y);
        let yx = a.mul(y, x);
        assert_eq!(xy, yx);
        let s1 = a.add(x, y);
        let s2 = a.add(y, x);
        assert_eq!(s1, s2);
        let two_x = a.add(x, x);
        assert_eq!(a.scale(2.0, x), two_x);
        let zero = a.sub(s1, s2);
        assert!(a.is_zero(zero));
        let x2 = a.mul(x, x);
        assert_eq!(a.powi(x, 2), x2);
        let one = a.div(x, x);
        assert_eq!(a.as_num(one), Some(1.0));
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let mut a = Arena::new();
        let x = a.symbol("x");
        let y = a.symbol("y");
        // f = sin(x y) / sqrt(1 + x^2) + 3 x^3 y
        let xy = a.mul(x, y);
        let s = a.func(Func::Sin, xy);
        let x2 = a.powi(x, 2);
        let one = a.num(1.0);
        let r = a.add(one, x2);
        let q = a.func(Func::Sqrt, r);
        let t1 = a.div(s, q);
        let x3 = a.powi(x, 3);
        let t2 = a.mul(x3, y);
        let t2 = a.scale(3.0, t2);
        let f = a.add(t1, t2);
        let dfdx = a.diff(f, x);
        let d2 = a.diff(dfdx, y);
        let p = [0.7, -0.4];
        let h = 1e-5;
        let fd = |dx: f64, dy: f64, a: &Arena| a.eval(f, &[p[0] + dx, p[1] + dy]);
        let num_dx = (fd(h, 0.0, &a) - fd(-h, 0.0, &a)) / (2.0 * h);
        assert!((a.eval(dfdx, &p) - num_dx).abs() < 1e-8);
        let num_dxy = (fd(h, h, &a) - fd(h, -h, &a) - fd(-h, h, &a) + fd(-h, -h, &a)) / (4.0 * h * h);
        assert!((a.eval(d2, &p) - num_dxy).abs() < 1e-5);
    }
}
