//! Dev-only helpers shared by the tests and benchmarks of every crate:
//! synthetic models and seeded random numbers. Never a normal dependency.
