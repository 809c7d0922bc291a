//! The paper's models, compiled into Rust by build.rs.
