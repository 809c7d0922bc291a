//! Flat evaluation tapes: a set of expressions compiled to straight-line code.
//!
//! A derived stencil template is compiled once and then evaluated per mass,
//! either numerically (the common case: no tunable parameter involved) or
//! symbolically, substituting per-mass numbers while tunables stay symbols.

use super::expr::{Arena, ExprId, Func, Node};
use rustc_hash::FxHashMap as HashMap;

#[derive(Clone, Debug)]
enum Op {
    Num(f64),
    Input(u32),
    Sum(Box<[(u32, f64)]>, f64),
    Prod(Box<[(u32, i32)]>),
    Func(Func, u32),
    Pow(u32, u32),
}

/// Straight-line code computing `outputs` from symbol values.
#[derive(Clone, Debug)]
pub struct Tape {
    ops: Vec<Op>,
    outputs: Vec<u32>,
}

impl Tape {
    /// Compiles the expressions (shared subexpressions are computed once).
    pub fn compile(ar: &Arena, outputs: &[ExprId]) -> Tape {
        let mut slot: HashMap<ExprId, u32> = HashMap::default();
        let mut ops = Vec::new();
        // iterative post-order walk
        for &root in outputs {
            let mut stack = vec![(root, false)];
            while let Some((e, children_done)) = stack.pop() {
                if slot.contains_key(&e) {
                    continue;
                }
                let node = ar.node(e);
                if !children_done {
                    stack.push((e, true));
                    match node {
                        Node::Sum(t, _) => stack.extend(t.iter().map(|p| (p.0, false))),
                        Node::Prod(f) => stack.extend(f.iter().map(|p| (p.0, false))),
                        Node::Func(_, a) => stack.push((*a, false)),
                        Node::Pow(a, b) => stack.extend([(*a, false), (*b, false)]),
                        _ => {}
                    }
                    continue;
                }
                let op = match node {
                    Node::Num(x) => Op::Num(*x),
                    Node::Sym(k) => Op::Input(*k),
                    Node::Sum(t, c) => Op::Sum(t.iter().map(|(x, k)| (slot[x], *k)).collect(), *c),
                    Node::Prod(f) => Op::Prod(f.iter().map(|(x, p)| (slot[x], *p)).collect()),
                    Node::Func(f, a) => Op::Func(*f, slot[a]),
                    Node::Pow(a, b) => Op::Pow(slot[a], slot[b]),
                };
                slot.insert(e, ops.len() as u32);
                ops.push(op);
            }
        }
        let outputs = outputs.iter().map(|e| slot[e]).collect();
        Tape { ops, outputs }
    }

    /// Number of instructions.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// True for a tape without instructions.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Evaluates numerically; `inputs[k]` is the value of symbol `k`. `scratch` is reused.
    pub fn eval_f64(&self, inputs: &[f64], scratch: &mut Vec<f64>, out: &mut Vec<f64>) {
        scratch.clear();
        for op in &self.ops {
            let v = match op {
                Op::Num(x) => *x,
                Op::Input(k) => inputs[*k as usize],
                Op::Sum(t, c) => *c + t.iter().map(|(x, k)| k * scratch[*x as usize]).sum::<f64>(),
                Op::Prod(f) => f.iter().map(|(x, p)| scratch[*x as usize].powi(*p)).product(),
                Op::Func(f, a) => f.apply(scratch[*a as usize]),
                Op::Pow(a, b) => scratch[*a as usize].powf(scratch[*b as usize]),
            };
            scratch.push(v);
        }
        out.clear();
        out.extend(self.outputs.iter().map(|&s| scratch[s as usize]));
    }

    /// Evaluates symbolically in `ar`; `inputs[k]` is the expression substituted for symbol `k`.
    pub fn eval_symbolic(&self, ar: &mut Arena, inputs: &[ExprId]) -> Vec<ExprId> {
        let mut vals: Vec<ExprId> = Vec::with_capacity(self.ops.len());
        for op in &self.ops {
            let v = match op {
                Op::Num(x) => ar.num(*x),
                Op::Input(k) => inputs[*k as usize],
                Op::Sum(t, c) => {
                    let mut items = Vec::with_capacity(t.len() + 1);
                    items.push(ar.num(*c));
                    for (x, k) in t.iter() {
                        items.push(ar.scale(*k, vals[*x as usize]));
                    }
                    ar.add_many(&items)
                }
                Op::Prod(f) => {
                    let mut acc = ar.num(1.0);
                    for (x, p) in f.iter() {
                        let f = ar.powi(vals[*x as usize], *p);
                        acc = ar.mul(acc, f);
                    }
                    acc
                }
                Op::Func(f, a) => ar.func(*f, vals[*a as usize]),
                Op::Pow(a, b) => ar.pow(vals[*a as usize], vals[*b as usize]),
            };
            vals.push(v);
        }
        self.outputs.iter().map(|&s| vals[s as usize]).collect()
    }
}
