//! The model hash: a 64-bit fingerprint of a compiled model, the same on every platform.
//!
//! It is FNV-1a 64 ([`FNV_OFFSET`], [`FNV_PRIME`]) over a canonical byte serialization of
//! the symbolic bilinear model: the model's name, the tunable parameters (name, unit,
//! default), the body's free coordinates and size, the wings (name, side, spacing,
//! planform), the lattice (masses and joints in theta and joint order), and every emitted
//! array ([`super::arrays`]) with its pattern and its lowered value code ([`super::lower`]:
//! constants, temporaries, computed entries). Integers are written as 8 little-endian bytes,
//! floats as the 8 little-endian bytes of their IEEE 754 bits, strings as their length and
//! UTF-8 bytes, and every item starts with a one-byte tag, so the serialization is
//! unambiguous. The hash does not depend on the tunable values a model is later
//! evaluated at (only on their defaults), nor on the emitted language or precision.
//! docs/generated-code.md#the-model-hash documents it for users.

use super::{arrays, lower, ArrayKind, Op, Operand};
use crate::ir::SymbolicBilinear;

/// FNV-1a 64 offset basis.
pub const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
/// FNV-1a 64 prime.
pub const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// FNV-1a 64 over a stream of canonically serialized items.
#[derive(Clone, Debug)]
pub struct Fnv64(u64);

impl Default for Fnv64 {
    fn default() -> Self {
        Fnv64(FNV_OFFSET)
    }
}

impl Fnv64 {
    /// Feeds raw bytes.
    pub fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(FNV_PRIME);
        }
    }

    /// A one-byte tag that says what follows.
    pub fn tag(&mut self, t: u8) {
        self.bytes(&[t]);
    }

    /// An unsigned integer, 8 little-endian bytes.
    pub fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }

    /// A count or index (as [`Fnv64::u64`]).
    pub fn usize(&mut self, x: usize) {
        self.u64(x as u64);
    }

    /// A signed integer, 8 little-endian bytes of its two's complement.
    pub fn i64(&mut self, x: i64) {
        self.bytes(&x.to_le_bytes());
    }

    /// A float by its IEEE 754 bits (so `0.0` and `-0.0` differ, as they do in the code).
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }

    /// A string: its length, then its UTF-8 bytes.
    pub fn str(&mut self, s: &str) {
        self.usize(s.len());
        self.bytes(s.as_bytes());
    }

    /// An optional index (`u64::MAX` when absent).
    pub fn opt(&mut self, x: Option<usize>) {
        self.u64(x.map_or(u64::MAX, |i| i as u64));
    }

    /// The hash so far.
    pub fn finish(&self) -> u64 {
        self.0
    }
}

/// The model hash of a compiled model (see the module documentation).
pub fn model_hash(s: &SymbolicBilinear) -> u64 {
    let mut h = Fnv64::default();
    h.tag(b'M');
    h.str(&s.model.name);
    h.usize(s.tunables.len());
    for t in &s.tunables {
        h.tag(b'T');
        h.str(&t.name);
        h.str(&t.unit);
        h.f64(t.default);
    }
    hash_body_and_wings(&mut h, s);
    hash_lattice(&mut h, s);
    let all = arrays(s);
    h.usize(all.len());
    for a in &all {
        h.tag(b'A');
        h.str(&a.name);
        h.usize(a.values.len());
        match &a.kind {
            ArrayKind::Csc { nrows, ncols, col_ptr, row_idx } => {
                h.tag(b'C');
                h.usize(*nrows);
                h.usize(*ncols);
                col_ptr.iter().chain(row_idx).for_each(|&i| h.usize(i));
            }
            ArrayKind::Dense => h.tag(b'D'),
        }
        let block = lower(&s.arena, &a.values, s.tunables.len());
        block.base.iter().for_each(|&x| h.f64(x));
        h.usize(block.temps.len());
        block.temps.iter().for_each(|op| hash_op(&mut h, op));
        h.usize(block.computed.len());
        for (i, o) in &block.computed {
            h.usize(*i);
            hash_operand(&mut h, *o);
        }
    }
    h.finish()
}

fn hash_body_and_wings(h: &mut Fnv64, s: &SymbolicBilinear) {
    let body = &s.model.body;
    h.tag(b'B');
    h.tag(u8::from(body.rotation_free));
    body.free_axes.iter().for_each(|&a| h.tag(u8::from(a)));
    body.size.iter().for_each(|&x| h.f64(x));
    h.usize(s.model.wings.len());
    for w in &s.model.wings {
        h.tag(b'W');
        h.str(&w.name);
        h.f64(w.side.sign());
        h.f64(w.spacing);
        h.str(w.mirror_of.as_deref().unwrap_or(""));
        h.usize(w.planform.len());
        w.planform.iter().flatten().for_each(|&x| h.f64(x));
    }
}

fn hash_lattice(h: &mut Fnv64, s: &SymbolicBilinear) {
    h.usize(s.lattice.masses.len());
    for m in &s.lattice.masses {
        h.tag(b'm');
        h.usize(m.wing);
        h.usize(m.row);
        h.i64(m.k);
        h.usize(m.span_index);
        m.position.iter().chain(&m.root_point).for_each(|&x| h.f64(x));
        [m.span_in, m.span_out, m.chord_prev, m.chord_next].into_iter().for_each(|x| h.opt(x));
    }
    h.usize(s.lattice.joints.len());
    for j in &s.lattice.joints {
        h.tag(b'j');
        h.str(&format!("{:?}", j.kind));
        h.usize(j.wing);
        h.usize(j.mass);
        h.tag(u8::from(j.actuated));
        h.usize(j.stencil.len());
        for (m, c) in &j.stencil {
            h.usize(*m);
            h.f64(*c);
        }
    }
}

fn hash_operand(h: &mut Fnv64, o: Operand) {
    match o {
        Operand::Num(x) => {
            h.tag(b'n');
            h.f64(x)
        }
        Operand::Param(k) => {
            h.tag(b'p');
            h.usize(k)
        }
        Operand::Temp(k) => {
            h.tag(b't');
            h.usize(k)
        }
        Operand::Invalid(k) => {
            h.tag(b'?');
            h.u64(u64::from(k))
        }
    }
}

fn hash_op(h: &mut Fnv64, op: &Op) {
    match op {
        Op::Sum(terms, c) => {
            h.tag(b'+');
            h.f64(*c);
            h.usize(terms.len());
            for (o, k) in terms {
                hash_operand(h, *o);
                h.f64(*k);
            }
        }
        Op::Prod(factors) => {
            h.tag(b'*');
            h.usize(factors.len());
            for (o, p) in factors {
                hash_operand(h, *o);
                h.i64(i64::from(*p));
            }
        }
        Op::Func(f, a) => {
            h.tag(b'f');
            h.str(f.name());
            hash_operand(h, *a);
        }
        Op::Pow(a, b) => {
            h.tag(b'^');
            hash_operand(h, *a);
            hash_operand(h, *b);
        }
    }
}

/// The hash as C and Rust write it: `0x` and 16 lower-case hex digits.
pub fn hex(hash: u64) -> String {
    format!("0x{hash:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_published_test_vectors() {
        // FNV-1a 64 of "" and "a" (the reference values of the FNV authors)
        assert_eq!(Fnv64::default().finish(), 0xcbf2_9ce4_8422_2325);
        let mut h = Fnv64::default();
        h.bytes(b"a");
        assert_eq!(h.finish(), 0xaf63_dc4c_8601_ec8c);
        let mut h = Fnv64::default();
        h.bytes(b"foobar");
        assert_eq!(h.finish(), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn hex_has_sixteen_digits() {
        assert_eq!(hex(0xab), "0x00000000000000ab");
    }
}
