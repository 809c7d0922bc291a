//! Actuator placement (docs/placement.md): which `M` of a set of candidate joints to actuate
//! so that the optimal gait of Theorem 1 costs least, at one frequency or over a range.
//!
//! With `A(w)` fixed, actuating one more joint adds one column to `B` and so one column to
//! `P(w) = A(w)^{-1} B`. The thrust form of every candidate pair is therefore computed once per
//! frequency ([`gram::ThrustGram`], `Y(w)` over all candidates), and the thrust form of any set
//! of actuators is a principal submatrix of it. With the effort cost `X = I/2`, so
//! `gamma = 1 / (2 lambda_max(Y_S))`: every evaluation is a small Hermitian eigenproblem, and
//! adding one joint to a set whose eigendecomposition is known is a rank-one bordering solved
//! by its secular equation ([`bordered`]).
//!
//! - [`candidates`]: the candidate joints, their mirror pairs, and a model with another
//!   actuator set;
//! - [`gram`]: `Y(w)` over the candidates and the exact value of a set;
//! - [`bordered`]: the largest eigenvalue of a bordered Hermitian matrix;
//! - [`bound`]: the fully actuated gamma, the lower bound of every set;
//! - [`objective`]: a set's value over the frequencies (grid in a search);
//! - [`greedy`]: forward selection, then single swaps until none improves;
//! - [`exhaustive`]: every set of a size, for small models and the tests;
//! - [`result`]: the curve `gamma(M)` and its provenance.

pub mod bordered;
pub mod bound;
pub mod candidates;
pub mod exhaustive;
pub mod gram;
pub mod greedy;
pub mod objective;
pub mod result;

pub use bound::{fully_actuated, set_gamma};
pub use candidates::{with_actuators, Candidates};
pub use exhaustive::exhaustive;
pub use greedy::{place, Frequencies, PlaceOptions};
pub use objective::Objective;
pub use result::{Placement, PlacementStep};
