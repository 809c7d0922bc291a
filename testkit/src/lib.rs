//! Dev-only helpers shared by the tests and benchmarks of every crate: synthetic models
//! and one seeded random number generator. Never a normal dependency.
//!
//! - [`Rng`]: the seeded generator every test draws from;
//! - [`paper`]: the paper's numbers (density, drag coefficients, sizes), written once;
//! - [`lattice`]: hand-built lattice geometries ([`LatticeSpec`], [`lattice_geometry`]);
//! - [`bilinear`]: random valid bilinear models on those lattices ([`synthetic`], [`local_model`]);
//! - `checked` (feature `dsl`): the same lattices as checked `.wing` models, for the compiler.

#![warn(missing_docs)]

pub mod bilinear;
#[cfg(feature = "dsl")]
pub mod checked;
pub mod lattice;
pub mod paper;
mod rng;

pub use bilinear::{local_model, synthetic, Synth};
pub use lattice::{lattice_geometry, LatticeSpec, Planform};
pub use rng::Rng;
