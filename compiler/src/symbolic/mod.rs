//! The symbolic engine: a hash-consed expression arena ([`expr`]), truncated
//! Taylor polynomials over it ([`jet`]), and flat evaluation tapes ([`tape`]).

pub mod expr;
pub mod jet;
pub mod tape;

pub use expr::{Arena, ExprId, Func, Node};
pub use jet::Jet;
