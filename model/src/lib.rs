//! The data that the compiler produces and every consumer reads.
//!
//! - [`geometry`]: the geometry tables of a compiled model (masses, joints,
//!   actuators, body), numbers only;
//! - [`sparse`]: compressed sparse columns and the centre-of-mass structured
//!   form `E^T C E` that every matrix over the coordinates keeps;
//! - [`bilinear`]: the bilinear model, the one type every solver reads;
//! - [`plant`]: the reduced plant file, a reduced model (10) that code is emitted from;
//! - [`data`]: the constant-data file that large generated modules embed;
//! - [`provenance`]: the check that a result was made with the tunable values in use.
//!
//! This crate depends on serde and nothing else, so that generated code and a
//! user's `build.rs` stay cheap to compile (see `ARCHITECTURE.md`).

#![warn(missing_docs)]

pub mod bilinear;
pub mod data;
pub mod geometry;
pub mod plant;
pub mod provenance;
pub mod sparse;

pub use bilinear::{BilinearModel, BilinearParts, ModelError};
pub use geometry::Geometry;
pub use plant::ReducedPlant;
